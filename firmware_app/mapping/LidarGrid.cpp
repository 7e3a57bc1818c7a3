#include "firmware_app/mapping/LidarGrid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>

namespace explorb::mapping {

LidarGrid::LidarGrid(const GridOptions& options)
    : options_(options),
      res_(options.resolution),
      n_(std::max(1, static_cast<int>(std::lround(options.sizeM / options.resolution)))),
      originX_(-0.5 * n_ * res_),
      originY_(-0.5 * n_ * res_),
      blind2_(static_cast<int>(std::ceil(options.blindRadius * options.blindRadius / (res_ * res_)))),
      cells_(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_), 0.0F) {
  assert(options.resolution > 0 && options.sizeM > 0);
}

void LidarGrid::clear() {
  std::fill(cells_.begin(), cells_.end(), 0.0F);
  ++revision_;
}

bool LidarGrid::cellOf(Point p, int& ix, int& iy) const noexcept {
  const double fx = std::floor((p.x - originX_) / res_), fy = std::floor((p.y - originY_) / res_);
  if (!(fx >= 0 && fy >= 0 && fx < n_ && fy < n_)) return false;  // also false for NaN
  ix = static_cast<int>(fx);
  iy = static_cast<int>(fy);
  return true;
}

Cell LidarGrid::state(int ix, int iy) const noexcept {
  const float l = logOdds(ix, iy);
  if (l > options_.occupiedAbove) return Cell::Occupied;
  if (l < options_.freeBelow) return Cell::Free;
  return Cell::Unknown;
}

Cell LidarGrid::stateAt(Point p) const noexcept {
  int ix = 0, iy = 0;
  return cellOf(p, ix, iy) ? state(ix, iy) : Cell::Unknown;
}

void LidarGrid::setOccupied(Point p) {
  int ix = 0, iy = 0;
  if (!cellOf(p, ix, iy)) return;
  cells_[index(ix, iy)] = options_.clampMax;
  ++revision_;
}

void LidarGrid::integrate(const Pose2& robot, const Scan& scan) {
  int x0 = 0, y0 = 0;
  if (scan.ranges == nullptr || !std::isfinite(robot.yaw) || !cellOf({robot.x, robot.y}, x0, y0)) return;
  // Beams longer than the grid's diagonal end outside it anyway; the cap keeps cell indices small.
  const double longest = 1.5 * n_ * res_;
  for (int i = 0; i < scan.count; ++i) {
    const double r = scan.ranges[i];
    if (std::isfinite(r) && r < scan.rangeMin) continue;  // too close to be measured: says nothing
    const bool hit = std::isfinite(r) && r < scan.rangeMax;
    const double len = hit ? std::min(r, longest) : std::min({options_.noReturnClear, scan.rangeMax, longest});
    const double a = robot.yaw + scan.angleMin + i * scan.angleIncrement;
    castBeam(x0, y0, robot.x + len * std::cos(a), robot.y + len * std::sin(a), hit);
  }
  ++revision_;
}

// Bresenham from the robot's cell (x0, y0) to the cell of the beam's end (ex, ey): every crossed cell
// gets `miss` (except those within hitGuard of a hit or blindRadius of the robot), the end cell `hit`
// when the beam returned.
void LidarGrid::castBeam(int x0, int y0, double ex, double ey, bool hit) {
  const int x1 = static_cast<int>(std::floor((ex - originX_) / res_));
  const int y1 = static_cast<int>(std::floor((ey - originY_) / res_));
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  // The number of cells before the end that stay untouched when the beam hit.
  const int guard = hit ? static_cast<int>(std::ceil(options_.hitGuard / res_)) : 0;
  const int steps = std::max(dx, -dy);
  int err = dx + dy, x = x0, y = y0;
  for (int k = 0;; ++k) {
    if (x < 0 || y < 0 || x >= n_ || y >= n_) return;  // left the grid: it never comes back (convex)
    float& cell = cells_[index(x, y)];
    if (x == x1 && y == y1) {
      if (hit)
        cell = std::min(options_.clampMax, cell + options_.hit);
      else if (!blind(x - x0, y - y0))
        cell = std::max(options_.clampMin, cell + options_.miss);
      return;
    }
    if (k < steps - guard && !blind(x - x0, y - y0)) cell = std::max(options_.clampMin, cell + options_.miss);
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y += sy;
    }
  }
}

}  // namespace explorb::mapping
