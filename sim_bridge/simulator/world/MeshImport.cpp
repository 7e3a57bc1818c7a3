#include "sim_bridge/simulator/world/MeshImport.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <map>
#include <numbers>

namespace explorb::sim::detail {

namespace {

// Appends `mesh` (transformed by `m`) to `out`, keeping uvs either empty or one per vertex. Its
// faces' indices were checked against its vertices (checkIndices).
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

// "" when every face of `mesh` indexes its own vertices, else what is wrong.
std::string checkIndices(const aiMesh& mesh, unsigned index) {
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    for (unsigned k = 0; k < face.mNumIndices; ++k) {
      if (face.mIndices[k] >= mesh.mNumVertices) {
        return "mesh " + std::to_string(index) + " face " + std::to_string(f) + " indexes vertex " +
               std::to_string(face.mIndices[k]) + " of " + std::to_string(mesh.mNumVertices);
      }
    }
  }
  return "";
}

constexpr int kMaxNodeDepth = 64;  // a scene graph deeper than this is not a model: refused, not recursed into

// The scene graph's meshes into `out`, each by its material; "" or what in the scene is wrong (a
// mesh, material or vertex index out of range: Assimp passes what the file says).
std::string walk(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, LocalFile& out, int depth) {
  if (depth > kMaxNodeDepth) return "the scene graph is deeper than " + std::to_string(kMaxNodeDepth) + " nodes";
  const aiMatrix4x4 m = parent * node.mTransformation;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const unsigned index = node.mMeshes[i];
    if (index >= scene.mNumMeshes) {
      return "a node names mesh " + std::to_string(index) + " of " + std::to_string(scene.mNumMeshes);
    }
    const aiMesh* mesh = scene.mMeshes[index];
    if (mesh == nullptr || (mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    if (mesh->mMaterialIndex >= out.meshes.size()) {
      return "mesh " + std::to_string(index) + " names material " + std::to_string(mesh->mMaterialIndex) + " of " +
             std::to_string(out.meshes.size());
    }
    if (std::string e = checkIndices(*mesh, index); !e.empty()) return e;
    appendMesh(*mesh, m, out.meshes[mesh->mMaterialIndex]);
  }
  for (unsigned i = 0; i < node.mNumChildren; ++i) {
    if (node.mChildren[i] == nullptr) continue;
    if (std::string e = walk(scene, *node.mChildren[i], m, out, depth + 1); !e.empty()) return e;
  }
  return "";
}

enum class Token : std::uint8_t { Text, Number, Index };

// XML's white space (its S production: space, tab, CR, LF), the only separators Assimp's readers
// skip: a form feed between two indices once made it read garbage and ask for 1.6 GB (fuzzing).
bool xmlSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// The tokens of `text` between XML white space; `ok` false when one is not of `kind` (Number: what
// strtod reads whole; Index: decimal digits only, what Assimp's index reader expects).
std::size_t tokens(const char* text, Token kind, bool& ok) {
  std::size_t n = 0;
  ok = true;
  for (const char* p = text == nullptr ? "" : text; *p != '\0';) {
    while (*p != '\0' && xmlSpace(*p)) ++p;
    if (*p == '\0') break;
    const char* start = p;
    bool digits = true;
    for (; *p != '\0' && !xmlSpace(*p); ++p) {
      digits = digits && std::isdigit(static_cast<unsigned char>(*p)) != 0;
    }
    if (kind == Token::Number) {
      char* end = nullptr;
      (void)std::strtod(start, &end);
      ok = ok && end == p;
    } else if (kind == Token::Index) {
      ok = ok && digits;
    }
    ++n;
  }
  return n;
}

std::uint64_t attribute(const tinyxml2::XMLElement& e, const char* name, std::uint64_t fallback) {
  return e.Attribute(name) == nullptr ? fallback : e.Unsigned64Attribute(name, UINT64_MAX);
}

// Assimp 5.2's COLLADA parser trusts the counts a file states: an array shorter than its count or
// than an accessor reads, or <p> indices fewer than count x inputs, make it read through a null
// pointer or allocate gigabytes (found by tests/fuzz, fuzz_collada and fuzz_sdf_world). So the
// counts are checked first: the file is well-formed XML, every array holds `count` values, every
// accessor's values lie in its array, every primitive's <p> holds count x vertices x inputs
// indices. "" when they agree.
std::string checkColladaCounts(const std::filesystem::path& file) {
  tinyxml2::XMLDocument doc;
  // Not well-formed XML is refused too: Assimp's own, laxer XML reading would skip these checks.
  if (doc.LoadFile(file.string().c_str()) != tinyxml2::XML_SUCCESS) {
    return file.string() + ": not valid XML (" + doc.ErrorStr() + ")";
  }
  std::map<std::string, std::uint64_t> arrays;  // id -> count
  std::vector<const tinyxml2::XMLElement*> stack{doc.RootElement()};
  std::vector<const tinyxml2::XMLElement*> accessors, primitives;
  const std::string where = file.string() + ": ";
  while (!stack.empty()) {
    const tinyxml2::XMLElement* e = stack.back();
    stack.pop_back();
    if (e == nullptr) continue;
    const std::string name = e->Name();
    // The numbers Assimp sizes its arrays by: decimal digits only, as its reader takes them (tinyxml2
    // would skip leading white space Assimp does not: a count of "\f12" was 12 here and 0 there).
    for (const char* a : {"count", "stride", "offset"}) {
      const char* v = e->Attribute(a);
      if (v != nullptr && (*v == '\0' || std::strspn(v, "0123456789") != std::strlen(v))) {
        return where + "<" + name + "> " + a + " is not a whole number";
      }
    }
    if (name.size() > 6 && name.ends_with("_array") && e->Attribute("count") != nullptr) {
      bool numeric = true;
      const bool text = name == "Name_array" || name == "IDREF_array";
      const std::size_t n = tokens(e->GetText(), text ? Token::Text : Token::Number, numeric);
      const std::uint64_t count = attribute(*e, "count", 0);
      if (n != count) {
        return where + "<" + name + "> count " + std::to_string(count) + ", but it holds " + std::to_string(n) +
               " values";
      }
      if (!numeric) return where + "<" + name + "> holds a non-number";
      if (e->Attribute("id") != nullptr) arrays[e->Attribute("id")] = count;
    } else if (name == "accessor") {
      accessors.push_back(e);
    } else if (name == "triangles" || name == "polylist" || name == "lines" || name == "polygons" ||
               name == "linestrips" || name == "tristrips" || name == "trifans") {
      primitives.push_back(e);
    }
    for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
      stack.push_back(c);
    }
  }
  for (const tinyxml2::XMLElement* a : accessors) {
    const char* source = a->Attribute("source");
    if (source == nullptr || source[0] != '#') continue;  // Assimp refuses it itself
    const auto it = arrays.find(source + 1);
    if (it == arrays.end()) return where + "<accessor source=\"" + source + "\"> names no array of the file";
    const std::uint64_t count = attribute(*a, "count", UINT64_MAX), stride = attribute(*a, "stride", 1),
                        offset = attribute(*a, "offset", 0);
    if (count > it->second || offset > it->second ||
        (count > 0 && (stride == 0 || stride > it->second || count * stride + offset > it->second))) {
      return where + "<accessor source=\"" + source + "\"> reads beyond the array's " + std::to_string(it->second) +
             " values";
    }
  }
  for (const tinyxml2::XMLElement* p : primitives) {
    const std::string name = p->Name();
    std::uint64_t inputs = 0;
    for (const auto* in = p->FirstChildElement("input"); in != nullptr; in = in->NextSiblingElement("input")) {
      inputs = std::max(inputs, attribute(*in, "offset", 0) + 1);
    }
    std::uint64_t indices = 0;
    for (const auto* q = p->FirstChildElement("p"); q != nullptr; q = q->NextSiblingElement("p")) {
      bool numeric = true;
      indices += tokens(q->GetText(), Token::Index, numeric);
      if (!numeric) return where + "<" + name + "> has a <p> index that is not a number";
    }
    if (inputs == 0 || inputs > 64 || indices % inputs != 0) {
      return where + "<" + name + "> has " + std::to_string(indices) + " indices for " + std::to_string(inputs) +
             " inputs (expected 1..64 inputs and a multiple)";
    }
    const std::uint64_t count = attribute(*p, "count", 0);
    if (count > indices) {  // also keeps the products below from overflowing
      return where + "<" + name + "> count " + std::to_string(count) + ", but its <p> holds only " +
             std::to_string(indices) + " indices";
    }
    std::uint64_t vertices = 0;  // what count announces, where the element says it
    if (name == "triangles") {
      vertices = 3 * count;
    } else if (name == "lines") {
      vertices = 2 * count;
    } else if (name == "polylist") {
      bool numeric = true;
      const tinyxml2::XMLElement* vc = p->FirstChildElement("vcount");
      const char* text = vc == nullptr ? "" : vc->GetText();
      if (tokens(text, Token::Index, numeric) != count || !numeric) {
        return where + "<polylist> count " + std::to_string(count) + " does not match its <vcount>";
      }
      for (const char* q = text == nullptr ? "" : text; *q != '\0';) {
        char* end = nullptr;
        vertices += std::strtoull(q, &end, 10);
        if (end == q || vertices > indices) break;
        q = end;
      }
    } else {
      continue;  // strips, fans and polygons: one <p> each, no total to check
    }
    if (indices != vertices * inputs) {
      return where + "<" + name + "> count " + std::to_string(count) + " needs " + std::to_string(vertices * inputs) +
             " indices, its <p> holds " + std::to_string(indices);
    }
  }
  return "";
}

}  // namespace

std::optional<LocalFile> importMeshFile(const std::filesystem::path& file, std::string& error) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".dae") {
    if (std::string e = checkColladaCounts(file); !e.empty()) {
      error = std::move(e);
      return std::nullopt;
    }
  }
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                                                              aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    error = file.string() + ": " + importer.GetErrorString();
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
  if (std::string e = walk(*scene, *scene->mRootNode, aiMatrix4x4(), out, 0); !e.empty()) {
    error = file.string() + ": " + e;
    return std::nullopt;
  }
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
