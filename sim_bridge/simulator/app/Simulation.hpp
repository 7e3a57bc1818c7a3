#pragma once
// One simulated robot in one world, advanced event by event in simulation time. advance() moves
// the drive to the next event (a clock tick, a camera frame, a lidar scan; stream k of rate f
// falls at exactly round(k / f) s) and says what is due there; the caller renders and sends it.
// Nothing here reads wall time and each sensor draws its noise from its own generator seeded from
// the one seed: a run is deterministic for a seed and a command sequence.
#include <cstdint>
#include <random>
#include <vector>

#include "realtime/time/Time.hpp"
#include "sim_bridge/simulator/motion/DiffDrive.hpp"
#include "sim_bridge/simulator/render/Sensors.hpp"

namespace explorb::sim {

struct SimSettings {
  CameraModel camera{CameraModel::kinect()};
  LidarModel lidar;
  DriveLimits limits;
  BasePose start;
  double cameraHz{30}, scanHz{10}, clockHz{100};  // 0 disables a stream
  std::uint64_t seed{1};
};

struct Due {
  bool clock{false}, camera{false}, scan{false};
};

class Simulation {
 public:
  Simulation(const World& world, const RayScene& scene, const Collider& collider, const SimSettings& settings);

  // Integrates the drive up to the next event and returns what is due at now().
  Due advance();
  // The velocity command the drive follows from now on (m/s, rad/s; the drive applies its limits).
  void command(double v, double w) noexcept {
    vCmd_ = v;
    wCmd_ = w;
    rolling_ = false;
  }
  // Instead of a command: how far each wheel rolled (m; the emulated drives'), rolled off by the
  // base over the interval to the next event (DiffDrive::roll: the base goes where the encoders say).
  void roll(double left, double right) noexcept {
    rollLeft_ += left;
    rollRight_ += right;
    rolling_ = true;
  }

  [[nodiscard]] rt::Nanos now() const noexcept { return now_; }
  [[nodiscard]] const DriveState& drive() const noexcept { return drive_.state(); }
  [[nodiscard]] std::uint64_t bumps() const noexcept { return bumps_; }

  // What the sensors see at the current pose (valid until the next call).
  const RgbdImage& renderCamera();
  const std::vector<float>& castLidar();

 private:
  struct Stream {
    double hz{0};
    std::int64_t k{0};  // index of the next event
    [[nodiscard]] rt::Nanos next() const noexcept;
  };

  const World& world_;
  const RayScene& scene_;
  SimSettings settings_;
  DiffDrive drive_;
  Stream clock_, camera_, scan_;
  rt::Nanos now_{0};
  double vCmd_{0}, wCmd_{0};
  bool rolling_{false};
  double rollLeft_{0}, rollRight_{0};
  std::uint64_t bumps_{0};
  std::mt19937_64 cameraNoise_, lidarNoise_;
  RgbdImage image_;
  std::vector<float> ranges_;
};

}  // namespace explorb::sim
