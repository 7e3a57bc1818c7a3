#pragma once
// Internal to explorb_sim_world: texture decoding and the procedural textures that stand in for
// missing files and cover the procedural world. Everything here is deterministic: the same
// seed gives byte-for-byte the same image on every run (own RNG, no anti-aliased drawing).
#include <opencv2/core.hpp>

#include <cstdint>
#include <filesystem>
#include <string_view>

namespace explorb::sim::detail {

// splitmix64: small, fast, and the same sequence everywhere (unlike std:: distributions).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int uniformInt(int lo, int hi) {  // [lo, hi]
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }

 private:
  std::uint64_t state_;
};

// The image at `path` as CV_8UC3 RGB, or an empty Mat when it cannot be decoded.
cv::Mat loadTextureRgb(const std::filesystem::path& path);

// Stand-in for a missing texture: a checker with noise, colours and phase seeded by `name`.
cv::Mat substituteTexture(std::string_view name, int size = 256);

// High-contrast detail for feature detectors (random rectangles, discs, lines and speckle on
// `base`), CV_8UC3 RGB of cols x rows.
cv::Mat featureTexture(Rng& rng, int cols, int rows, const cv::Vec3b& base, int shapes);

// Plank/tile floor with noise: CV_8UC3 RGB.
cv::Mat floorTexture(Rng& rng, int cols, int rows);

}  // namespace explorb::sim::detail
