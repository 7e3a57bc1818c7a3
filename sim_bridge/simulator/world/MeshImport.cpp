#include "sim_bridge/simulator/world/MeshImport.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <numbers>

namespace explorb::sim::detail {

namespace {

// Appends `mesh` (transformed by `m`) to `out`, keeping uvs either empty or one per vertex.
void appendMesh(const aiMesh& mesh, const aiMatrix4x4& m, LocalMesh& out) {
  const auto base = static_cast<std::uint32_t>(out.vertices.size());
  const bool hasUv = mesh.HasTextureCoords(0);
  if (hasUv && out.uvs.size() < out.vertices.size()) out.uvs.resize(out.vertices.size());
  for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
    const aiVector3D v = m * mesh.mVertices[i];
    out.vertices.push_back(Vec3f{v.x, v.y, v.z});
    if (hasUv) {
      out.uvs.push_back(Vec2f{mesh.mTextureCoords[0][i].x, mesh.mTextureCoords[0][i].y});
    }
  }
  if (!hasUv && !out.uvs.empty()) out.uvs.resize(out.vertices.size());
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices != 3) continue;  // SortByPType removes the rest; be safe
    out.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
  }
}

void walk(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, LocalFile& out) {
  const aiMatrix4x4 m = parent * node.mTransformation;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh* mesh = scene.mMeshes[node.mMeshes[i]];
    if (mesh == nullptr || (mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    appendMesh(*mesh, m, out.meshes[mesh->mMaterialIndex]);
  }
  for (unsigned i = 0; i < node.mNumChildren; ++i) walk(scene, *node.mChildren[i], m, out);
}

}  // namespace

std::optional<LocalFile> importMeshFile(const std::filesystem::path& file, std::string& error) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    error = importer.GetErrorString();
    return std::nullopt;
  }
  LocalFile out;
  out.materials.resize(scene->mNumMaterials);
  out.meshes.resize(scene->mNumMaterials);
  for (unsigned i = 0; i < scene->mNumMaterials; ++i) {
    const aiMaterial& mat = *scene->mMaterials[i];
    aiColor4D c;
    if (mat.Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) out.materials[i].diffuse = {c.r, c.g, c.b};
    aiString path;
    if (mat.GetTextureCount(aiTextureType_DIFFUSE) > 0 &&
        mat.GetTexture(aiTextureType_DIFFUSE, 0, &path) == AI_SUCCESS) {
      out.materials[i].texture = path.C_Str();
    }
    out.meshes[i].material = static_cast<int>(i);
  }
  walk(*scene, *scene->mRootNode, aiMatrix4x4(), out);
  std::erase_if(out.meshes, [](const LocalMesh& m) { return m.triangles.empty(); });
  return out;
}

LocalMesh makeBox(double sx, double sy, double sz) {
  LocalMesh m;
  const auto hx = static_cast<float>(sx / 2), hy = static_cast<float>(sy / 2), hz = static_cast<float>(sz / 2);
  for (int i = 0; i < 8; ++i) {
    m.vertices.push_back(Vec3f{(i & 1) != 0 ? hx : -hx, (i & 2) != 0 ? hy : -hy, (i & 4) != 0 ? hz : -hz});
  }
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

LocalMesh makeSphere(double radius, int slices, int stacks) {
  LocalMesh m;
  for (int i = 0; i <= stacks; ++i) {
    const double theta = std::numbers::pi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2 * std::numbers::pi * j / slices;
      m.vertices.push_back(Vec3f{static_cast<float>(radius * std::sin(theta) * std::cos(phi)),
                                 static_cast<float>(radius * std::sin(theta) * std::sin(phi)),
                                 static_cast<float>(radius * std::cos(theta))});
    }
  }
  const auto at = [slices](int i, int j) { return static_cast<std::uint32_t>(i * slices + (j % slices)); };
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      if (i > 0) m.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
      if (i + 1 < stacks) m.triangles.push_back({at(i, j + 1), at(i + 1, j), at(i + 1, j + 1)});
    }
  }
  return m;
}

LocalMesh makeCylinder(double radius, double length, int slices) {
  LocalMesh m;
  const auto h = static_cast<float>(length / 2);
  for (int j = 0; j < slices; ++j) {
    const double phi = 2 * std::numbers::pi * j / slices;
    const auto x = static_cast<float>(radius * std::cos(phi)), y = static_cast<float>(radius * std::sin(phi));
    m.vertices.push_back(Vec3f{x, y, -h});
    m.vertices.push_back(Vec3f{x, y, h});
  }
  const auto n = static_cast<std::uint32_t>(slices);
  m.vertices.push_back(Vec3f{0, 0, -h});
  m.vertices.push_back(Vec3f{0, 0, h});
  for (std::uint32_t j = 0; j < n; ++j) {
    const std::uint32_t a = 2 * j, b = 2 * ((j + 1) % n);
    m.triangles.push_back({a, b, a + 1});
    m.triangles.push_back({a + 1, b, b + 1});
    m.triangles.push_back({2 * n, b, a});
    m.triangles.push_back({2 * n + 1, a + 1, b + 1});
  }
  return m;
}

}  // namespace explorb::sim::detail
