// Fuzzes the TUM RGB-D dataset folder reader (drivers/formats/Tum loadDataset). One input is the
// folder's text files, cut at lines "=== next file" in this order: rgb.txt, depth.txt,
// camera-intrinsics.txt, associations.txt (a file is written only when its part is there, so the
// fuzzer also sees folders without intrinsics or without associations). The images themselves are
// not read by loadDataset. Seeds: small folders as explorb-sim drive writes them (SeedWriter.cpp).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>

#include "drivers/formats/Tum.hpp"
#include "tests/fuzz/FuzzSupport.hpp"

using namespace explorb::formats::tum;
namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path dir = explorb::fuzz::Scratch::dir() / "dataset";
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  const char* names[] = {"rgb.txt", "depth.txt", "camera-intrinsics.txt", "associations.txt"};
  const auto parts = explorb::fuzz::splitParts(explorb::fuzz::bytesOf(data, size), "=== next file", 4);
  for (std::size_t i = 0; i < parts.size(); ++i) explorb::fuzz::writeFile(dir / names[i], parts[i]);
  const auto r = loadDataset(dir.string());
  if (const auto* d = std::get_if<Dataset>(&r)) {
    if (d->frames.empty()) __builtin_trap();
    for (std::size_t i = 0; i < d->frames.size(); ++i) {
      const Frame& f = d->frames[i];
      if (!std::isfinite(f.rgbStamp) || !std::isfinite(f.depthStamp)) __builtin_trap();
      if (i > 0 && f.rgbStamp < d->frames[i - 1].rgbStamp) __builtin_trap();  // in time order
    }
    if (d->intrinsics && (!(d->intrinsics->fx > 0) || !(d->intrinsics->fy > 0))) __builtin_trap();
  }
  return 0;
}
