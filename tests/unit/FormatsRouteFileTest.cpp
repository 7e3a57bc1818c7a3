// Tests of drivers/formats/RouteFile: the AWS worlds' routes (from EXPLORB_DATA_DIR, else
// ${EXPLORB_SOURCE_DIR}/../shared/data, skipped naming the path when missing), both formats, and
// malformed files named with the line and what was expected.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

#include "drivers/formats/RouteFile.hpp"

namespace explorb::formats {
namespace {

std::string dataDir() {
  const char* env = std::getenv("EXPLORB_DATA_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(EXPLORB_SOURCE_DIR) + "/../shared/data";
}

std::string errorOf(const std::variant<std::vector<Waypoint>, std::string>& r) {
  return std::holds_alternative<std::string>(r) ? std::get<std::string>(r) : std::string("(parsed)");
}
// --- RouteFile ---------------------------------------------------------------------------------

TEST(RouteFile, LoadsTheShippedRoutes) {
  const std::string house = dataDir() + "/worlds/small-house/routes/route.yaml";
  const std::string bookstore = dataDir() + "/worlds/bookstore/routes/route.yaml";
  if (!std::filesystem::exists(house) || !std::filesystem::exists(bookstore))
    GTEST_SKIP() << "no route files at " << house;
  const auto h = loadRoute(house);
  ASSERT_TRUE(std::holds_alternative<std::vector<Waypoint>>(h)) << errorOf(h);
  const auto& hp = std::get<std::vector<Waypoint>>(h);
  ASSERT_EQ(hp.size(), 9u);
  EXPECT_NEAR(hp[0].x, 5.18, 0.005);
  EXPECT_NEAR(hp[0].y, 1.50, 0.005);
  const auto b = loadRoute(bookstore);
  ASSERT_TRUE(std::holds_alternative<std::vector<Waypoint>>(b)) << errorOf(b);
  EXPECT_EQ(std::get<std::vector<Waypoint>>(b).size(), 12u);
}

class RouteFiles : public ::testing::Test {
 protected:
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("explorb-nav-routes-" + std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

TEST_F(RouteFiles, TextAndBlockYamlParse) {
  const auto yaml = loadRoute(write("route.yaml",
                                    "mode: inorder\nposes:\n  - pose:\n      position:\n        x: 1.5\n"
                                    "        y: -2.0\n        z: 0.0\n  - pose:\n      position:\n"
                                    "        x: 3.0\n        y: 0.25\n        z: 0.0\n"));
  ASSERT_TRUE(std::holds_alternative<std::vector<Waypoint>>(yaml)) << errorOf(yaml);
  ASSERT_EQ(std::get<std::vector<Waypoint>>(yaml).size(), 2u);
  EXPECT_EQ(std::get<std::vector<Waypoint>>(yaml)[1].y, 0.25);
  const auto text = loadRoute(write("path.txt", "# x y\n1 2\n\n  -0.5 4.25  # a comment\n"));
  ASSERT_TRUE(std::holds_alternative<std::vector<Waypoint>>(text)) << errorOf(text);
  ASSERT_EQ(std::get<std::vector<Waypoint>>(text).size(), 2u);
  EXPECT_EQ(std::get<std::vector<Waypoint>>(text)[1].x, -0.5);
}

TEST_F(RouteFiles, MalformedFilesNameTheFileTheLineAndWhatWasExpected) {
  EXPECT_NE(errorOf(loadRoute(write("bad.txt", "1 2\n3 four\n"))).find("bad.txt:2: expected \"x y\""),
            std::string::npos);
  EXPECT_NE(errorOf(loadRoute(write("extra.txt", "1 2 3\n"))).find("extra.txt:1: expected"), std::string::npos);
  EXPECT_NE(errorOf(loadRoute(write("empty.txt", "# nothing\n"))).find("empty.txt: no waypoints"), std::string::npos);
  EXPECT_NE(errorOf(loadRoute(write("nopos.yaml", "poses:\n  - pose: {}\n")))
                .find("nopos.yaml: poses[0] has no pose.position"),
            std::string::npos);
  EXPECT_NE(errorOf(loadRoute(write("nan.yaml", "poses:\n  - pose: {position: {x: .nan, y: 1}}\n")))
                .find("nan.yaml: poses[0].pose.position is not finite"),
            std::string::npos);
  EXPECT_NE(errorOf(loadRoute(write("noposes.yaml", "mode: x\n"))).find("noposes.yaml: expected a 'poses' list"),
            std::string::npos);
  EXPECT_NE(errorOf(loadRoute(write("none.yaml", "poses: []\n"))).find("none.yaml: no waypoints"), std::string::npos);
  EXPECT_NE(errorOf(loadRoute(write("syntax.yaml", "poses: [\n"))).find("syntax.yaml: "), std::string::npos);
  EXPECT_NE(errorOf(loadRoute((dir / "missing.txt").string())).find("missing.txt: cannot open"), std::string::npos);
}
}  // namespace
}  // namespace explorb::formats
