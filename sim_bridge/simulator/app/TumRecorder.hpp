#pragma once
// A camera stream recorded as a TUM RGB-D dataset folder (the layout of the TUM benchmark and of
// ../shared/data/rgbd): rgb/ and depth/ PNGs named by timestamp, depth as 16-bit value / 5000 = m,
// rgb.txt, depth.txt, associations.txt, groundtruth.txt (camera optical frame in the world:
// "t tx ty tz qx qy qz qw") and camera-intrinsics.txt. Written into DIR.partial and renamed to
// DIR by finish(), so DIR is either complete or absent.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <variant>

#include "realtime/time/Time.hpp"
#include "sim_bridge/simulator/render/Sensors.hpp"
#include "sim_bridge/simulator/world/BasePose.hpp"

namespace explorb::sim {

inline constexpr double kTumDepthFactor = 5000.0;  // depth PNG value per metre

class TumRecorder {
 public:
  // Refuses a DIR that exists (nothing is overwritten).
  static std::variant<std::unique_ptr<TumRecorder>, std::string> open(const std::filesystem::path& dir,
                                                                      const CameraModel& camera);
  ~TumRecorder();
  TumRecorder(const TumRecorder&) = delete;
  TumRecorder& operator=(const TumRecorder&) = delete;

  // One frame: the images and the base pose at `stamp`. False (with error()) when a write fails.
  bool add(rt::Nanos stamp, const RgbdImage& image, const BasePose& base);
  // Closes the lists and moves the folder into place. Empty string on success, else the error.
  std::string finish();
  [[nodiscard]] std::size_t frames() const noexcept { return frames_; }
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

 private:
  TumRecorder(std::filesystem::path dir, std::filesystem::path partial, const CameraModel& camera);
  struct FileCloser {
    void operator()(std::FILE* f) const noexcept { std::fclose(f); }
  };
  using File = std::unique_ptr<std::FILE, FileCloser>;

  std::filesystem::path dir_, partial_;
  CameraModel camera_;
  File rgb_, depth_, associations_, groundTruth_;
  std::size_t frames_{0};
  std::string error_;
  bool finished_{false};
};

}  // namespace explorb::sim
