#pragma once
// proceduralWorld(): the simulator's built-in world (SPEC section 6), used when no world files are
// found. A 12 x 8 m single-storey building of four rooms, deterministic from a seed:
//
//        +----------+-----------+-----------+   y = 4
//        |          |     C     |     D     |
//        |    A     +--door-----+---door----+   y = yb (1.2..1.8)
//        |        door                      |
//        |          |     B  (start 0,0)    |
//        +----------+-----------------------+   y = -4
//      x = -6     x = xa (-2.4..-1.6)      x = 6         (C | D split at xc = 1.5..2.5)
//
// Walls 0.1 m thick and 2.5-3 m high (seeded); 0.9 m door gaps (A-B, B-C, B-D always, C-D and A-C
// by the seed) under lintels at 2.05 m, so every room is reachable; furniture boxes against the
// walls and a table in A, clear of doors and at least 1 m from the start (0, 0). Each room's walls
// carry their own procedural texture (random rectangles, discs, lines, triangles: ORB finds
// corners everywhere), the outside and the floor theirs. Visual and collision meshes both (the
// floor quad is in both, as the AWS worlds' floors are). Same seed -> byte-identical World.
#include <cstdint>
#include <vector>

#include "sim_bridge/simulator/world/World.hpp"

namespace explorb::sim {

struct ProceduralRect {
  float minX{0}, maxX{0}, minY{0}, maxY{0};
};

struct ProceduralLayout {
  std::vector<ProceduralRect> rooms;      // free interiors between the wall faces: A, B, C, D
  std::vector<ProceduralRect> doors;      // the gaps through the walls
  std::vector<ProceduralRect> furniture;  // footprints of the furniture boxes
  float wallHeight{2.7F};
  float wallThickness{0.1F};
};

// The plan proceduralWorld(seed) builds (cheap: no meshes, no textures).
ProceduralLayout proceduralLayout(std::uint32_t seed);

World proceduralWorld(std::uint32_t seed);

}  // namespace explorb::sim
