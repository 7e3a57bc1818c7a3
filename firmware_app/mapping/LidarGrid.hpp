#pragma once
// A log-odds occupancy grid built from the robot's own 2-D scans: the robot has no map of the world,
// so this is what the planner sees. Fixed size, allocated once at construction; integrate() casts
// every beam (Bresenham) from the robot's cell, lowering the log-odds of the cells it crosses and
// raising the one it ends in. A beam with no return (inf, NaN, >= rangeMax) clears up to a cap and
// marks nothing: it says "nothing here" only as far as the sensor can be trusted to have looked.
// A reading below rangeMin is dropped: too close to be measured, it says nothing either way.
#include <cstdint>
#include <vector>

#include "firmware_app/mapping/Types.hpp"

namespace explorb::mapping {

struct GridOptions {
  double sizeM{40.0};       // m, side of the square grid, centred on the map origin
  double resolution{0.05};  // m per cell
  float hit{0.85F};         // log-odds added to the cell a beam ends in (p 0.70)
  float miss{-0.4F};        // log-odds added to each cell a beam crosses (p 0.40)
  float clampMin{-2.0F};    // log-odds bounds, so that a changed world is relearnt in a few scans
  float clampMax{3.5F};
  float occupiedAbove{0.6F};  // log-odds above which a cell is occupied (p > 0.65)
  float freeBelow{-0.6F};     // and below which it is free (p < 0.35); between: unknown
  double noReturnClear{4.0};  // m cleared along a beam that returned nothing
  // Cells this close before a hit are not cleared: a beam grazing a wall crosses the wall's own
  // cells just before its end, which would otherwise erode the wall into gaps.
  double hitGuard{0.05};  // m
  // Cells this close to the robot are never cleared: a sensor that cannot measure near (a depth
  // camera's minimum range) has not seen them free, and what it saw there from farther stays.
  double blindRadius{0.0};  // m
};

enum class Cell : std::uint8_t { Unknown, Free, Occupied };

class LidarGrid {
 public:
  explicit LidarGrid(const GridOptions& options = {});

  // Adds one scan taken at `robot` (base_link in map; the lidar at its centre). Does not allocate.
  // A robot outside the grid adds nothing; beams are cut where they leave it.
  void integrate(const Pose2& robot, const Scan& scan);
  void clear();
  // Test and seeding aid: makes the cell holding `p` certainly occupied (ignored outside the grid).
  void setOccupied(Point p);

  [[nodiscard]] int cells() const noexcept { return n_; }  // per side
  [[nodiscard]] double resolution() const noexcept { return res_; }
  [[nodiscard]] Point origin() const noexcept { return {originX_, originY_}; }  // lower-left corner
  // The cell holding `p`; false outside the grid.
  [[nodiscard]] bool cellOf(Point p, int& ix, int& iy) const noexcept;
  [[nodiscard]] Point centreOf(int ix, int iy) const noexcept {
    return {originX_ + (ix + 0.5) * res_, originY_ + (iy + 0.5) * res_};
  }
  [[nodiscard]] float logOdds(int ix, int iy) const noexcept { return cells_[index(ix, iy)]; }
  [[nodiscard]] bool occupied(int ix, int iy) const noexcept { return logOdds(ix, iy) > options_.occupiedAbove; }
  // The log-odds of row iy, cells() of them (for users that scan the whole grid).
  [[nodiscard]] const float* row(int iy) const noexcept { return cells_.data() + index(0, iy); }
  [[nodiscard]] Cell state(int ix, int iy) const noexcept;
  [[nodiscard]] Cell stateAt(Point p) const noexcept;  // Unknown outside the grid
  // Incremented by every change, so that users of the grid know when to recompute what they derive.
  [[nodiscard]] std::uint64_t revision() const noexcept { return revision_; }
  [[nodiscard]] const GridOptions& options() const noexcept { return options_; }

 private:
  [[nodiscard]] std::size_t index(int ix, int iy) const noexcept {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(ix);
  }
  void castBeam(int x0, int y0, double ex, double ey, bool hit);
  [[nodiscard]] bool blind(int dx, int dy) const noexcept { return dx * dx + dy * dy < blind2_; }

  GridOptions options_;
  double res_;
  int n_;
  double originX_, originY_;
  int blind2_;                // blindRadius squared, in cells
  std::vector<float> cells_;  // row-major, iy * n_ + ix
  std::uint64_t revision_{0};
};

}  // namespace explorb::mapping
