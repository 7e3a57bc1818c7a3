#include "sim_bridge/simulator/world/WorldLoader.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include "sim_bridge/simulator/world/MeshImport.hpp"
#include "sim_bridge/simulator/world/PathResolve.hpp"
#include "sim_bridge/simulator/world/Pose.hpp"
#include "sim_bridge/simulator/world/SdfXml.hpp"
#include "sim_bridge/simulator/world/Textures.hpp"

namespace explorb::sim {

namespace {

namespace fs = std::filesystem;
using detail::childText;
using detail::colourOf;
using detail::numbers;
using detail::Pose;
using detail::poseOf;
using tinyxml2::XMLElement;

constexpr int kMaxDepth = 8;  // nested models/includes
// Models placed in all (the AWS worlds place a few hundred): depth alone does not bound a world
// whose models include others many times over (n includes a level, 8 levels: n^8).
constexpr int kMaxModels = 20000;

struct Bounds {
  std::array<float, 3> lo{std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                          std::numeric_limits<float>::max()};
  std::array<float, 3> hi{-std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
                          -std::numeric_limits<float>::max()};
  void add(const Vec3f& v) {
    const std::array<float, 3> p{v.x, v.y, v.z};
    for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], p[i]), hi[i] = std::max(hi[i], p[i]);
  }
  void add(const Bounds& b) {
    for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], b.lo[i]), hi[i] = std::max(hi[i], b.hi[i]);
  }
  [[nodiscard]] bool empty() const { return lo[0] > hi[0]; }
  [[nodiscard]] bool inside(const std::array<float, 3>& a, const std::array<float, 3>& b) const {
    for (int i = 0; i < 3; ++i) {
      if (!(lo[i] >= a[i] && hi[i] <= b[i])) return false;
    }
    return true;
  }
};

Bounds boundsOf(const Mesh& m) {
  Bounds b;
  for (const Vec3f& v : m.vertices) b.add(v);
  return b;
}

struct Context {  // the model being read: where its relative names resolve
  fs::path modelDir;
  std::string modelName;
};

struct Instance {  // one model placed by the world file
  std::string name;
  bool wall{false};
  std::vector<Mesh> visual, collision;
};

class Loader {
 public:
  Loader(const WorldLoadOptions& options, fs::path root, std::vector<std::string>& notes)
      : options_(options), root_(std::move(root)), models_(root_ / "models"), notes_(notes) {
    world.materials.push_back(Material{});
    materialCache_[{0.7F, 0.7F, 0.7F, -1}] = 0;
  }

  void placeTop(const XMLElement& e, bool isInclude) {
    Instance inst;
    const char* name = isInclude ? childText(e, "name") : e.Attribute("name");
    inst.name = name != nullptr ? detail::trim(name) : "";
    const Context ctx{root_, "world"};
    if (isInclude) {
      include(e, Pose{}, ctx, inst, 0);
    } else {
      model(e, Pose{}, nullptr, ctx, inst, 0);
    }
    cullAndAdd(inst);
  }

  void finish() {
    const Bounds& b = wallBounds_.empty() ? visualBounds_ : wallBounds_;
    if (b.empty()) return;
    world.minX = b.lo[0], world.maxX = b.hi[0], world.minY = b.lo[1], world.maxY = b.hi[1];
    if (b.hi[2] > 1.0F) world.ceilingHeight = b.hi[2];
  }

  World world;

 private:
  void model(const XMLElement& m, const Pose& parent, const Pose* override, const Context& ctx, Instance& inst,
             int depth) {
    if (depth > kMaxDepth) return;
    if (++placed_ > kMaxModels) {
      substitute("kMaxModels", "more than " + std::to_string(kMaxModels) +
                                   " models placed (models that include each other?) -> the rest not placed");
      return;
    }
    const Pose pose = parent * (override != nullptr ? *override : poseOf(m));
    const char* name = m.Attribute("name");
    if (name != nullptr && inst.name.empty()) inst.name = name;
    if (name != nullptr && detail::toLower(name).find("wall") != std::string::npos) inst.wall = true;
    for (const XMLElement* l = m.FirstChildElement("link"); l != nullptr; l = l->NextSiblingElement("link")) {
      const Pose linkPose = pose * poseOf(*l);
      for (const char* tag : {"visual", "collision"}) {
        for (const XMLElement* g = l->FirstChildElement(tag); g != nullptr; g = g->NextSiblingElement(tag)) {
          geometry(*g, *l, linkPose, tag[0] == 'v', ctx, inst);
        }
      }
    }
    for (const XMLElement* i = m.FirstChildElement("include"); i != nullptr; i = i->NextSiblingElement("include")) {
      include(*i, pose, ctx, inst, depth + 1);
    }
    for (const XMLElement* c = m.FirstChildElement("model"); c != nullptr; c = c->NextSiblingElement("model")) {
      model(*c, pose, nullptr, ctx, inst, depth + 1);
    }
  }

  void include(const XMLElement& inc, const Pose& parent, const Context& ctx, Instance& inst, int depth) {
    const char* uri = childText(inc, "uri");
    if (uri == nullptr || depth > kMaxDepth) return;
    const fs::path expected = detail::uriToPath(uri, root_, models_, ctx.modelDir);
    const std::optional<fs::path> dir = detail::findCaseInsensitive(expected);
    if (!dir) {
      substitute(expected.string(), "model " + detail::trim(uri) + " not found (expected " +
                                        detail::displayPath(expected, root_) + ") -> nothing placed");
      return;
    }
    std::string sdfName = "model.sdf";
    tinyxml2::XMLDocument config;
    if (config.LoadFile((*dir / "model.config").c_str()) == tinyxml2::XML_SUCCESS) {
      const XMLElement* mc = config.FirstChildElement("model");
      const char* s = mc != nullptr ? childText(*mc, "sdf") : nullptr;
      if (s != nullptr) sdfName = detail::trim(s);
    }
    const fs::path sdfPath = detail::findCaseInsensitive(*dir / sdfName).value_or(*dir / sdfName);
    tinyxml2::XMLDocument doc;
    const XMLElement* sdf = nullptr;
    if (doc.LoadFile(sdfPath.c_str()) == tinyxml2::XML_SUCCESS) sdf = doc.FirstChildElement("sdf");
    const XMLElement* m = sdf != nullptr ? sdf->FirstChildElement("model") : nullptr;
    if (m == nullptr) {
      substitute(sdfPath.string(),
                 detail::displayPath(sdfPath, root_) + " missing or not an SDF <model> -> nothing placed");
      return;
    }
    const std::string modelName = dir->filename().string();
    if (detail::toLower(modelName).find("wall") != std::string::npos) inst.wall = true;
    const char* name = childText(inc, "name");
    if (name != nullptr && inst.name.empty()) inst.name = detail::trim(name);
    if (inst.name.empty()) inst.name = modelName;
    const Pose incPose = poseOf(inc);
    const bool hasPose = inc.FirstChildElement("pose") != nullptr;  // replaces the model's own
    model(*m, parent, hasPose ? &incPose : nullptr, Context{*dir, modelName}, inst, depth);
  }

  // A <visual>/<collision> element of `link`.
  void geometry(const XMLElement& item, const XMLElement& link, const Pose& linkPose, bool visual, const Context& ctx,
                Instance& inst) {
    const XMLElement* g = item.FirstChildElement("geometry");
    if (g == nullptr) return;
    std::vector<Mesh>& out = visual ? inst.visual : inst.collision;
    const Pose pose = linkPose * poseOf(item);
    if (const XMLElement* mesh = g->FirstChildElement("mesh"); mesh != nullptr) {
      emitMeshFile(*mesh, item, link, linkPose, visual, ctx, inst);
      return;
    }
    detail::LocalMesh local;
    std::string kind;
    if (const XMLElement* e = g->FirstChildElement("box"); e != nullptr) {
      const std::vector<double> s = numbers(childText(*e, "size"));
      if (s.size() != 3) return;
      local = detail::makeBox(s[0], s[1], s[2]);
      kind = "box";
    } else if (const XMLElement* e2 = g->FirstChildElement("sphere"); e2 != nullptr) {
      const std::vector<double> r = numbers(childText(*e2, "radius"));
      if (r.empty()) return;
      local = detail::makeSphere(r[0]);
      kind = "sphere";
    } else if (const XMLElement* e3 = g->FirstChildElement("cylinder"); e3 != nullptr) {
      const std::vector<double> r = numbers(childText(*e3, "radius"));
      const std::vector<double> l = numbers(childText(*e3, "length"));
      if (r.empty() || l.empty()) return;
      local = detail::makeCylinder(r[0], l[0]);
      kind = "cylinder";
    } else {
      const XMLElement* other = g->FirstChildElement();
      notes_.push_back(inst.name + ": " + (other != nullptr ? other->Name() : "empty") + " geometry of " +
                       ctx.modelName + " skipped");
      return;
    }
    const int material = visual ? materialOf(colourOf(item, {0.7F, 0.7F, 0.7F}), -1) : 0;
    emit(local, pose, {1, 1, 1}, material, inst.name + "/" + kind, out);
  }

  void emitMeshFile(const XMLElement& mesh, const XMLElement& item, const XMLElement& link, const Pose& linkPose,
                    bool visual, const Context& ctx, Instance& inst) {
    const char* uri = childText(mesh, "uri");
    if (uri == nullptr) return;
    const fs::path expected = detail::uriToPath(uri, root_, models_, ctx.modelDir);
    std::optional<fs::path> found = detail::findCaseInsensitive(expected);
    const detail::LocalFile* file = found ? meshFile(*found) : nullptr;
    Pose pose = linkPose * poseOf(item);
    std::vector<double> scale = numbers(childText(mesh, "scale"));
    if (file == nullptr) {  // the link's other geometry (collision for a visual) stands in
      const std::string key = found ? found->string() : expected.string();
      std::string standIn = "nothing stands in";
      const char* other = visual ? "collision" : "visual";
      for (const XMLElement* o = link.FirstChildElement(other); o != nullptr && file == nullptr;
           o = o->NextSiblingElement(other)) {
        const XMLElement* g = o->FirstChildElement("geometry");
        const XMLElement* m = g != nullptr ? g->FirstChildElement("mesh") : nullptr;
        const char* u = m != nullptr ? childText(*m, "uri") : nullptr;
        if (u == nullptr) continue;
        found = detail::findCaseInsensitive(detail::uriToPath(u, root_, models_, ctx.modelDir));
        file = found ? meshFile(*found) : nullptr;
        if (file == nullptr) continue;
        pose = linkPose * poseOf(*o);
        scale = numbers(childText(*m, "scale"));
        standIn = std::string(other) + " mesh " + found->filename().string() + " stands in";
      }
      const auto error = meshErrors_.find(key);
      const std::string problem = error != meshErrors_.end() ? " unreadable (" + error->second + ")" : " missing";
      substitute(key, detail::displayPath(expected, root_) + problem + " -> " + standIn);
      if (file == nullptr) return;
    }
    const std::array<double, 3> s =
        scale.size() == 3 ? std::array<double, 3>{scale[0], scale[1], scale[2]} : std::array<double, 3>{1, 1, 1};
    const fs::path meshDir = found->parent_path();
    for (const detail::LocalMesh& local : file->meshes) {
      int material = 0;
      if (visual && local.material >= 0) {
        material = materialFor(file->materials[static_cast<std::size_t>(local.material)], meshDir, ctx);
      }
      emit(local, pose, s, material, inst.name + "/" + found->filename().string(),
           visual ? inst.visual : inst.collision);
    }
  }

  const detail::LocalFile* meshFile(const fs::path& path) {
    auto it = meshCache_.find(path.string());
    if (it == meshCache_.end()) {
      std::string error;
      it = meshCache_.emplace(path.string(), detail::importMeshFile(path, error)).first;
      if (!it->second) meshErrors_[path.string()] = error;
    }
    return it->second ? &*it->second : nullptr;
  }

  static void emit(const detail::LocalMesh& local, const Pose& pose, const std::array<double, 3>& scale, int material,
                   std::string source, std::vector<Mesh>& out) {
    Mesh m;
    m.source = std::move(source);
    m.vertices.reserve(local.vertices.size());
    for (const Vec3f& v : local.vertices) m.vertices.push_back(pose.apply(v, scale));
    m.triangles = local.triangles;
    if (material != 0) m.uvs = local.uvs;
    m.material = material;
    out.push_back(std::move(m));
  }

  int materialFor(const detail::LocalMaterial& lm, const fs::path& meshDir, const Context& ctx) {
    return materialOf(lm.diffuse, lm.texture.empty() ? -1 : texture(lm.texture, meshDir, ctx));
  }

  int materialOf(const std::array<float, 3>& diffuse, int texture) {
    const auto key = std::make_tuple(diffuse[0], diffuse[1], diffuse[2], texture);
    if (auto it = materialCache_.find(key); it != materialCache_.end()) return it->second;
    const int index = static_cast<int>(world.materials.size());
    world.materials.push_back(Material{diffuse, texture});
    materialCache_[key] = index;
    return index;
  }

  // A DAE texture path: relative to the DAE's folder, else its basename under the model's
  // materials/textures/ (the portraits name ../../../../photos/X.jpg).
  int texture(const std::string& written, const fs::path& meshDir, const Context& ctx) {
    std::string w = detail::trim(written);
    if (w.starts_with("file://")) w = w.substr(7);
    if (w.empty() || w[0] == '*') return -1;  // embedded textures: not used by these worlds
    const fs::path expected = fs::path(w).is_absolute() ? fs::path(w) : meshDir / w;
    const fs::path fallback = ctx.modelDir / "materials" / "textures" / fs::path(w).filename();
    std::optional<fs::path> found = detail::findCaseInsensitive(expected);
    if (!found) found = detail::findCaseInsensitive(fallback);
    const std::string key = found ? found->string() : fallback.lexically_normal().string();
    if (auto it = textureCache_.find(key); it != textureCache_.end()) return it->second;
    cv::Mat img;
    if (found && options_.loadTextures) {
      img = detail::loadTextureRgb(*found);
      if (img.empty()) substitute(key, detail::displayPath(*found, root_) + " cannot be decoded -> procedural texture");
    } else if (!found) {
      const bool differs = expected.lexically_normal() != fallback.lexically_normal();
      substitute(key, detail::displayPath(fallback, root_) + " missing" +
                          (differs ? " (the DAE names " + w + ")" : "") +
                          (options_.loadTextures ? " -> procedural texture" : " (textures not loaded)"));
    }
    int index = -1;
    if (options_.loadTextures) {
      if (img.empty()) img = detail::substituteTexture(fs::path(w).filename().string());
      index = static_cast<int>(world.textures.size());
      world.textures.push_back(std::move(img));
    }
    textureCache_[key] = index;
    return index;
  }

  void substitute(const std::string& key, const std::string& message) {
    if (substituted_.insert(key).second) world.substitutions.push_back(message);
  }

  void cullAndAdd(Instance& inst) {
    std::size_t dropped = 0;
    Bounds droppedBounds;
    Bounds kept;
    for (std::vector<Mesh>* list : {&inst.visual, &inst.collision}) {
      std::erase_if(*list, [&](const Mesh& m) {
        const Bounds b = boundsOf(m);
        if (b.empty() || b.inside(options_.cullMin, options_.cullMax)) return false;
        ++dropped;
        droppedBounds.add(b);
        return true;
      });
    }
    if (dropped > 0) {
      std::ostringstream s;
      s << inst.name << ": " << dropped << " mesh(es) outside the culling box dropped (they span z "
        << droppedBounds.lo[2] << ".." << droppedBounds.hi[2] << " m)";
      notes_.push_back(s.str());
    }
    if (inst.visual.empty() && inst.collision.empty()) return;
    for (const Mesh& m : inst.visual) kept.add(boundsOf(m));
    visualBounds_.add(kept);
    if (inst.wall) wallBounds_.add(kept);
    ++world.models;
    for (Mesh& m : inst.visual) world.visual.push_back(std::move(m));
    for (Mesh& m : inst.collision) world.collision.push_back(std::move(m));
  }

  const WorldLoadOptions& options_;
  fs::path root_, models_;
  std::vector<std::string>& notes_;
  std::map<std::string, std::optional<detail::LocalFile>> meshCache_;
  std::map<std::string, std::string> meshErrors_;
  int placed_{0};  // models placed so far (kMaxModels)
  std::map<std::string, int> textureCache_;
  std::map<std::tuple<float, float, float, int>, int> materialCache_;
  std::set<std::string> substituted_;
  Bounds visualBounds_, wallBounds_;
};

}  // namespace

std::string worldFilePath(const std::string& nameOrPath, const std::string& dataDir) {
  if (nameOrPath == "house") return (fs::path(dataDir) / "small-house/worlds/small_house.world").string();
  if (nameOrPath == "bookstore") return (fs::path(dataDir) / "bookstore/worlds/bookstore.world").string();
  return nameOrPath;
}

std::variant<World, std::string> loadWorld(const std::string& nameOrPath, const WorldLoadOptions& options) {
  std::vector<std::string> notes;
  return loadWorld(nameOrPath, options, notes);
}

std::variant<World, std::string> loadWorld(const std::string& nameOrPath, const WorldLoadOptions& options,
                                           std::vector<std::string>& notes) {
  const fs::path file = worldFilePath(nameOrPath, options.dataDir);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    return "world file '" + file.string() + "' not found (expected an SDF .world file" +
           (file.string() != nameOrPath ? " for '" + nameOrPath + "' under the data folder '" + options.dataDir + "'"
                                        : std::string()) +
           ")";
  }
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS) {
    return "world file '" + file.string() + "' is not valid XML (expected an SDF world): " +
           (doc.ErrorStr() != nullptr ? doc.ErrorStr() : "parse error");
  }
  const XMLElement* sdf = doc.FirstChildElement("sdf");
  const XMLElement* world = sdf != nullptr ? sdf->FirstChildElement("world") : nullptr;
  if (world == nullptr) return "world file '" + file.string() + "' has no <sdf><world> element (expected an SDF world)";

  const fs::path dir = file.parent_path();
  const fs::path root = fs::is_directory(dir / "models", ec) ? dir : dir.parent_path();
  Loader loader(options, root, notes);
  for (const XMLElement* e = world->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    const std::string_view tag = e->Name();
    if (tag == "model" || tag == "include") loader.placeTop(*e, tag == "include");
  }
  if (loader.world.models == 0) {
    return "world file '" + file.string() +
           "' placed no geometry (expected <model>/<include> elements "
           "whose models are under '" +
           (root / "models").string() + "')";
  }
  loader.finish();
  loader.world.name = file.stem().string();
  return std::move(loader.world);
}

}  // namespace explorb::sim
