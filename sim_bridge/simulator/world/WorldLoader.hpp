#pragma once
// loadWorld(): an SDF world (the AWS RoboMaker small house and bookstore, SDF 1.6) as a World of
// triangle meshes in the world frame, with the DAE materials and their decoded textures.
//
// What it handles (see ../shared/data/README.md): <model>/<include> with model:// and file://
// URIs, poses composed down model -> include -> link -> visual/collision (SDF: translation +
// extrinsic X-Y-Z roll/pitch/yaw), <mesh> with <scale>, <box>/<sphere>/<cylinder> with a
// <material><diffuse> colour (<plane> is skipped), COLLADA through Assimp keeping Gazebo's z-up and
// the files' unit, case-insensitive file names, DAE texture paths that point outside the model
// (fallback: the basename under the model's materials/textures/).
// Missing files are substituted once each and listed in World::substitutions: a missing texture by
// a procedural checker seeded by its name, a missing visual mesh by the link's collision mesh (and
// the other way round). Geometry outside options.cullMin..cullMax (a mesh's bounds not entirely
// inside) is dropped, reported in `notes`. The footprint and the ceiling height come from the
// models whose name contains "wall" (all visual geometry if there is none).
//
// Reads files only; prints nothing; no threads. Takes about 1 s per AWS world with textures on.
#include <array>
#include <string>
#include <variant>
#include <vector>

#include "sim_bridge/simulator/world/World.hpp"

namespace explorb::sim {

struct WorldLoadOptions {
  std::string dataDir;       // folder holding small-house/ and bookstore/ (for the names below)
  bool loadTextures = true;  // false: no decoding (materials keep their colours, texture = -1)
  // Culling box, world frame, m: generous around any building, far below BookE_01_009's z = 343 km.
  std::array<float, 3> cullMin{-100.0F, -100.0F, -10.0F};
  std::array<float, 3> cullMax{100.0F, 100.0F, 50.0F};
};

// "house" -> dataDir/small-house/worlds/small_house.world, "bookstore" ->
// dataDir/bookstore/worlds/bookstore.world, anything else is the path of a .world file.
// Models are looked up under the world package's models/ folder (the .world file's folder or its
// parent, whichever holds models/). Returns the World, or a message naming the file and what was
// expected (missing file, not XML, no <sdf><world>, no model placed).
std::variant<World, std::string> loadWorld(const std::string& nameOrPath, const WorldLoadOptions& options);

// The same, with what was dropped or skipped (culled instances, unsupported geometry) in `notes`.
std::variant<World, std::string> loadWorld(const std::string& nameOrPath, const WorldLoadOptions& options,
                                           std::vector<std::string>& notes);

// The .world file loadWorld() reads for `nameOrPath` (for messages and existence checks).
std::string worldFilePath(const std::string& nameOrPath, const std::string& dataDir);

}  // namespace explorb::sim
