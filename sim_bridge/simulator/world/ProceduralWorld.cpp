#include "sim_bridge/simulator/world/ProceduralWorld.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "sim_bridge/simulator/world/Textures.hpp"

namespace explorb::sim {

namespace {

using detail::Rng;

constexpr float kT = 0.1F;                             // wall thickness
constexpr float kDoor = 0.9F;                          // door gap width
constexpr float kLintel = 2.05F;                       // underside of the lintels
constexpr float kX0 = -6, kX1 = 6, kY0 = -4, kY1 = 4;  // outer wall centre lines
constexpr float kMinX = kX0 - kT / 2, kMaxX = kX1 + kT / 2, kMinY = kY0 - kT / 2, kMaxY = kY1 + kT / 2;

using Box = std::array<std::array<float, 3>, 2>;  // {lo, hi}

struct Wall {
  bool vertical;  // along y at x = c, else along x at y = c
  float c, a, b;  // centre line, extent along it
  std::vector<std::pair<float, float>> gaps;
};

struct Plan {
  ProceduralLayout layout;
  std::vector<Wall> walls;
  std::vector<Box> furniture;
};

float snap(double v) { return static_cast<float>(std::round(v * 100.0) / 100.0); }  // cm grid

bool overlaps(const ProceduralRect& r, const Box& b, float margin) {
  return b[0][0] < r.maxX + margin && b[1][0] > r.minX - margin && b[0][1] < r.maxY + margin &&
         b[1][1] > r.minY - margin;
}

Plan makePlan(std::uint32_t seed) {
  Rng rng(0xE5A1'0000'0000'0000ULL ^ seed);
  Plan p;
  ProceduralLayout& L = p.layout;
  L.wallThickness = kT;
  L.wallHeight = snap(rng.uniform(2.5, 3.0));
  const float xa = snap(-2.0 + rng.uniform(-0.4, 0.4));
  const float yb = snap(1.5 + rng.uniform(-0.3, 0.3));
  const float xc = snap(2.0 + rng.uniform(-0.5, 0.5));
  const float h = kT / 2;
  p.walls = {{false, kY0, kMinX, kMaxX, {}},    {false, kY1, kMinX, kMaxX, {}},   {true, kX0, kY0 + h, kY1 - h, {}},
             {true, kX1, kY0 + h, kY1 - h, {}}, {true, xa, kY0 + h, kY1 - h, {}}, {false, yb, xa + h, kX1 - h, {}},
             {true, xc, yb + h, kY1 - h, {}}};
  const auto door = [&](std::size_t wall, float lo, float hi) {
    Wall& w = p.walls[wall];
    const float g = snap(rng.uniform(double(lo) + 0.35, double(hi) - 0.35 - double(kDoor)));
    w.gaps.emplace_back(g, g + kDoor);
    L.doors.push_back(w.vertical ? ProceduralRect{w.c - h, w.c + h, g, g + kDoor}
                                 : ProceduralRect{g, g + kDoor, w.c - h, w.c + h});
  };
  door(4, kY0, yb);                           // A-B
  door(5, xa, xc);                            // B-C
  door(5, xc, kX1);                           // B-D
  if (rng.uniform() < 0.5) door(6, yb, kY1);  // C-D
  if (rng.uniform() < 0.5) door(4, yb, kY1);  // A-C
  for (Wall& w : p.walls) std::sort(w.gaps.begin(), w.gaps.end());
  L.rooms = {{kX0 + h, xa - h, kY0 + h, kY1 - h},
             {xa + h, kX1 - h, kY0 + h, yb - h},
             {xa + h, xc - h, yb + h, kY1 - h},
             {xc + h, kX1 - h, yb + h, kY1 - h}};

  // Furniture: boxes against the walls, then a table in A; clear of doors (1 m in front of
  // them), of each other (0.4 m) and of the start (1 m).
  const auto fits = [&](const Box& b) {
    for (const ProceduralRect& d : L.doors) {
      if (overlaps(d, b, 1.0F)) return false;
    }
    for (const Box& f : p.furniture) {
      if (overlaps(ProceduralRect{f[0][0], f[1][0], f[0][1], f[1][1]}, b, 0.4F)) return false;
    }
    const float dx = std::max({b[0][0], -b[1][0], 0.0F}), dy = std::max({b[0][1], -b[1][1], 0.0F});
    return dx * dx + dy * dy > 1.0F;
  };
  for (const ProceduralRect& r : L.rooms) {
    const int wanted = rng.uniformInt(1, 3);
    for (int attempt = 0, placed = 0; attempt < 40 && placed < wanted; ++attempt) {
      const int side = rng.uniformInt(0, 3);  // 0: -y wall, 1: +y, 2: -x, 3: +x
      const float w = snap(rng.uniform(0.5, 1.4)), d = snap(rng.uniform(0.35, 0.7));
      const float height = snap(rng.uniform(0.4, 1.8));
      const bool alongX = side < 2;
      const float lo = alongX ? r.minX : r.minY, hi = alongX ? r.maxX : r.maxY;
      if (hi - lo < w + 0.1F) continue;
      const float s = snap(rng.uniform(double(lo) + 0.05, double(hi) - 0.05 - double(w)));
      Box b{};
      if (alongX) {
        const float y = side == 0 ? r.minY + 0.02F : r.maxY - 0.02F - d;
        b = {{{s, y, 0.0F}, {s + w, y + d, height}}};
      } else {
        const float x = side == 2 ? r.minX + 0.02F : r.maxX - 0.02F - d;
        b = {{{x, s, 0.0F}, {x + d, s + w, height}}};
      }
      if (fits(b)) p.furniture.push_back(b), ++placed;
    }
  }
  const ProceduralRect& a = L.rooms[0];
  for (int attempt = 0; attempt < 20; ++attempt) {
    const float cx = snap(double(a.minX + a.maxX) / 2 + rng.uniform(-0.3, 0.3));
    const float cy = snap(double(a.minY + a.maxY) / 2 + rng.uniform(-1.0, 1.0));
    const float w = snap(rng.uniform(0.8, 1.2)), d = snap(rng.uniform(0.6, 0.9));
    const Box b{{{cx - w / 2, cy - d / 2, 0.0F}, {cx + w / 2, cy + d / 2, 0.75F}}};
    if (fits(b)) {
      p.furniture.push_back(b);
      break;
    }
  }
  for (const Box& f : p.furniture) L.furniture.push_back({f[0][0], f[1][0], f[0][1], f[1][1]});
  return p;
}

enum MaterialId : int { kRoomA = 1, kExterior = 5, kFrame = 6, kFloor = 7, kFurniture = 8 };  // +1 furniture

class Builder {
 public:
  Builder(const Plan& plan, World& world) : plan_(plan), world_(world) {}

  // The visible faces of `b`; `roomFaces`: faces take the texture of the room they face.
  void box(const Box& b, bool roomFaces, int material, const std::string& what) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int side = 0; side < 2; ++side) {
        if (axis == 2 && side == 0 && b[0][2] <= 0.0F) continue;  // on the floor: never seen
        const int i = (axis + 1) % 3, j = (axis + 2) % 3;
        std::array<std::array<float, 3>, 4> q{};
        for (int k = 0; k < 4; ++k) {
          q[k][axis] = b[side][axis];
          q[k][i] = b[(k == 1 || k == 2) ? 1 : 0][i];
          q[k][j] = b[(k >= 2) ? 1 : 0][j];
        }
        int m = material;
        if (roomFaces && axis < 2) {
          std::array<float, 3> probe{(b[0][0] + b[1][0]) / 2, (b[0][1] + b[1][1]) / 2, 0};
          probe[axis] = b[side][axis] + (side == 1 ? 0.06F : -0.06F);
          m = faceMaterial(probe[0], probe[1]);
        }
        quad(m, q, axis, side, what);
      }
    }
  }

  void quad(int m, const std::array<std::array<float, 3>, 4>& q, int axis, int side, const std::string& what) {
    Mesh& mesh = meshes_[m];
    if (mesh.source.empty()) mesh.source = "procedural/" + what, mesh.material = m;
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    for (const auto& v : q) {
      mesh.vertices.push_back(Vec3f{v[0], v[1], v[2]});
      mesh.uvs.push_back(uv(m, v, axis, side));
    }
    mesh.triangles.push_back({base, base + 1, base + 2});
    mesh.triangles.push_back({base, base + 2, base + 3});
  }

  void finish() {
    for (auto& [m, mesh] : meshes_) world_.visual.push_back(std::move(mesh));
  }

 private:
  [[nodiscard]] int faceMaterial(float x, float y) const {
    for (std::size_t r = 0; r < plan_.layout.rooms.size(); ++r) {
      const ProceduralRect& room = plan_.layout.rooms[r];
      if (x >= room.minX && x <= room.maxX && y >= room.minY && y <= room.maxY) return kRoomA + static_cast<int>(r);
    }
    const bool outside = x < kMinX || x > kMaxX || y < kMinY || y > kMaxY;
    return outside ? kExterior : kFrame;  // not in a room nor outside: a door jamb
  }

  [[nodiscard]] Vec2f uv(int m, const std::array<float, 3>& v, int axis, int side) const {
    if (m == kFloor) return {(v[0] - kMinX) / (kMaxX - kMinX), (v[1] - kMinY) / (kMaxY - kMinY)};
    if (m >= kRoomA && m <= kExterior && axis < 2) {  // one quarter of the texture per facing
      const float s = axis == 0 ? (v[1] - kMinY) / (kMaxY - kMinY) : (v[0] - kMinX) / (kMaxX - kMinX);
      const auto band = static_cast<float>(axis * 2 + side);
      return {(band + s) / 4.0F, v[2] / plan_.layout.wallHeight};
    }
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;  // 1 m per texture repeat
    return {v[i], v[j]};
  }

  const Plan& plan_;
  World& world_;
  std::map<int, Mesh> meshes_;
};

Mesh collisionBox(const Box& b, std::string source) {
  Mesh m;
  m.source = std::move(source);
  for (int k = 0; k < 8; ++k) {
    m.vertices.push_back(Vec3f{b[k & 1][0], b[(k >> 1) & 1][1], b[(k >> 2) & 1][2]});
  }
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

void addTextures(Rng& rng, World& world) {
  static constexpr std::array<std::array<std::uint8_t, 3>, 6> kPalette{
      {{205, 195, 160}, {150, 185, 215}, {215, 165, 160}, {165, 205, 155}, {200, 170, 215}, {190, 190, 185}}};
  std::array<std::size_t, 6> order{0, 1, 2, 3, 4, 5};
  for (std::size_t i = order.size() - 1; i > 0; --i) {
    std::swap(order[i], order[static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(i)))]);
  }
  const auto colour = [&](std::size_t i) {
    const auto& c = kPalette[order[i]];
    return cv::Vec3b(c[0], c[1], c[2]);
  };
  world.materials.assign(1, Material{});
  for (std::size_t r = 0; r < 5; ++r) {  // rooms A-D, then the outside
    world.textures.push_back(detail::featureTexture(rng, 4096, 512, colour(r), r < 4 ? 1600 : 600));
  }
  world.textures.push_back(detail::featureTexture(rng, 256, 256, cv::Vec3b(120, 85, 50), 60));  // frames
  world.textures.push_back(detail::floorTexture(rng, 2048, 1376));
  world.textures.push_back(detail::featureTexture(rng, 512, 512, cv::Vec3b(150, 110, 70), 160));
  world.textures.push_back(detail::featureTexture(rng, 512, 512, cv::Vec3b(90, 100, 120), 160));
  for (std::size_t t = 0; t < world.textures.size(); ++t) {
    world.materials.push_back(Material{{0.7F, 0.7F, 0.7F}, static_cast<int>(t)});
  }
}

}  // namespace

ProceduralLayout proceduralLayout(std::uint32_t seed) { return makePlan(seed).layout; }

World proceduralWorld(std::uint32_t seed) {
  const Plan plan = makePlan(seed);
  const float H = plan.layout.wallHeight;
  World world;
  world.name = "procedural-" + std::to_string(seed);
  Rng rng(0x7E47'0000'0000'0000ULL ^ seed);
  addTextures(rng, world);

  Builder visual(plan, world);
  Mesh walls;
  walls.source = "procedural/walls";
  const auto addCollision = [&walls](const Box& b) {
    const Mesh m = collisionBox(b, "");
    const auto base = static_cast<std::uint32_t>(walls.vertices.size());
    walls.vertices.insert(walls.vertices.end(), m.vertices.begin(), m.vertices.end());
    for (const auto& t : m.triangles) walls.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  };
  for (const Wall& w : plan.walls) {
    const auto piece = [&](float s0, float s1, float z0, float z1) {
      if (s1 - s0 <= 1e-4F) return;
      const Box b = w.vertical ? Box{{{w.c - kT / 2, s0, z0}, {w.c + kT / 2, s1, z1}}}
                               : Box{{{s0, w.c - kT / 2, z0}, {s1, w.c + kT / 2, z1}}};
      visual.box(b, true, kFrame, "walls");
      addCollision(b);
    };
    float s = w.a;
    for (const auto& [g0, g1] : w.gaps) {
      piece(s, g0, 0.0F, H);
      piece(g0, g1, kLintel, H);  // lintel
      s = g1;
    }
    piece(s, w.b, 0.0F, H);
  }
  visual.quad(kFloor, {{{kMinX, kMinY, 0}, {kMaxX, kMinY, 0}, {kMaxX, kMaxY, 0}, {kMinX, kMaxY, 0}}}, 2, 1, "floor");
  for (std::size_t i = 0; i < plan.furniture.size(); ++i) {
    visual.box(plan.furniture[i], false, kFurniture + static_cast<int>(i % 2), "furniture");
    world.collision.push_back(collisionBox(plan.furniture[i], "procedural/furniture_" + std::to_string(i)));
  }
  visual.finish();
  world.collision.push_back(std::move(walls));
  Mesh floor;
  floor.source = "procedural/floor";
  floor.vertices = {{kMinX, kMinY, 0}, {kMaxX, kMinY, 0}, {kMaxX, kMaxY, 0}, {kMinX, kMaxY, 0}};
  floor.triangles = {{0, 1, 2}, {0, 2, 3}};
  world.collision.push_back(std::move(floor));

  world.ceilingHeight = H;
  world.minX = kMinX, world.maxX = kMaxX, world.minY = kMinY, world.maxY = kMaxY;
  world.models = 2 + plan.furniture.size();  // the building, the floor, the furniture
  return world;
}

}  // namespace explorb::sim
