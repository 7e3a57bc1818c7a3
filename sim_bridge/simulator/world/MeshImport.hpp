#pragma once
// Internal to explorb_sim_world: triangle meshes in a model's own frame, from a mesh file (Assimp)
// or from an SDF primitive.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sim_bridge/simulator/world/World.hpp"

namespace explorb::sim::detail {

struct LocalMesh {
  std::vector<Vec3f> vertices;  // file frame, m (node transforms and the unit scale applied)
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<Vec2f> uvs;  // one per vertex, or empty
  int material{0};         // index into LocalFile::materials (or -1: none)
};

struct LocalMaterial {
  std::array<float, 3> diffuse{0.7F, 0.7F, 0.7F};
  std::string texture;  // diffuse texture as the file names it (relative to the file), or empty
};

struct LocalFile {
  std::vector<LocalMesh> meshes;  // one per material
  std::vector<LocalMaterial> materials;
};

// A COLLADA (or any Assimp-readable) file: Gazebo's z-up kept (the COLLADA up axis ignored),
// the file's unit applied, triangulated, points and lines dropped, the node hierarchy flattened.
// nullopt with `error` set when Assimp cannot read it.
std::optional<LocalFile> importMeshFile(const std::filesystem::path& file, std::string& error);

// SDF primitives, centred on the origin (cylinder along z). No UVs.
LocalMesh makeBox(double sx, double sy, double sz);
LocalMesh makeSphere(double radius, int slices = 32, int stacks = 16);
LocalMesh makeCylinder(double radius, double length, int slices = 32);

}  // namespace explorb::sim::detail
