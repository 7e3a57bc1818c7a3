// Fuzzes the vocabulary file loader (firmware_app/slam/place/Vocabulary::load): any file gives a
// vocabulary or an error naming the file. The harness rewrites the input's last 8 bytes as the
// FNV-1a checksum of the rest (the file's own rule), so mutations reach the tree checks instead of
// all stopping at "checksum mismatch"; the unit tests cover that branch. A vocabulary it accepts
// must then be safe to use: descriptors made from the input descend it to a word it has.
// Seed: a tiny trained vocabulary (k 2, 2 levels; SeedWriter.cpp); the shipped one is 430 KiB.
#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <variant>
#include <vector>

#include "firmware_app/slam/place/Vocabulary.hpp"
#include "tests/fuzz/FuzzSupport.hpp"

using explorb::slam::Vocabulary;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= 8 + 8) {
    std::uint64_t h = 14695981039346656037ULL;
    for (std::size_t i = 0; i + 8 < bytes.size(); ++i)
      h = (h ^ static_cast<unsigned char>(bytes[i])) * 1099511628211ULL;
    for (std::size_t i = 0; i < 8; ++i) bytes[bytes.size() - 8 + i] = static_cast<char>((h >> (8 * i)) & 0xFFU);
  }
  const std::string path = (explorb::fuzz::Scratch::dir() / "vocabulary.bin").string();
  explorb::fuzz::writeFile(path, bytes);
  auto r = Vocabulary::load(path);
  if (auto* e = std::get_if<std::string>(&r)) {
    if (e->rfind(path, 0) != 0) __builtin_trap();
    return 0;
  }
  const Vocabulary& v = std::get<Vocabulary>(r);
  if (v.words() < 1) __builtin_trap();
  const int rows = static_cast<int>(size / 32 < 8 ? size / 32 : 8);
  if (rows == 0) return 0;
  cv::Mat descriptors(rows, 32, CV_8UC1);
  std::memcpy(descriptors.data, data, static_cast<std::size_t>(rows) * 32);
  explorb::slam::BowVector bow;
  explorb::slam::FeatureVector fv;
  v.transform(descriptors, bow, &fv, 1);
  const auto w = v.word(descriptors.row(0));
  if (static_cast<long long>(w) >= v.words()) __builtin_trap();
  return 0;
}
