#include "sim_bridge/simulator/world/World.hpp"

#include <numeric>

namespace explorb::sim {

namespace {

std::size_t triangles(const std::vector<Mesh>& meshes) {
  return std::accumulate(meshes.begin(), meshes.end(), std::size_t{0},
                         [](std::size_t n, const Mesh& m) { return n + m.triangles.size(); });
}

}  // namespace

std::size_t World::visualTriangles() const { return triangles(visual); }

std::size_t World::collisionTriangles() const { return triangles(collision); }

std::string World::summary() const {
  return name + ": " + std::to_string(models) + " models, " + std::to_string(visualTriangles()) + " visual / " +
         std::to_string(collisionTriangles()) + " collision triangles, " + std::to_string(textures.size()) +
         " textures, " + std::to_string(substitutions.size()) + " substitutions";
}

}  // namespace explorb::sim
