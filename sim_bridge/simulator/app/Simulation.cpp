#include "sim_bridge/simulator/app/Simulation.hpp"

#include <algorithm>
#include <cmath>

namespace explorb::sim {

rt::Nanos Simulation::Stream::next() const noexcept {
  if (hz <= 0) return rt::kNever;
  return static_cast<rt::Nanos>(std::llround(static_cast<double>(k) * 1e9 / hz));
}

Simulation::Simulation(const World& world, const RayScene& scene, const Collider& collider, const SimSettings& settings)
    : world_(world),
      scene_(scene),
      settings_(settings),
      drive_(collider, settings.limits, settings.start),
      clock_{settings.clockHz},
      camera_{settings.cameraHz},
      scan_{settings.scanHz},
      // Separate streams: turning one sensor off or changing its rate leaves the other's noise as it was.
      cameraNoise_(settings.seed * 0x9E3779B97F4A7C15ULL + 1),
      lidarNoise_(settings.seed * 0x9E3779B97F4A7C15ULL + 2) {}

Due Simulation::advance() {
  const rt::Nanos t = std::min({clock_.next(), camera_.next(), scan_.next()});
  if (t == rt::kNever) return {};  // every stream disabled: time stands still
  // The drive is integrated in steps of at most 10 ms, whatever the event rates.
  constexpr rt::Nanos kMaxStep = 10 * rt::kNanosPerMilli;
  const double span = static_cast<double>(t - now_);
  while (now_ < t) {
    const rt::Nanos step = std::min(kMaxStep, t - now_);
    if (rolling_) {
      const double share = static_cast<double>(step) / span;
      drive_.roll(rollLeft_ * share, rollRight_ * share, rt::toSeconds(step));
    } else {
      drive_.step(vCmd_, wCmd_, rt::toSeconds(step));
    }
    if (drive_.state().bumped) ++bumps_;
    now_ += step;
  }
  rollLeft_ = rollRight_ = 0;
  Due due;
  auto fire = [t](Stream& s, bool& flag) {
    if (s.next() == t) {
      flag = true;
      ++s.k;
    }
  };
  fire(clock_, due.clock);
  fire(camera_, due.camera);
  fire(scan_, due.scan);
  return due;
}

const RgbdImage& Simulation::renderCamera() {
  renderRgbd(scene_, world_, settings_.camera, drive_.state().pose, cameraNoise_, image_);
  return image_;
}

const std::vector<float>& Simulation::castLidar() {
  castScan(scene_, settings_.lidar, drive_.state().pose, lidarNoise_, ranges_);
  return ranges_;
}

}  // namespace explorb::sim
