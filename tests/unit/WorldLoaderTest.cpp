// Tests of sim_bridge/simulator/world: loadWorld() on the AWS small house and bookstore (data from
// EXPLORB_DATA_DIR, else ${EXPLORB_SOURCE_DIR}/../shared/data; skipped, naming the path, when
// missing), on small synthetic worlds (pose composition, errors), and proceduralWorld().
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "sim_bridge/simulator/world/FreeSpace.hpp"
#include "sim_bridge/simulator/world/MeshImport.hpp"
#include "sim_bridge/simulator/world/ProceduralWorld.hpp"
#include "sim_bridge/simulator/world/WorldLoader.hpp"

namespace explorb::sim {
namespace {

namespace fs = std::filesystem;

std::string dataDir() {
  const char* env = std::getenv("EXPLORB_DATA_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(EXPLORB_SOURCE_DIR) + "/../shared/data";
}

WorldLoadOptions awsOptions(bool textures = true) {
  WorldLoadOptions o;
  o.dataDir = dataDir() + "/worlds";
  o.loadTextures = textures;
  return o;
}

struct Loaded {
  World world;
  std::vector<std::string> notes;
  double seconds{0};
};

// Each AWS world is loaded once per process (textures on): ~1 s each. nullptr + error if it fails.
const Loaded* loaded(const std::string& name, std::string& error) {
  static std::map<std::string, std::variant<Loaded, std::string>> cache;
  if (!cache.contains(name)) {
    Loaded l;
    const auto t0 = std::chrono::steady_clock::now();
    auto result = loadWorld(name, awsOptions(), l.notes);
    l.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (auto* w = std::get_if<World>(&result)) {
      l.world = std::move(*w);
      cache.emplace(name, std::move(l));
    } else {
      cache.emplace(name, std::get<std::string>(result));
    }
  }
  const auto& entry = cache.at(name);
  if (const auto* e = std::get_if<std::string>(&entry)) error = *e;
  return std::get_if<Loaded>(&entry);
}

#define LOAD_AWS_WORLD(var, name)                                                      \
  const std::string var##File = worldFilePath(name, awsOptions().dataDir);             \
  if (!fs::exists(var##File)) {                                                        \
    GTEST_SKIP() << "AWS world data missing: " << var##File                            \
                 << " not found (set EXPLORB_DATA_DIR to the folder holding worlds/)"; \
  }                                                                                    \
  std::string var##Error;                                                              \
  const Loaded* var##Ptr = loaded(name, var##Error);                                   \
  ASSERT_NE(var##Ptr, nullptr) << var##Error;                                          \
  const Loaded& var = *var##Ptr

std::size_t countContaining(const std::vector<std::string>& list, const std::string& part) {
  return static_cast<std::size_t>(
      std::count_if(list.begin(), list.end(), [&](const std::string& s) { return s.find(part) != std::string::npos; }));
}

void expectWellFormed(const World& w) {
  for (const cv::Mat& t : w.textures) {
    EXPECT_FALSE(t.empty());
    EXPECT_EQ(t.type(), CV_8UC3);
  }
  for (const Material& m : w.materials) EXPECT_LT(m.texture, static_cast<int>(w.textures.size()));
  for (const auto* list : {&w.visual, &w.collision}) {
    for (const Mesh& m : *list) {
      ASSERT_FALSE(m.vertices.empty()) << m.source;
      ASSERT_FALSE(m.triangles.empty()) << m.source;
      EXPECT_TRUE(m.uvs.empty() || m.uvs.size() == m.vertices.size()) << m.source;
      ASSERT_GE(m.material, 0) << m.source;
      ASSERT_LT(m.material, static_cast<int>(w.materials.size())) << m.source;
      const auto n = static_cast<std::uint32_t>(m.vertices.size());
      for (const auto& t : m.triangles) ASSERT_TRUE(t[0] < n && t[1] < n && t[2] < n) << m.source;
    }
  }
}

void expectInsideCullBox(const World& w) {
  const WorldLoadOptions o;
  for (const auto* list : {&w.visual, &w.collision}) {
    for (const Mesh& m : *list) {
      for (const Vec3f& v : m.vertices) {
        ASSERT_TRUE(v.x >= o.cullMin[0] && v.x <= o.cullMax[0] && v.y >= o.cullMin[1] && v.y <= o.cullMax[1] &&
                    v.z >= o.cullMin[2] && v.z <= o.cullMax[2])
            << m.source << " has a vertex at z = " << v.z;
      }
    }
  }
}

// No collision geometry within `radius` of (0, 0) at the robot's heights.
void expectStartFree(const World& w, float radius) {
  const FreeSpaceGrid g = rasteriseCollision(w, {0.05F, 0.13F, 0.3F, 0.5F}, 0.05F);
  for (int i = 0; i < g.cols * g.rows; ++i) {
    const float x = g.originX + (static_cast<float>(i % g.cols) + 0.5F) * g.resolution;
    const float y = g.originY + (static_cast<float>(i / g.cols) + 0.5F) * g.resolution;
    if (std::hypot(x, y) < radius) {
      EXPECT_EQ(g.occupied[static_cast<std::size_t>(i)], 0) << w.name << ": obstacle at " << x << ", " << y;
    }
  }
}

struct Expected {
  const char* name;
  std::size_t models, minTriangles, maxTriangles, minTextures;
  float halfX, halfY, ceiling;  // footprint and ceiling from the data README
};

void expectWorld(const Loaded& l, const Expected& e) {
  const World& w = l.world;
  std::cout << w.summary() << " in " << l.seconds << " s; footprint x " << w.minX << ".." << w.maxX << " y " << w.minY
            << ".." << w.maxY << ", ceiling " << w.ceilingHeight << " m, " << w.visual.size() << " visual meshes, "
            << w.materials.size() << " materials\n";
  EXPECT_EQ(w.name, e.name);
  EXPECT_EQ(w.models, e.models);
  EXPECT_GT(w.visualTriangles(), e.minTriangles);
  EXPECT_LT(w.visualTriangles(), e.maxTriangles);
  EXPECT_GT(w.collisionTriangles(), 1000U);
  EXPECT_GT(w.textures.size(), e.minTextures);
  EXPECT_NEAR(w.minX, -e.halfX, 0.05F);
  EXPECT_NEAR(w.maxX, e.halfX, 0.05F);
  EXPECT_NEAR(w.minY, -e.halfY, 0.05F);
  EXPECT_NEAR(w.maxY, e.halfY, 0.05F);
  EXPECT_NEAR(w.ceilingHeight, e.ceiling, 0.02F);
  expectWellFormed(w);
  expectInsideCullBox(w);
  expectStartFree(w, 0.25F);
}

TEST(WorldLoader, SmallHouseLoads) {
  LOAD_AWS_WORLD(h, "house");
  expectWorld(h, {"small_house", 87, 135000, 160000, 50, 9.5F, 5.7F, 3.0F});  // 87 <model>s outside comments
}

TEST(WorldLoader, BookstoreLoads) {
  LOAD_AWS_WORLD(b, "bookstore");
  expectWorld(b, {"bookstore", 138, 100000, 135000, 20, 7.8F, 7.3F, 3.44F});  // 139, BookE_01_009 culled
}

// Exactly the four files the data README lists as missing, each substituted once.
TEST(WorldLoader, SubstitutesExactlyTheMissingFilesOnce) {
  LOAD_AWS_WORLD(h, "house");
  LOAD_AWS_WORLD(b, "bookstore");
  for (const auto* w : {&h.world, &b.world}) {
    for (const std::string& line : w->substitutions) std::cout << "  " << w->name << " substitution: " << line << "\n";
  }
  const auto& hs = h.world.substitutions;
  ASSERT_EQ(hs.size(), 2U);
  EXPECT_EQ(countContaining(hs, "Carpet_01/materials/textures/aws_Carpet_01.png missing -> procedural texture"), 1U);
  EXPECT_EQ(countContaining(hs, "DeskPortraitB_02/materials/textures/DeskPortraitB_02.jpg missing"), 1U);
  const auto& bs = b.world.substitutions;
  ASSERT_EQ(bs.size(), 2U);
  EXPECT_EQ(
      countContaining(bs, "aws_BookshelfA_01_visual.DAE missing -> collision mesh aws_BookshelfA_01_collision.DAE"),
      1U);
  EXPECT_EQ(countContaining(bs, "aws_Horologe_01.png missing -> procedural texture"), 1U);
  std::size_t shelves = 0;  // the four tall shelves are still seen, through their collision mesh
  for (const Mesh& m : b.world.visual) shelves += m.source.find("aws_BookshelfA_01_collision.DAE") != std::string::npos;
  EXPECT_EQ(shelves, 4U);
}

TEST(WorldLoader, BogusBookPoseIsCulled) {
  LOAD_AWS_WORLD(b, "bookstore");
  for (const std::string& n : b.notes) std::cout << "  note: " << n << "\n";
  EXPECT_EQ(countContaining(b.notes, "BookE_01_009"), 1U);
  for (const auto* list : {&b.world.visual, &b.world.collision}) {
    for (const Mesh& m : *list) EXPECT_NE(m.source.rfind("BookE_01_009/", 0), 0U) << m.source;
  }
  std::size_t books = 0;  // the other BookE instances stay
  for (const Mesh& m : b.world.visual) books += m.source.rfind("BookE_01_", 0) == 0;
  EXPECT_GT(books, 0U);
}

TEST(WorldLoader, CaseInsensitiveSpotlightAndSdfSphere) {
  LOAD_AWS_WORLD(b, "bookstore");
  std::size_t spot = 0;
  for (const Mesh& m : b.world.visual) spot += m.source.find("aws_spotlight_01_visual.DAE") != std::string::npos;
  EXPECT_GT(spot, 0U) << "aws_Spotlight_01_visual.DAE should resolve to aws_spotlight_01_visual.DAE";
  LOAD_AWS_WORLD(h, "house");
  const Mesh* ball = nullptr;
  for (const Mesh& m : h.world.visual) {
    if (m.source == "Ball_01_001/sphere") ball = &m;
  }
  ASSERT_NE(ball, nullptr);
  const Material& mat = h.world.materials[static_cast<std::size_t>(ball->material)];
  EXPECT_FLOAT_EQ(mat.diffuse[0], 0.12F);
  EXPECT_FLOAT_EQ(mat.diffuse[2], 0.97F);
  EXPECT_EQ(mat.texture, -1);
  float zMin = 1e9F;
  for (const Vec3f& v : ball->vertices) {
    zMin = std::min(zMin, v.z);
    EXPECT_NEAR(std::hypot(v.x - 3.295503F, v.y - 4.225674F, v.z - 0.318684F), 0.31F, 1e-4F);
  }
  EXPECT_NEAR(zMin, 0.008684F, 1e-4F);  // resting on the floor
}

TEST(WorldLoader, TexturesOffKeepsGeometry) {
  LOAD_AWS_WORLD(h, "house");
  auto result = loadWorld("house", awsOptions(false));
  ASSERT_TRUE(std::holds_alternative<World>(result)) << std::get<std::string>(result);
  const World& w = std::get<World>(result);
  EXPECT_TRUE(w.textures.empty());
  for (const Material& m : w.materials) EXPECT_EQ(m.texture, -1);
  EXPECT_EQ(w.visualTriangles(), h.world.visualTriangles());
  EXPECT_EQ(w.collisionTriangles(), h.world.collisionTriangles());
  EXPECT_EQ(w.substitutions.size(), h.world.substitutions.size());
}

// A tiny world package in a temporary folder.
class SyntheticWorld : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("explorb_world_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "models/Thing_01");
    fs::create_directories(dir_ / "worlds");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const fs::path& rel, const std::string& text) const { std::ofstream(dir_ / rel) << text; }
  [[nodiscard]] std::string path(const fs::path& rel) const { return (dir_ / rel).string(); }
  fs::path dir_;
};

TEST_F(SyntheticWorld, PosesComposeAsSdfSays) {
  // "a": a 1 x 2 x 0.5 box, link at z = 1, visual 0.5 m along the link's x, the model yawed 90 deg
  // at (10, 0, 0): the box's centre lands at (10, 0.5, 1), its long side along x.
  // "b": a dot at z = 1 in its model, which has roll = yaw = 90 deg: extrinsic X-Y-Z (R = Rz * Rx)
  // takes z to -y, then to +x: (1, 0, 0). (The other order, Rx * Rz, would give (0, -1, 0).)
  write("models/Thing_01/model.sdf", R"(<?xml version="1.0"?><sdf version="1.6"><model name="t">
      <link name="l"><pose>0 0 1 0 0 0</pose>
        <visual name="v"><pose>0.5 0 0 0 0 0</pose><geometry><box><size>1 2 0.5</size></box></geometry>
          <material><diffuse>1 0 0 1</diffuse></material></visual>
        <!-- <visual name="ghost"><geometry><box><size>9 9 9</size></box></geometry></visual> -->
        <collision name="c"><geometry><sphere><radius>0.25</radius></sphere></geometry></collision>
      </link></model></sdf>)");
  write("worlds/w.world", R"(<?xml version="1.0"?><sdf version="1.6"><world name="default">
      <model name="a"><include><uri>model://thing_01</uri></include>
        <pose frame="">10 0 0 0 0 1.5707963267948966</pose></model>
      <!-- <model name="Commented"><include><uri>model://Thing_01</uri></include></model> -->
      <model name="b"><pose>0 0 0 1.5707963267948966 0 1.5707963267948966</pose><link name="l">
        <visual name="v"><pose>0 0 1 0 0 0</pose><geometry><sphere><radius>0.001</radius></sphere></geometry></visual>
      </link></model></world></sdf>)");
  auto result = loadWorld(path("worlds/w.world"), WorldLoadOptions{});
  ASSERT_TRUE(std::holds_alternative<World>(result)) << std::get<std::string>(result);
  const World& w = std::get<World>(result);
  EXPECT_EQ(w.name, "w");
  EXPECT_EQ(w.models, 2U);
  ASSERT_EQ(w.visual.size(), 2U);
  ASSERT_EQ(w.collision.size(), 1U);
  EXPECT_TRUE(w.substitutions.empty());
  float lo[3] = {1e9F, 1e9F, 1e9F}, hi[3] = {-1e9F, -1e9F, -1e9F};
  for (const Vec3f& v : w.visual[0].vertices) {
    lo[0] = std::min(lo[0], v.x), lo[1] = std::min(lo[1], v.y), lo[2] = std::min(lo[2], v.z);
    hi[0] = std::max(hi[0], v.x), hi[1] = std::max(hi[1], v.y), hi[2] = std::max(hi[2], v.z);
  }
  EXPECT_NEAR(lo[0], 9.0F, 1e-5F);
  EXPECT_NEAR(hi[0], 11.0F, 1e-5F);
  EXPECT_NEAR(lo[1], 0.0F, 1e-5F);
  EXPECT_NEAR(hi[1], 1.0F, 1e-5F);
  EXPECT_NEAR(lo[2], 0.75F, 1e-5F);
  EXPECT_NEAR(hi[2], 1.25F, 1e-5F);
  EXPECT_EQ(w.materials[static_cast<std::size_t>(w.visual[0].material)].diffuse[0], 1.0F);
  for (const Vec3f& v : w.collision[0].vertices) EXPECT_NEAR(std::hypot(v.x - 10.0F, v.y, v.z - 1.0F), 0.25F, 1e-5F);
  for (const Vec3f& v : w.visual[1].vertices) EXPECT_NEAR(std::hypot(v.x - 1.0F, v.y, v.z), 0.0F, 2e-3F);
}

TEST_F(SyntheticWorld, ErrorsNameTheFile) {
  // Writes `text` to worlds/<name> (unless empty) and expects loading it to fail with a message
  // that names the file and contains `what`.
  const auto expectError = [this](const std::string& name, const std::string& text, const std::string& what) {
    if (!text.empty()) write("worlds/" + name, text);
    auto r = loadWorld(path("worlds/" + name), WorldLoadOptions{});
    ASSERT_TRUE(std::holds_alternative<std::string>(r)) << name << " loaded";
    const std::string& e = std::get<std::string>(r);
    EXPECT_NE(e.find(path("worlds/" + name)), std::string::npos) << e;
    EXPECT_NE(e.find(what), std::string::npos) << e;
  };
  expectError("nope.world", "", "not found");
  expectError("bad.world", "this is <not xml", "not valid XML");
  expectError("noworld.world", "<sdf version='1.6'><model name='x'/></sdf>", "no <sdf><world>");
  expectError("empty.world", "<sdf><world name='default'><!-- <model name='a'/> --></world></sdf>",
              "placed no geometry");
  WorldLoadOptions named;
  named.dataDir = path("nowhere");
  auto r = loadWorld("house", named);
  ASSERT_TRUE(std::holds_alternative<std::string>(r));
  EXPECT_NE(std::get<std::string>(r).find(path("nowhere/small-house/worlds/small_house.world")), std::string::npos)
      << std::get<std::string>(r);
}

TEST_F(SyntheticWorld, MissingModelIsSubstitutedOnce) {
  write("models/Thing_01/model.sdf", R"(<sdf version="1.6"><model name="t"><link name="l">
      <visual name="v"><geometry><box><size>1 1 1</size></box></geometry></visual></link></model></sdf>)");
  write("worlds/w.world", R"(<sdf version="1.6"><world name="default">
      <model name="a"><include><uri>model://Thing_01</uri></include></model>
      <model name="b"><include><uri>model://Gone_01</uri></include></model>
      <model name="c"><include><uri>model://Gone_01</uri></include></model></world></sdf>)");
  auto result = loadWorld(path("worlds/w.world"), WorldLoadOptions{});
  ASSERT_TRUE(std::holds_alternative<World>(result)) << std::get<std::string>(result);
  const World& w = std::get<World>(result);
  EXPECT_EQ(w.models, 1U);
  ASSERT_EQ(w.substitutions.size(), 1U);
  EXPECT_NE(w.substitutions[0].find("model://Gone_01"), std::string::npos) << w.substitutions[0];
}

template <typename T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool sameMeshes(const std::vector<Mesh>& a, const std::vector<Mesh>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const Mesh& x, const Mesh& y) {
    return x.source == y.source && x.material == y.material && x.triangles == y.triangles &&
           sameBytes(x.vertices, y.vertices) && sameBytes(x.uvs, y.uvs);
  });
}

bool sameWorld(const World& a, const World& b) {
  const auto sameMat = [](const cv::Mat& x, const cv::Mat& y) {
    return x.size() == y.size() && x.type() == y.type() && x.isContinuous() && y.isContinuous() &&
           std::memcmp(x.data, y.data, x.total() * x.elemSize()) == 0;
  };
  const auto sameMaterial = [](const Material& x, const Material& y) {
    return x.texture == y.texture && x.diffuse == y.diffuse;
  };
  return a.name == b.name && a.models == b.models && a.ceilingHeight == b.ceilingHeight &&
         std::equal(a.textures.begin(), a.textures.end(), b.textures.begin(), b.textures.end(), sameMat) &&
         std::equal(a.materials.begin(), a.materials.end(), b.materials.begin(), b.materials.end(), sameMaterial) &&
         sameMeshes(a.visual, b.visual) && sameMeshes(a.collision, b.collision);
}

TEST(ProceduralWorld, SameSeedSameWorldOtherSeedOtherWorld) {
  const World a = proceduralWorld(7);
  const World b = proceduralWorld(7);
  const World c = proceduralWorld(8);
  std::cout << a.summary() << "\n";
  EXPECT_TRUE(sameWorld(a, b));
  EXPECT_FALSE(sameWorld(a, c));
  EXPECT_EQ(a.name, "procedural-7");
  EXPECT_TRUE(a.substitutions.empty());
  expectWellFormed(a);
}

TEST(ProceduralWorld, ShapeTexturesAndFurniture) {
  for (const std::uint32_t seed : {0U, 1U, 42U, 12345U}) {
    const World w = proceduralWorld(seed);
    const ProceduralLayout l = proceduralLayout(seed);
    EXPECT_EQ(l.rooms.size(), 4U);
    EXPECT_GE(l.doors.size(), 3U);
    EXPECT_GE(l.furniture.size(), 3U);
    EXPECT_NEAR(w.maxX - w.minX, 12.1F, 0.01F);
    EXPECT_NEAR(w.maxY - w.minY, 8.1F, 0.01F);
    EXPECT_GE(w.ceilingHeight, 2.5F);
    EXPECT_LE(w.ceilingHeight, 3.0F);
    EXPECT_EQ(w.ceilingHeight, l.wallHeight);
    EXPECT_EQ(w.models, 2 + l.furniture.size());
    for (const ProceduralRect& d : l.doors) {
      EXPECT_NEAR(std::max(d.maxX - d.minX, d.maxY - d.minY), 0.9F, 1e-4F);
    }
    // Every visual mesh is textured, and the room textures differ and have contrast for ORB.
    for (const Mesh& m : w.visual) {
      EXPECT_GE(w.materials[static_cast<std::size_t>(m.material)].texture, 0) << m.source;
      EXPECT_EQ(m.uvs.size(), m.vertices.size()) << m.source;
    }
    ASSERT_GE(w.textures.size(), 5U);
    for (std::size_t i = 0; i < 4; ++i) {
      cv::Scalar mean, stddev;
      cv::meanStdDev(w.textures[i].reshape(1), mean, stddev);
      EXPECT_GT(stddev[0], 30.0) << "room texture " << i;
      EXPECT_FALSE(std::equal(w.textures[i].datastart, w.textures[i].dataend, w.textures[i + 1].datastart));
    }
    expectWellFormed(w);
  }
}

TEST(ProceduralWorld, RoomsConnectedAndStartFree) {
  for (const std::uint32_t seed : {0U, 1U, 2U, 3U, 42U, 999U, 12345U, 4000000000U}) {
    const World w = proceduralWorld(seed);
    const ProceduralLayout l = proceduralLayout(seed);
    const FreeSpaceGrid g = rasteriseCollision(w, {0.15F});
    const std::vector<std::uint8_t> reach = g.reachableFrom(0.0F, 0.0F);
    ASSERT_EQ(reach[static_cast<std::size_t>(g.cell(0, 0))], 1) << "seed " << seed;
    // Every cell of every room (0.15 m clear of its walls and of furniture) is reachable.
    for (std::size_t r = 0; r < l.rooms.size(); ++r) {
      const ProceduralRect& room = l.rooms[r];
      std::size_t cells = 0, unreachable = 0;
      for (float y = room.minY + 0.15F; y < room.maxY - 0.15F; y += 0.1F) {
        for (float x = room.minX + 0.15F; x < room.maxX - 0.15F; x += 0.1F) {
          const bool nearFurniture = std::any_of(l.furniture.begin(), l.furniture.end(), [&](const ProceduralRect& f) {
            return x > f.minX - 0.15F && x < f.maxX + 0.15F && y > f.minY - 0.15F && y < f.maxY + 0.15F;
          });
          if (nearFurniture) continue;
          ++cells;
          unreachable += reach[static_cast<std::size_t>(g.cell(x, y))] == 0;
        }
      }
      EXPECT_GT(cells, 100U) << "seed " << seed << " room " << r;
      EXPECT_EQ(unreachable, 0U) << "seed " << seed << " room " << r;
    }
    expectStartFree(w, 0.5F);
  }
}

// Assimp 5.2 trusts the counts of a COLLADA file (a short array made it read through a null
// pointer, too few <p> indices made it allocate gigabytes: tests/fuzz found both); importMeshFile
// checks them first and names the element.
TEST_F(SyntheticWorld, ColladaCountsAreCheckedBeforeAssimp) {
  const auto dae = [](const std::string& arrayCount, const std::string& p) {
    return R"(<?xml version="1.0"?><COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
      <library_geometries><geometry id="g"><mesh>
        <source id="pos"><float_array id="pos-array" count=")" +
           arrayCount + R"(">0 0 0 1 0 0 1 1 0 0 1 0</float_array>
          <technique_common><accessor source="#pos-array" count="4" stride="3">
            <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
          </accessor></technique_common></source>
        <vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>
        <triangles count="2"><input semantic="VERTEX" source="#v" offset="0"/><p>)" +
           p + R"(</p></triangles>
      </mesh></geometry></library_geometries>
      <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node></visual_scene>
      </library_visual_scenes><scene><instance_visual_scene url="#s"/></scene></COLLADA>)";
  };
  const auto import = [this](const std::string& name, const std::string& text) {
    write(name, text);
    std::string error;
    const auto f = detail::importMeshFile(path(name), error);
    return f ? std::string("<imported>") : error;
  };
  EXPECT_EQ(import("good.dae", dae("12", "0 1 2 0 2 3")), "<imported>");
  EXPECT_EQ(import("short.dae", dae("0", "0 1 2 0 2 3")),
            path("short.dae") + ": <float_array> count 0, but it holds 12 values");
  EXPECT_EQ(import("few.dae", dae("12", "0 1 2 0")),
            path("few.dae") + ": <triangles> count 2 needs 6 indices, its <p> holds 4");
  EXPECT_EQ(import("junk.dae", dae("12", "0 1 2 0 2 3") + "poly").rfind(path("junk.dae") + ": not valid XML (", 0), 0U);
  EXPECT_EQ(import("dot.dae", dae("12", "0 1 2 .0 2 3")),
            path("dot.dae") + ": <triangles> has a <p> index that is not a number");
  EXPECT_EQ(import("word.dae", dae("12", "0 1 2 0!2 3")),
            path("word.dae") + ": <triangles> has a <p> index that is not a number");
  // A form feed is no XML white space: Assimp read garbage past it and asked for 1.6 GB, and a
  // count of "\f12" was 0 to it, a null array (fuzzing).
  EXPECT_EQ(import("feed.dae", dae("12", "0 1\f2 0 2 3")),
            path("feed.dae") + ": <triangles> has a <p> index that is not a number");
  EXPECT_EQ(import("feed-count.dae", dae("\f12", "0 1 2 0 2 3")),
            path("feed-count.dae") + ": <float_array> count is not a whole number");
  // Counts right, an index past the 4 vertices: refused naming the file (issue 22, item 4).
  EXPECT_EQ(import("far.dae", dae("12", "0 1 2 0 2 9")).rfind(path("far.dae") + ": ", 0), 0U);
}

// Crafted worlds (issue 22, item 4): models that include each other many times over are bounded
// and said; a pose of nan is no pose; a texture that does not decode is substituted and said.
TEST_F(SyntheticWorld, CraftedWorldsAreBoundedAndSaid) {
  std::string includes;
  for (int i = 0; i < 4; ++i) includes += "<include><uri>model://Thing_01</uri></include>";
  write("models/Thing_01/model.sdf", R"(<sdf version="1.6"><model name="t"><link name="l">
      <visual name="v"><geometry><box><size>1 1 1</size></box></geometry></visual></link>)" +
                                         includes + "</model></sdf>");
  write("worlds/w.world", R"(<sdf version="1.6"><world name="default">
      <model name="a"><include><uri>model://Thing_01</uri></include></model></world></sdf>)");
  auto result = loadWorld(path("worlds/w.world"), WorldLoadOptions{});  // 4^8 = 65536 models, unbounded
  ASSERT_TRUE(std::holds_alternative<World>(result)) << std::get<std::string>(result);
  const World& w = std::get<World>(result);
  ASSERT_EQ(w.substitutions.size(), 1U);
  EXPECT_EQ(w.substitutions[0],
            "more than 20000 models placed (models that include each other?) -> the rest not placed");

  write("models/Thing_01/model.sdf", R"(<sdf version="1.6"><model name="t"><pose>nan 0 inf 0 0 0</pose><link name="l">
      <visual name="v"><geometry><box><size>1 1 1</size></box></geometry></visual>
      <visual name="w"><geometry><box><size>1 inf 1</size></box></geometry></visual></link></model></sdf>)");
  auto odd = loadWorld(path("worlds/w.world"), WorldLoadOptions{});
  ASSERT_TRUE(std::holds_alternative<World>(odd)) << std::get<std::string>(odd);
  for (const Mesh& m : std::get<World>(odd).visual) {
    for (const Vec3f& v : m.vertices) {
      ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)) << "a nan pose or size placed";
    }
  }
}

}  // namespace
}  // namespace explorb::sim
