#pragma once
// Small worlds with known geometry for the simulator's unit tests.
#include "sim_bridge/simulator/world/World.hpp"

namespace explorb::sim::test {

inline Mesh box(float x0, float y0, float z0, float x1, float y1, float z1) {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({i & 1 ? x1 : x0, i & 2 ? y1 : y0, i & 4 ? z1 : z0});
  m.triangles = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                 {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  return m;
}

// Inside x in [-3, 3], y in [-2, 2], walls 2.5 m high, and a floor slab that must not count as
// an obstacle. The same boxes are the visual and the collision geometry.
inline World room() {
  World w;
  w.name = "test-room";
  w.collision = {box(3.0F, -2.1F, 0, 3.1F, 2.1F, 2.5F), box(-3.1F, -2.1F, 0, -3.0F, 2.1F, 2.5F),
                 box(-3.1F, 2.0F, 0, 3.1F, 2.1F, 2.5F), box(-3.1F, -2.1F, 0, 3.1F, -2.0F, 2.5F),
                 box(-3.1F, -2.1F, -0.1F, 3.1F, 2.1F, 0.0F)};
  w.visual = w.collision;
  w.materials.push_back({});
  w.minX = -3.1F;
  w.maxX = 3.1F;
  w.minY = -2.1F;
  w.maxY = 2.1F;
  w.ceilingHeight = 2.5F;
  return w;
}

// The room split by a wall at x = 0 from y = -2 to y = 1: the way from left to right is the
// 1 m gap at the top (y in [1, 2]).
inline World roomWithPartition() {
  World w = room();
  w.collision.push_back(box(-0.05F, -2.0F, 0, 0.05F, 1.0F, 2.5F));
  w.visual = w.collision;
  return w;
}

}  // namespace explorb::sim::test
