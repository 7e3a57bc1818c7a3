#pragma once
// A frame produced periodically: the SYNC producer and the master's own heartbeat. Due times on
// an absolute grid start + k * period, so the rate never drifts; a late poll sends one frame and
// skips the missed slots (counted), never a burst. Clock injected: poll(now) says what to send,
// nextDue() when to call again.
#include <optional>

#include "drivers/can/CanFrame.hpp"
#include "realtime/time/Time.hpp"

namespace explorb::can::canopen {

class PeriodicFrame {
 public:
  PeriodicFrame(CanFrame frame, rt::Nanos period, rt::Nanos start) noexcept
      : frame_(frame), period_(period), next_(start) {}

  [[nodiscard]] std::optional<CanFrame> poll(rt::Nanos now) noexcept {
    if (now < next_) return std::nullopt;
    const rt::Nanos late = (now - next_) / period_;  // whole periods missed
    skipped_ += static_cast<std::uint64_t>(late);
    next_ += (late + 1) * period_;
    ++sent_;
    return frame_;
  }
  [[nodiscard]] rt::Nanos nextDue() const noexcept { return next_; }
  [[nodiscard]] std::uint64_t sent() const noexcept { return sent_; }
  [[nodiscard]] std::uint64_t skipped() const noexcept { return skipped_; }

 private:
  CanFrame frame_;
  rt::Nanos period_;
  rt::Nanos next_;
  std::uint64_t sent_{0}, skipped_{0};
};

}  // namespace explorb::can::canopen
