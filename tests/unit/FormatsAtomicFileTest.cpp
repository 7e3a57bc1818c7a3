// Tests of drivers/formats/AtomicFile: a file is written whole under its temporary name and moved
// into place, replacing what was there; a write that cannot happen leaves the old file as it was
// and no temporary file behind, and the error names the file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "drivers/formats/AtomicFile.hpp"

namespace explorb::formats {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("explorb-atomic-" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
};

TEST_F(AtomicFile, WritesWholeAndReplacesLeavingNoTemporaryFile) {
  const fs::path file = dir / "robot.json";
  ASSERT_EQ(writeFileAtomically(file, "first"), "");
  ASSERT_EQ(writeFileAtomically(file, std::string("second\0binary", 13)), "");
  EXPECT_EQ(read(file), std::string("second\0binary", 13));
  EXPECT_FALSE(fs::exists(partPathOf(file)));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST_F(AtomicFile, TemporaryNamesKeepTheExtensionWhenAsked) {
  EXPECT_EQ(partPathOf(dir / "map.png", true), dir / "map.part.png");
  EXPECT_EQ(partPathOf(dir / "map.png"), dir / "map.png.part");
  EXPECT_EQ(partPathOf(dir / "noext", true), dir / "noext.part");
}

TEST_F(AtomicFile, AFailedWriteLeavesTheOldFileAndNamesTheFile) {
  const fs::path file = dir / "timing.json";
  ASSERT_EQ(writeFileAtomically(file, "kept"), "");
  const std::string e = writeFileAtomically(dir / "missing-folder" / "timing.json", "lost");
  EXPECT_NE(e.find("missing-folder/timing.json.part"), std::string::npos) << e;
  EXPECT_EQ(read(file), "kept");
  // The target is a directory: the rename fails, and the temporary file is removed.
  fs::create_directories(dir / "taken" / "inside");
  const std::string r = writeFileAtomically(dir / "taken", "x");
  EXPECT_NE(r.find("taken"), std::string::npos) << r;
  EXPECT_FALSE(fs::exists(partPathOf(dir / "taken")));
}

TEST_F(AtomicFile, CommitOfAMissingTemporaryFileFails) {
  const std::string e = commitPart(dir / "absent.part", dir / "absent");
  EXPECT_NE(e.find("absent.part"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(dir / "absent"));
}

}  // namespace
}  // namespace explorb::formats
