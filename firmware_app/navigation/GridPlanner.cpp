#include "firmware_app/navigation/GridPlanner.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace explorb::navigation {
namespace {

// Finite, so that adding a step to it needs no check; clearance of a cell with no obstacle in the grid.
constexpr float kFar = 1e9F;
constexpr float kSqrt2 = 1.41421356F;
constexpr double kSqrt2d = 1.4142135623730951;
constexpr int kClosed = -2;
constexpr int kNotQueued = -1;
// Ties in f are broken towards the goal (a slightly inflated h): on open ground A* then walks
// straight to the goal instead of expanding the whole diamond of equal-cost cells.
constexpr float kTieBreak = 1.001F;

}  // namespace

const char* toString(PlanStatus s) noexcept {
  switch (s) {
    case PlanStatus::Ok:
      return "ok";
    case PlanStatus::NoPath:
      return "no path";
    case PlanStatus::GoalOccupied:
      return "goal occupied";
    case PlanStatus::OutOfGrid:
      return "out of grid";
  }
  return "?";
}

GridPlanner::GridPlanner(const LidarGrid& grid, const PlannerOptions& options, const LidarGrid* overlay)
    : grid_(grid),
      overlay_(overlay),
      options_(options),
      factor_(std::max(1, static_cast<int>(std::lround(options.resolution / grid.resolution())))),
      res_(factor_ * grid.resolution()),
      n_((grid.cells() + factor_ - 1) / factor_),
      hardLimit_(options.robotRadius + options.margin) {
  assert(overlay == nullptr || (overlay->cells() == grid.cells() && overlay->resolution() == grid.resolution()));
  const auto cells = static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_);
  clear_.assign(cells, 0.0F);
  cost_.assign(cells, 0.0F);
  nodes_.assign(cells, Node{kFar, -1, kNotQueued, 0U});
  heap_.assign(cells, HeapEntry{kFar, 0});
  chain_.assign(cells, 0);
}

bool GridPlanner::cellOf(Point p, int& cell) const noexcept {
  const Point o = grid_.origin();
  const double fx = std::floor((p.x - o.x) / res_), fy = std::floor((p.y - o.y) / res_);
  if (!(fx >= 0 && fy >= 0 && fx < n_ && fy < n_)) return false;
  cell = static_cast<int>(fy) * n_ + static_cast<int>(fx);
  return true;
}

Point GridPlanner::centreOf(int cell) const noexcept {
  const Point o = grid_.origin();
  return {o.x + (cell % n_ + 0.5) * res_, o.y + (cell / n_ + 0.5) * res_};
}

bool GridPlanner::inGrid(Point p) const noexcept {
  int cell = 0;
  return cellOf(p, cell);
}

double GridPlanner::clearance(Point p) const noexcept {
  int cell = 0;
  return cellOf(p, cell) ? static_cast<double>(clear_[static_cast<std::size_t>(cell)]) : 0.0;
}

std::uint64_t GridPlanner::revisions() const noexcept {
  return grid_.revision() + (overlay_ != nullptr ? overlay_->revision() : 0);
}

void GridPlanner::refresh() {
  if (fresh_ && revision_ == revisions()) return;
  buildObstacles();
  distanceTransform();
  revision_ = revisions();
  fresh_ = true;
}

// clear_ holds 0 on obstacle cells and kFar elsewhere afterwards (distances come next).
void GridPlanner::buildObstacles() {
  std::fill(clear_.begin(), clear_.end(), kFar);
  for (const LidarGrid* layer : {&grid_, overlay_}) {
    if (layer == nullptr) continue;
    const int cells = layer->cells();
    const float occupied = layer->options().occupiedAbove;
    for (int iy = 0; iy < cells; ++iy) {
      const float* row = layer->row(iy);
      float* out = clear_.data() + static_cast<std::ptrdiff_t>(iy / factor_) * n_;
      for (int ix = 0; ix < cells; ++ix) {
        if (row[ix] > occupied) out[ix / factor_] = 0.0F;
      }
    }
  }
}

// Two-pass chamfer distance (1, sqrt 2) in cells between centres, then clearance in metres to the
// obstacle cell's edge (half a cell nearer than its centre), then the cost of each cell.
void GridPlanner::distanceTransform() {
  const int n = n_;
  float* d = clear_.data();
  for (int y = 0; y < n; ++y) {
    float* row = d + static_cast<std::ptrdiff_t>(y) * n;
    const float* up = row - n;  // used only when y > 0
    for (int x = 0; x < n; ++x) {
      float v = row[x];
      if (x > 0) v = std::min(v, row[x - 1] + 1.0F);
      if (y > 0) {
        v = std::min(v, up[x] + 1.0F);
        if (x > 0) v = std::min(v, up[x - 1] + kSqrt2);
        if (x + 1 < n) v = std::min(v, up[x + 1] + kSqrt2);
      }
      row[x] = v;
    }
  }
  for (int y = n - 1; y >= 0; --y) {
    float* row = d + static_cast<std::ptrdiff_t>(y) * n;
    const float* down = row + n;  // used only when y + 1 < n
    for (int x = n - 1; x >= 0; --x) {
      float v = row[x];
      if (x + 1 < n) v = std::min(v, row[x + 1] + 1.0F);
      if (y + 1 < n) {
        v = std::min(v, down[x] + 1.0F);
        if (x + 1 < n) v = std::min(v, down[x + 1] + kSqrt2);
        if (x > 0) v = std::min(v, down[x - 1] + kSqrt2);
      }
      row[x] = v;
    }
  }
  const auto res = static_cast<float>(res_), hard = static_cast<float>(hardLimit_);
  const auto comfort = static_cast<float>(std::max(options_.comfort, hardLimit_ + 1e-3));
  const auto weight = static_cast<float>(options_.comfortWeight);
  for (std::size_t i = 0; i < clear_.size(); ++i) {
    float& c = clear_[i];
    c = std::max(0.0F, (c - 0.5F) * res);
    if (c < hard) {
      cost_[i] = 0.0F;
    } else if (c < comfort) {
      const float t = (comfort - c) / (comfort - hard);
      cost_[i] = 1.0F + weight * t * t;
    } else {
      cost_[i] = 1.0F;
    }
  }
}

bool GridPlanner::nearestSafe(Point p, double radius, Point& out) const noexcept {
  const Point o = grid_.origin();
  const int cx = static_cast<int>(std::floor((p.x - o.x) / res_)),
            cy = static_cast<int>(std::floor((p.y - o.y) / res_));
  const int r = static_cast<int>(std::ceil(radius / res_));
  double best = radius * radius;
  bool found = false;
  for (int y = std::max(0, cy - r); y <= std::min(n_ - 1, cy + r); ++y) {
    for (int x = std::max(0, cx - r); x <= std::min(n_ - 1, cx + r); ++x) {
      const int cell = y * n_ + x;
      if (cost_[static_cast<std::size_t>(cell)] == 0.0F) continue;
      const Point c = centreOf(cell);
      const double d2 = (c.x - p.x) * (c.x - p.x) + (c.y - p.y) * (c.y - p.y);
      if (d2 <= best) {
        best = d2;
        out = c;
        found = true;
      }
    }
  }
  return found;
}

// A forbidden cell is entered only on the way out of the forbidden band the start lies in: from a
// forbidden cell, towards no less clearance (never along an obstacle's own cells).
bool GridPlanner::enterable(int from, int to) const noexcept {
  const auto f = static_cast<std::size_t>(from), t = static_cast<std::size_t>(to);
  if (cost_[t] > 0.0F) return true;
  if (cost_[f] > 0.0F) return false;
  return clear_[t] > clear_[f] || (clear_[t] == clear_[f] && clear_[t] > 0.0F);
}

GridPlanner::Node& GridPlanner::touch(int cell) {
  Node& node = nodes_[static_cast<std::size_t>(cell)];
  if (node.stamp != generation_) node = Node{kFar, -1, kNotQueued, generation_};
  return node;
}

// Moves `e` up from heap position `pos` (a new slot at the end, or a cell whose f decreased).
void GridPlanner::heapUp(int pos, HeapEntry e) {
  while (pos > 0) {
    const int up = (pos - 1) / 2;
    const HeapEntry& parent = heap_[static_cast<std::size_t>(up)];
    if (parent.f <= e.f) break;
    heap_[static_cast<std::size_t>(pos)] = parent;
    nodes_[static_cast<std::size_t>(parent.cell)].heapPos = pos;
    pos = up;
  }
  heap_[static_cast<std::size_t>(pos)] = e;
  nodes_[static_cast<std::size_t>(e.cell)].heapPos = pos;
}

int GridPlanner::heapPop() {
  const int top = heap_[0].cell;
  const HeapEntry last = heap_[static_cast<std::size_t>(--heapSize_)];
  int pos = 0;
  if (heapSize_ > 0) {
    for (;;) {
      int child = 2 * pos + 1;
      if (child >= heapSize_) break;
      if (child + 1 < heapSize_ &&
          heap_[static_cast<std::size_t>(child + 1)].f < heap_[static_cast<std::size_t>(child)].f) {
        ++child;
      }
      const HeapEntry& c = heap_[static_cast<std::size_t>(child)];
      if (last.f <= c.f) break;
      heap_[static_cast<std::size_t>(pos)] = c;
      nodes_[static_cast<std::size_t>(c.cell)].heapPos = pos;
      pos = child;
    }
    heap_[static_cast<std::size_t>(pos)] = last;
    nodes_[static_cast<std::size_t>(last.cell)].heapPos = pos;
  }
  nodes_[static_cast<std::size_t>(top)].heapPos = kClosed;
  return top;
}

PlanStatus GridPlanner::plan(Point start, Point goal, Path& out) {
  out.clear();
  expanded_ = 0;
  refresh();
  int s = 0, t = 0;
  if (!cellOf(start, s) || !cellOf(goal, t)) return PlanStatus::OutOfGrid;
  if (cost_[static_cast<std::size_t>(t)] == 0.0F) return PlanStatus::GoalOccupied;

  if (++generation_ == 0) {  // wrapped: a stale stamp could look current, so clear them once
    for (Node& node : nodes_) node.stamp = 0U;
    generation_ = 1;
  }
  heapSize_ = 0;
  const int n = n_, tx = t % n, ty = t / n;
  auto heuristic = [&](int x, int y) {  // octile distance, in cells
    const int dx = std::abs(x - tx), dy = std::abs(y - ty);
    return kTieBreak *
           (static_cast<float>(std::max(dx, dy) - std::min(dx, dy)) + kSqrt2 * static_cast<float>(std::min(dx, dy)));
  };
  // Leaving the forbidden band costs as much as the most penalised allowed cell, and then some.
  const float escapeCost = 2.0F * (1.0F + static_cast<float>(options_.comfortWeight));

  Node& first = touch(s);
  first.g = 0.0F;
  heapSize_ = 1;
  heapUp(0, {heuristic(s % n, s / n), s});
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  static constexpr float kStep[8] = {1.0F, 1.0F, 1.0F, 1.0F, kSqrt2, kSqrt2, kSqrt2, kSqrt2};
  while (heapSize_ > 0) {
    const int u = heapPop();
    ++expanded_;
    if (u == t) return extractPath(s, t, start, goal, out) ? PlanStatus::Ok : PlanStatus::NoPath;
    const int ux = u % n, uy = u / n;
    const float gu = nodes_[static_cast<std::size_t>(u)].g;
    for (int k = 0; k < 8; ++k) {
      const int x = ux + kDx[k], y = uy + kDy[k];
      if (x < 0 || y < 0 || x >= n || y >= n) continue;
      const int v = y * n + x;
      const float c = cost_[static_cast<std::size_t>(v)];
      if (c == 0.0F && !enterable(u, v)) continue;
      Node& node = touch(v);
      if (node.heapPos == kClosed) continue;
      const float g = gu + kStep[k] * (c > 0.0F ? c : escapeCost);
      if (g >= node.g) continue;
      node.g = g;
      node.parent = u;
      const HeapEntry e{g + heuristic(x, y), v};
      if (node.heapPos == kNotQueued) {
        assert(heapSize_ < static_cast<int>(heap_.size()));
        heapUp(heapSize_++, e);
      } else {
        heapUp(node.heapPos, e);
      }
    }
  }
  return PlanStatus::NoPath;
}

// Start, then cell centres every `spacing` of path length (wider if the path would not fit), then
// the goal itself.
bool GridPlanner::extractPath(int startCell, int goalCell, Point start, Point goal, Path& out) {
  int count = 0;
  double length = 0;
  for (int c = goalCell; c != -1; c = nodes_[static_cast<std::size_t>(c)].parent) {
    chain_[static_cast<std::size_t>(count++)] = c;
    if (c == startCell) break;
  }
  for (int i = 1; i < count; ++i) {
    const int a = chain_[static_cast<std::size_t>(i - 1)], b = chain_[static_cast<std::size_t>(i)];
    length += (a % n_ != b % n_ && a / n_ != b / n_) ? kSqrt2d * res_ : res_;
  }
  const double spacing = std::max(options_.spacing, length / (Path::kCapacity - 2));
  bool ok = out.push(start);
  double since = 0;
  for (int i = count - 2; i >= 1; --i) {  // the cells strictly between start and goal
    const int a = chain_[static_cast<std::size_t>(i + 1)], b = chain_[static_cast<std::size_t>(i)];
    since += (a % n_ != b % n_ && a / n_ != b / n_) ? kSqrt2d * res_ : res_;
    if (since + 1e-9 < spacing) continue;
    ok = ok && out.push(centreOf(b));
    since = 0;
  }
  ok = ok && out.push(goal);
  return ok;
}

}  // namespace explorb::navigation
