#pragma once
// The clock interface the real-time core and the tasks read time from.
//
// MonotonicClock is CLOCK_MONOTONIC: periods, deadlines and budgets run on it on the robot.
// SimClock advances only when told (by the simulator's `rt/clock`, like ROS `use_sim_time`, or
// by a unit test as a fake clock). A worker whose work queue runs on a SimClock is woken each
// time the clock advances, through the wake hooks registered with it.
#include <array>
#include <atomic>
#include <cstddef>

#include "realtime/time/Time.hpp"

namespace explorb::rt {

class Clock {
 public:
  using WakeHook = void (*)(void* context) noexcept;

  virtual ~Clock() = default;
  [[nodiscard]] virtual Nanos now() const noexcept = 0;
  // True when now() is CLOCK_MONOTONIC, so a thread may sleep to its deadlines directly.
  [[nodiscard]] virtual bool isMonotonic() const noexcept = 0;
  // Registers a hook to run whenever time jumps forward (start-up only). A monotonic clock needs
  // none (threads sleep to its deadlines) and accepts it as a no-op. False when no room is left.
  [[nodiscard]] virtual bool addWakeHook(WakeHook hook, void* context) noexcept = 0;
};

class MonotonicClock final : public Clock {
 public:
  [[nodiscard]] Nanos now() const noexcept override;
  [[nodiscard]] bool isMonotonic() const noexcept override { return true; }
  [[nodiscard]] bool addWakeHook(WakeHook, void*) noexcept override { return true; }
  // The process-wide instance.
  static MonotonicClock& instance() noexcept;
};

// Reads CLOCK_MONOTONIC without going through the interface.
[[nodiscard]] Nanos monotonicNow() noexcept;

class SimClock final : public Clock {
 public:
  static constexpr std::size_t kMaxWakeHooks = 16;

  explicit SimClock(Nanos start = 0) : now_(start) {}

  [[nodiscard]] Nanos now() const noexcept override { return now_.load(std::memory_order_acquire); }
  [[nodiscard]] bool isMonotonic() const noexcept override { return false; }

  // Moves time forward to `t` (never backwards: an older time is ignored and false returned,
  // which is how out-of-order clock samples are rejected) and runs the wake hooks.
  bool advanceTo(Nanos t) noexcept;
  bool advanceBy(Nanos dt) noexcept { return advanceTo(now() + dt); }

  // Hooks run after every advance, on the advancing thread. At most kMaxWakeHooks.
  [[nodiscard]] bool addWakeHook(WakeHook hook, void* context) noexcept override;

 private:
  struct Hook {
    WakeHook fn{nullptr};
    void* context{nullptr};
  };
  std::atomic<Nanos> now_;
  std::array<Hook, kMaxWakeHooks> hooks_{};
  std::atomic<std::size_t> hookCount_{0};
};

}  // namespace explorb::rt
