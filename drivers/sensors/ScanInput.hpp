#pragma once
// The lidar's and the simulator clock's way into the real-time core, polled on wq:dds_io like the
// camera (CameraInput.hpp). ScanInput copies each valid rt/scan into a fixed-size scan (no
// allocation after start-up) and hands it over latest wins; the navigation task takes it.
// ClockInput follows rt/clock (ROS use_sim_time): it moves a SimClock forward (older samples are
// rejected by the clock itself) and remembers the wall time of the last sample, so that a silent
// simulator is noticed in wall time even though simulation time has stopped.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <variant>

#include "drivers/dds/Endpoint.hpp"
#include "realtime/queues/Mailbox.hpp"
#include "realtime/time/Clock.hpp"

namespace explorb::sensors {

struct LaserScan {
  static constexpr int kMaxBeams = 2048;
  rt::Nanos stamp{0};                                              // header stamp (sensor time)
  float angleMin{0}, angleIncrement{0}, rangeMin{0}, rangeMax{0};  // rad, m (REP 103, laser frame)
  int count{0};
  std::array<float, kMaxBeams> ranges{};  // m; inf/NaN: no return
};

class ScanInput {
 public:
  static std::variant<std::unique_ptr<ScanInput>, dds::Status> create(const dds::Participant& p);
  std::size_t poll();                                                                // wq:dds_io: scans published
  [[nodiscard]] bool latest(LaserScan& out) noexcept { return mailbox_.take(out); }  // one real-time reader
  [[nodiscard]] std::uint64_t received() const noexcept { return received_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t rejected() const noexcept { return rejected_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return mailbox_.drops(); }
  // Scans stamped no later than the newest one taken (late, repeated): refused, the newer stands.
  [[nodiscard]] std::uint64_t outOfOrder() const noexcept { return outOfOrder_.load(std::memory_order_relaxed); }
  [[nodiscard]] rt::Nanos lastStamp() const noexcept { return lastStamp_.load(std::memory_order_relaxed); }

 private:
  explicit ScanInput(dds::Reader<dds::LaserScan> r) : reader_(std::move(r)) {}
  dds::Reader<dds::LaserScan> reader_;
  rt::Mailbox<LaserScan> mailbox_;
  LaserScan scratch_;
  std::atomic<std::uint64_t> received_{0}, rejected_{0};  // rejected: valid samples with more than kMaxBeams beams
  std::atomic<std::uint64_t> outOfOrder_{0};
  std::atomic<rt::Nanos> lastStamp_{0};
};

class ClockInput {
 public:
  static std::variant<std::unique_ptr<ClockInput>, dds::Status> create(const dds::Participant& p, rt::SimClock& clock);
  std::size_t poll();  // wq:dds_io: samples taken
  // Wall time (CLOCK_MONOTONIC) of the newest sample; 0 before the first.
  [[nodiscard]] rt::Nanos lastWall() const noexcept { return lastWall_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t received() const noexcept { return received_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t outOfOrder() const noexcept { return outOfOrder_.load(std::memory_order_relaxed); }

 private:
  ClockInput(dds::Reader<dds::Clock> r, rt::SimClock& clock) : reader_(std::move(r)), clock_(clock) {}
  dds::Reader<dds::Clock> reader_;
  rt::SimClock& clock_;
  std::atomic<rt::Nanos> lastWall_{0};
  std::atomic<std::uint64_t> received_{0}, outOfOrder_{0};
};

}  // namespace explorb::sensors
