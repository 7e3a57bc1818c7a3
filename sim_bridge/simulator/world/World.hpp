#pragma once
// The simulator's world: triangle meshes in the world frame (metres, z up, REP 103), their
// materials and diffuse textures, ready for ray casting. Built by loadWorld() from an SDF world
// (the AWS small house and bookstore) or by proceduralWorld() (the built-in default when no world
// files are found, SPEC section 6).
#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace explorb::sim {

struct Vec3f {
  float x{0}, y{0}, z{0};
};
struct Vec2f {
  float u{0}, v{0};
};

struct Material {
  std::array<float, 3> diffuse{0.7F, 0.7F, 0.7F};  // linear RGB 0..1, used where there is no texture
  int texture{-1};                                 // index into World::textures, -1 = none
};

struct Mesh {
  std::string source;           // model instance and mesh file, for messages
  std::vector<Vec3f> vertices;  // world frame, m
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<Vec2f> uvs;  // one per vertex (texture v not yet flipped), or empty
  int material{0};         // index into World::materials
};

struct World {
  std::string name;             // "small_house", "bookstore", "procedural-<seed>"
  std::vector<Mesh> visual;     // what the camera and the lidar see
  std::vector<Mesh> collision;  // what the robot bumps into (the SDF collision geometry)
  std::vector<Material> materials;
  std::vector<cv::Mat> textures;  // CV_8UC3 RGB (not BGR)
  float ceilingHeight{3.0F};      // m; a ceiling plane is added there (the worlds' ceilings are commented out)
  float minX{0}, maxX{0}, minY{0}, maxY{0};  // footprint of the walls, m
  std::size_t models{0};                     // model instances placed
  std::vector<std::string> substitutions;    // every missing file and what stood in for it, once each

  [[nodiscard]] std::size_t visualTriangles() const;
  [[nodiscard]] std::size_t collisionTriangles() const;
  // "small_house: 61 models, 146213 visual / 12034 collision triangles, 104 textures, 3 substitutions"
  [[nodiscard]] std::string summary() const;
};

}  // namespace explorb::sim
