#include "sim_bridge/simulator/motion/PathPlanner.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace explorb::sim {

PathPlanner::PathPlanner(FreeSpaceGrid grid, const PlannerOptions& options)
    : grid_(std::move(grid)),
      options_(options),
      hardLimit_(options.footprintRadius + options.margin),
      resolution_(static_cast<double>(grid_.resolution)) {
  // Clearance of each cell: the Euclidean distance transform of the free cells.
  cv::Mat free(grid_.rows, grid_.cols, CV_8UC1);
  for (int i = 0; i < grid_.rows * grid_.cols; ++i)
    free.data[i] = grid_.occupied[static_cast<std::size_t>(i)] ? 0 : 255;
  cv::Mat dist;
  cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  clearance_.resize(static_cast<std::size_t>(grid_.rows * grid_.cols));
  for (int i = 0; i < grid_.rows * grid_.cols; ++i) {
    // distanceTransform measures to the nearest occupied cell's centre; the wall may be half a cell nearer.
    clearance_[static_cast<std::size_t>(i)] =
        std::max(0.0, (static_cast<double>(dist.ptr<float>()[i]) - 0.5) * resolution_);
  }
}

double PathPlanner::clearance(Point2 p) const {
  const int c = grid_.cell(static_cast<float>(p.x), static_cast<float>(p.y));
  return c < 0 ? 0.0 : clearance_[static_cast<std::size_t>(c)];
}

Point2 PathPlanner::centre(int cell) const {
  return {static_cast<double>(grid_.originX) + (cell % grid_.cols + 0.5) * resolution_,
          static_cast<double>(grid_.originY) + (cell / grid_.cols + 0.5) * resolution_};
}

bool PathPlanner::lineSafe(int from, int to, double need) const {
  const Point2 a = centre(from), b = centre(to);
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.5 * resolution_))));
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    if (clearance({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}) < need) return false;
  }
  return true;
}

std::optional<std::vector<Point2>> PathPlanner::plan(Point2 start, Point2 goal) const {
  const int s = grid_.cell(static_cast<float>(start.x), static_cast<float>(start.y));
  const int g = grid_.cell(static_cast<float>(goal.x), static_cast<float>(goal.y));
  if (s < 0 || g < 0 || !safe(goal)) return std::nullopt;
  const auto n = static_cast<std::size_t>(grid_.rows * grid_.cols);
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  using Entry = std::pair<double, int>;  // (cost + heuristic, cell)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const Point2 gc = centre(g);
  auto heuristic = [&](int c) {
    const Point2 p = centre(c);
    return std::hypot(p.x - gc.x, p.y - gc.y) / resolution_;
  };
  cost[static_cast<std::size_t>(s)] = 0;
  open.push({heuristic(s), s});
  while (!open.empty()) {
    const auto [f, c] = open.top();
    open.pop();
    if (c == g) break;
    const double base = cost[static_cast<std::size_t>(c)];
    if (f > base + heuristic(c) + 1e-9) continue;  // a stale entry
    const int cx = c % grid_.cols, cy = c / grid_.cols;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = cx + dx, ny = cy + dy;
        if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= grid_.cols || ny >= grid_.rows) continue;
        const int nb = ny * grid_.cols + nx;
        const double clear = clearance_[static_cast<std::size_t>(nb)];
        // Leaving an unsafe start is allowed (towards more clearance); entering unsafe cells is not.
        if (clear < hardLimit_ && clear <= clearance_[static_cast<std::size_t>(c)]) continue;
        const double penalty = options_.comfortWeight * std::max(0.0, 1.0 - clear / options_.comfort);
        const double step = (dx != 0 && dy != 0 ? M_SQRT2 : 1.0) * (1.0 + penalty);
        if (base + step < cost[static_cast<std::size_t>(nb)]) {
          cost[static_cast<std::size_t>(nb)] = base + step;
          parent[static_cast<std::size_t>(nb)] = c;
          open.push({base + step + heuristic(nb), nb});
        }
      }
    }
  }
  if (parent[static_cast<std::size_t>(g)] < 0 && g != s) return std::nullopt;
  std::vector<int> cells;
  for (int c = g; c >= 0; c = parent[static_cast<std::size_t>(c)]) cells.push_back(c);
  std::reverse(cells.begin(), cells.end());
  // Shortcut: from each kept cell, jump to the farthest later cell a straight line reaches while
  // keeping the clearance the cell path had there (up to a comfortable one): never nearer the walls.
  std::vector<Point2> path{start};
  std::size_t i = 0;
  auto need = [&](std::size_t from, std::size_t to) {
    double m = hardLimit_ + 0.1;
    for (std::size_t k = from; k <= to; ++k) m = std::min(m, clearance_[static_cast<std::size_t>(cells[k])]);
    return std::max(m, hardLimit_);
  };
  while (i + 1 < cells.size()) {
    std::size_t j = cells.size() - 1;
    while (j > i + 1 && !lineSafe(cells[i], cells[j], need(i, j))) --j;
    if (j + 1 < cells.size()) path.push_back(centre(cells[j]));
    i = j;
  }
  path.push_back(goal);
  return path;
}

}  // namespace explorb::sim
