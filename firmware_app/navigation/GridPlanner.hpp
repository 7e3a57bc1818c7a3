#pragma once
// A* (8-connected) on a LidarGrid (and optionally a second one, another sensor's layer), at a
// coarser planning resolution. A planning cell is an obstacle when any of its grid cells is
// occupied; a distance transform gives every cell its clearance, cells closer than robotRadius +
// margin are forbidden and cells within `comfort` cost more, so paths keep to the middle of
// corridors and doorways. Unknown cells are traversable: the robot has no map, so
// it plans optimistically through what it has not seen and replans as the grid fills in.
//
// If the robot stands inside the forbidden band (it drifted close to a wall, or a wall appeared),
// the search may leave it through forbidden cells of non-decreasing clearance, so a start that is
// merely too close never makes planning impossible. All buffers are allocated at construction;
// refresh() and plan() never allocate.
#include <cstdint>
#include <vector>

#include "firmware_app/mapping/LidarGrid.hpp"
#include "firmware_app/navigation/Path.hpp"
#include "firmware_app/mapping/Types.hpp"

namespace explorb::navigation {

using mapping::Cell;
using mapping::LidarGrid;

struct PlannerOptions {
  double resolution{0.1};     // m per planning cell; rounded to a multiple of the grid's
  double robotRadius{0.15};   // m; the robot's footprint circle
  double margin{0.05};        // m added to the radius for the hard limit
  double comfort{0.5};        // m of clearance below which a cell costs extra
  double comfortWeight{4.0};  // extra cost factor at the hard limit, falling quadratically to 0 at comfort
  double spacing{0.2};        // m between the points of the output path
};

enum class PlanStatus : std::uint8_t { Ok, NoPath, GoalOccupied, OutOfGrid };
[[nodiscard]] const char* toString(PlanStatus s) noexcept;

class GridPlanner {
 public:
  // Keeps a reference to `grid`, which must outlive the planner. `overlay`: a second grid of the
  // same size and resolution (another sensor's obstacles), occupied cells of either are obstacles.
  explicit GridPlanner(const LidarGrid& grid, const PlannerOptions& options = {}, const LidarGrid* overlay = nullptr);

  // Rebuilds obstacles, clearance and costs when the grid changed since the last refresh.
  void refresh();
  // refresh(), then a path from `start` (its first point) to `goal` (its last), points ~spacing
  // apart. `out` is cleared first and filled only on Ok. GoalOccupied: the goal is within the hard
  // limit of an obstacle. OutOfGrid: start or goal is outside the grid.
  [[nodiscard]] PlanStatus plan(Point start, Point goal, Path& out);

  // Queries on the state of the last refresh()/plan().
  [[nodiscard]] bool inGrid(Point p) const noexcept;
  // Distance from `p` to the nearest obstacle, m (0 outside the grid); large where none is near.
  [[nodiscard]] double clearance(Point p) const noexcept;
  [[nodiscard]] bool safe(Point p) const noexcept { return inGrid(p) && clearance(p) >= hardLimit_; }
  // The safe planning-cell centre nearest to `p` within `radius` m; false when there is none.
  [[nodiscard]] bool nearestSafe(Point p, double radius, Point& out) const noexcept;

  [[nodiscard]] double hardLimit() const noexcept { return hardLimit_; }
  [[nodiscard]] double resolution() const noexcept { return res_; }
  [[nodiscard]] int expanded() const noexcept { return expanded_; }  // cells expanded by the last plan()

 private:
  // A* state of a cell, valid only when stamp == generation_ (so nothing is cleared between plans).
  struct Node {
    float g;
    int parent;
    int heapPos;  // index in heap_, kNotQueued or kClosed
    std::uint32_t stamp;
  };
  struct HeapEntry {
    float f;
    int cell;
  };

  [[nodiscard]] bool cellOf(Point p, int& cell) const noexcept;
  [[nodiscard]] Point centreOf(int cell) const noexcept;
  [[nodiscard]] bool enterable(int from, int to) const noexcept;
  [[nodiscard]] std::uint64_t revisions() const noexcept;
  void buildObstacles();
  void distanceTransform();
  void heapUp(int pos, HeapEntry e);
  [[nodiscard]] int heapPop();
  [[nodiscard]] Node& touch(int cell);
  [[nodiscard]] bool extractPath(int startCell, int goalCell, Point start, Point goal, Path& out);

  const LidarGrid& grid_;
  const LidarGrid* overlay_;
  PlannerOptions options_;
  int factor_;  // grid cells per planning cell, per side
  double res_;  // m per planning cell
  int n_;       // planning cells per side
  double hardLimit_;
  std::uint64_t revision_{0};
  bool fresh_{false};

  std::vector<float> clear_;  // clearance, m
  std::vector<float> cost_;   // cost per cell length: >= 1, or 0 where forbidden
  std::vector<Node> nodes_;
  std::vector<HeapEntry> heap_;  // binary min-heap on f; every cell is queued at most once
  int heapSize_{0};
  std::vector<int> chain_;  // goal-to-start cells of the found path
  std::uint32_t generation_{0};
  int expanded_{0};
};

}  // namespace explorb::navigation
