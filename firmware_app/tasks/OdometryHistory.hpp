#pragma once
// The last few seconds of wheel odometry as one reader task received it from motor_control, and
// the base's odometry pose at any stamp inside them (linear between two samples, the yaw unwrapped
// across +-pi). Fixed storage; navigation and tracking each keep one.
#include <array>
#include <cmath>
#include <cstddef>

#include "drivers/can/device/DiffBase.hpp"
#include "realtime/time/Clock.hpp"

namespace explorb::app {

struct StampedOdometry {
  rt::Nanos stamp{0};  // motor_control's protocol clock (simulation time under clock.source rt_clock)
  can::Odometry odometry;
};

class OdometryHistory {
 public:
  static constexpr std::size_t kCapacity = 128;  // a few seconds at the readers' rates

  void push(const StampedOdometry& o) noexcept {
    if (count_ == 0) first_ = o;
    samples_[count_++ % kCapacity] = o;
  }
  [[nodiscard]] bool empty() const noexcept { return count_ == 0; }
  [[nodiscard]] const StampedOdometry& first() const noexcept { return first_; }  // the very first sample
  [[nodiscard]] const StampedOdometry& newest() const noexcept { return at(count_ - 1); }

  // The odometry at `t`: interpolated inside the history, extrapolated at the newest sample's
  // velocity after it, the oldest before it; false when there is none. `maxGap`: a stamp further than this from the
  // samples is refused (0: no limit).
  [[nodiscard]] bool at(rt::Nanos t, can::Odometry& out, rt::Nanos maxGap = 0) const noexcept {
    if (count_ == 0) return false;
    const std::size_t oldest = count_ > kCapacity ? count_ - kCapacity : 0;
    if (maxGap > 0 && (t > newest().stamp + maxGap || t < at(oldest).stamp - maxGap)) return false;
    out = newest().odometry;
    if (t > newest().stamp) {
      const double dt = rt::toSeconds(t - newest().stamp);
      out.x += out.v * std::cos(out.yaw) * dt;
      out.y += out.v * std::sin(out.yaw) * dt;
      out.yaw += out.w * dt;
      return true;
    }
    for (std::size_t i = count_ - 1; i > oldest; --i) {
      const StampedOdometry& b = at(i);
      const StampedOdometry& a = at(i - 1);
      if (t > b.stamp) break;
      if (t >= a.stamp) {
        const double f =
            b.stamp > a.stamp ? static_cast<double>(t - a.stamp) / static_cast<double>(b.stamp - a.stamp) : 0.0;
        out = a.odometry;
        out.x += f * (b.odometry.x - a.odometry.x);
        out.y += f * (b.odometry.y - a.odometry.y);
        out.yaw += f * std::remainder(b.odometry.yaw - a.odometry.yaw, 2 * M_PI);
        return true;
      }
      out = a.odometry;
    }
    return true;
  }

 private:
  [[nodiscard]] const StampedOdometry& at(std::size_t i) const noexcept { return samples_[i % kCapacity]; }

  std::array<StampedOdometry, kCapacity> samples_{};
  std::size_t count_{0};
  StampedOdometry first_;
};

}  // namespace explorb::app
