#pragma once
// One Embree 3 scene of a world's visual meshes (plus the ceiling plane the worlds lack), shared
// by the emulated camera and lidar. Hits come back with what shading needs: the mesh, the
// triangle, barycentrics and the geometric normal.
#include <embree3/rtcore.h>

#include <array>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "sim_bridge/simulator/world/World.hpp"

namespace explorb::sim {

struct Hit {
  bool valid{false};
  float t{0};             // distance along the (unit) ray, m
  std::uint32_t mesh{0};  // index into the scene's meshes (World::visual, then the ceiling)
  std::uint32_t triangle{0};
  float u{0}, v{0};  // barycentrics of vertices 1 and 2
  Vec3f normal;      // geometric normal, not normalised, not oriented
};

// Holds pointers into the World's meshes: the World must outlive the scene.
class RayScene {
 public:
  static constexpr std::size_t kMaxMipLevels = 12;
  // Builds the BVH. Error text when Embree refuses (device or geometry creation).
  static std::variant<RayScene, std::string> build(const World& world);
  RayScene(RayScene&& o) noexcept;
  RayScene& operator=(RayScene&&) = delete;
  RayScene(const RayScene&) = delete;
  ~RayScene();

  // A single ray (lidar). Direction must be unit length.
  [[nodiscard]] Hit intersect(const Vec3f& origin, const Vec3f& dir, float tnear, float tfar) const;
  // 16 rays at once (camera tiles, lidar fans); valid[i] = -1 for the rays to trace. `coherent`:
  // the rays share an origin and nearly a direction (a camera tile), Embree may traverse them
  // together.
  void intersect16(const int* valid, RTCRayHit16& rays, bool coherent = false) const;

  // The meshes as the scene indexes them: the world's visual meshes, then the ceiling.
  [[nodiscard]] const std::vector<const Mesh*>& meshes() const noexcept { return meshes_; }
  [[nodiscard]] const Mesh& ceiling() const noexcept { return ceiling_; }
  // Per triangle of meshes()[mesh], the UVs of its three corners (empty when the mesh has none):
  // a textured hit reads one record instead of the triangle's indices and then three vertices.
  [[nodiscard]] const std::vector<std::array<Vec2f, 3>>& cornerUvs(std::uint32_t mesh) const {
    return cornerUvs_[mesh];
  }
  // Per triangle of a mesh (parallel to cornerUvs): texture-coordinate units per metre, the square
  // root of its UV area over its area; what the camera needs to pick a mip level.
  [[nodiscard]] const std::vector<float>& uvPerMetre(std::uint32_t mesh) const { return uvPerMetre_[mesh]; }
  // World texture `i` and its mip levels, each half the size of the one before (area averaged):
  // [0] is the world's own image. Sampling the level whose texels match the pixel's footprint is
  // the camera's anti-aliasing, and keeps its texture reads in the caches.
  [[nodiscard]] const std::vector<cv::Mat>& textureLevels(std::size_t texture) const { return mips_[texture]; }

 private:
  RayScene() = default;
  RTCDevice device_{nullptr};
  RTCScene scene_{nullptr};
  Mesh ceiling_;
  std::vector<const Mesh*> meshes_;
  std::vector<std::vector<std::array<Vec2f, 3>>> cornerUvs_;  // parallel to meshes_
  std::vector<std::vector<float>> uvPerMetre_;                // parallel to meshes_
  std::vector<std::vector<cv::Mat>> mips_;                    // parallel to World::textures
};

}  // namespace explorb::sim
