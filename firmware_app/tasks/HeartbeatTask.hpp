#pragma once
// Proves the process is alive: counts beats and keeps the time of the last one (health and
// telemetry read both later).
#include <atomic>
#include <cstdint>

#include "realtime/sched/Task.hpp"

namespace explorb::app {

class HeartbeatTask final : public rt::Runnable {
 public:
  void run(const rt::TaskContext& ctx) noexcept override {
    lastBeat_.store(ctx.now, std::memory_order_relaxed);
    beats_.fetch_add(1, std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t beats() const noexcept { return beats_.load(std::memory_order_relaxed); }
  [[nodiscard]] rt::Nanos lastBeat() const noexcept { return lastBeat_.load(std::memory_order_relaxed); }

 private:
  std::atomic<std::uint64_t> beats_{0};
  std::atomic<rt::Nanos> lastBeat_{0};
};

}  // namespace explorb::app
