#pragma once
// A world's collision geometry sliced at the robot's heights and rasterised into a 2D grid, with
// a flood fill of the free cells: what the robot could reach from a start (for coverage metrics
// and for checking that a world's rooms connect).
#include <cstdint>
#include <vector>

#include "sim_bridge/simulator/world/World.hpp"

namespace explorb::sim {

struct FreeSpaceGrid {
  float originX{0}, originY{0};  // world position of cell (0, 0)'s corner, m
  float resolution{0.1F};        // m per cell
  int cols{0}, rows{0};
  std::vector<std::uint8_t> occupied;  // row-major; 1 = collision geometry crosses the cell

  // The cell index of (x, y), or -1 outside the grid.
  [[nodiscard]] int cell(float x, float y) const;
  // 1 for every free cell 4-connected to the free cell at (x, y) (all 0 if that one is occupied).
  [[nodiscard]] std::vector<std::uint8_t> reachableFrom(float x, float y) const;
};

// Every collision triangle cut by the planes z = heights[i], the cut segments rasterised at
// `resolution` over the world's footprint grown by `margin`.
FreeSpaceGrid rasteriseCollision(const World& world, const std::vector<float>& heights, float resolution = 0.1F,
                                 float margin = 1.0F);

}  // namespace explorb::sim
