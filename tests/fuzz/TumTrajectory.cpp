// Fuzzes the TUM trajectory reader (drivers/formats/Tum readTrajectory): any file gives stamped
// poses, finite and with rotations, or an error naming the file. Seed: writeTrajectory of a short
// trajectory (SeedWriter.cpp).
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "drivers/formats/Tum.hpp"
#include "tests/fuzz/FuzzSupport.hpp"

using namespace explorb::formats::tum;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = (explorb::fuzz::Scratch::dir() / "trajectory.txt").string();
  explorb::fuzz::writeFile(path, explorb::fuzz::bytesOf(data, size));
  const auto r = readTrajectory(path);
  if (const auto* poses = std::get_if<std::vector<StampedPose>>(&r)) {
    if (poses->empty()) __builtin_trap();
    for (const StampedPose& p : *poses) {
      if (!std::isfinite(p.stamp) || !p.pose.matrix().allFinite()) __builtin_trap();
    }
  } else if (std::get<std::string>(r).rfind(path, 0) != 0) {
    __builtin_trap();
  }
  return 0;
}
