#include "firmware_app/navigation/Recovery.hpp"

#include <cmath>

namespace explorb::navigation {

void Recovery::start(double t, double yaw, double w) noexcept {
  phase_ = Phase::Turn;
  direction_ = w < 0 ? -1.0 : 1.0;
  lastYaw_ = yaw;
  turned_ = 0;
  phaseSince_ = t;
}

Velocity Recovery::next(double t, Phase p) noexcept {
  phase_ = p;
  phaseSince_ = t;
  return {0, 0};
}

Velocity Recovery::step(double t, double yaw, const Pose2& base, const Pose2* keyframe, const Scan* scan,
                        GoalDriver& driver) noexcept {
  switch (phase_) {
    case Phase::Turn:
      turned_ += std::abs(std::remainder(yaw - lastYaw_, 2 * M_PI));
      lastYaw_ = yaw;
      if (turned_ < o_.turn) return {0, direction_ * o_.speed};
      return next(t, keyframe != nullptr ? Phase::Approach : Phase::Wait);
    case Phase::Approach: {
      if (keyframe == nullptr || t - phaseSince_ > o_.approach) return next(t, Phase::Wait);
      if (scan == nullptr) return {0, 0};
      bool arrived = false;
      const Velocity v = driver.driveTo(t, base, *scan, {keyframe->x, keyframe->y}, arrived);
      return arrived ? next(t, Phase::Face) : v;
    }
    case Phase::Face: {
      if (keyframe == nullptr) return next(t, Phase::Wait);
      const double error = std::remainder(keyframe->yaw - base.yaw, 2 * M_PI);
      if (std::abs(error) < o_.heading) return next(t, Phase::Wait);
      return {0, std::copysign(o_.speed, error)};
    }
    case Phase::Wait:
      if (o_.wait > 0 && t - phaseSince_ > o_.wait) phase_ = Phase::Failed;
      return {0, 0};
    case Phase::Failed:
      return {0, 0};
  }
  return {0, 0};
}

}  // namespace explorb::navigation
