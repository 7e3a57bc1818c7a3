#include "drivers/sensors/ScanInput.hpp"

#include <algorithm>

#include "drivers/dds/Topics.hpp"

namespace explorb::sensors {
namespace {

rt::Nanos stampOf(const builtin_interfaces_msg_dds__Time_& t) noexcept {
  return rt::Nanos{t.sec} * rt::kNanosPerSecond + t.nanosec;
}

}  // namespace

std::variant<std::unique_ptr<ScanInput>, dds::Status> ScanInput::create(const dds::Participant& p) {
  constexpr std::string_view kScan = "rt/scan";
  auto r = dds::Reader<dds::LaserScan>::create(p, kScan, dds::qosOf(kScan));
  if (auto* s = std::get_if<dds::Status>(&r)) return *s;
  return std::unique_ptr<ScanInput>(new ScanInput(std::move(std::get<0>(r))));
}

std::size_t ScanInput::poll() {
  std::size_t n = 0;
  reader_.take([&](const dds::LaserScan& m, const dds_sample_info_t&) {
    if (m.ranges._length > static_cast<std::uint32_t>(LaserScan::kMaxBeams)) {
      rejected_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    const rt::Nanos stamp = stampOf(m.header.stamp);
    if (received_.load(std::memory_order_relaxed) > 0 &&
        stamp <= lastStamp_.load(std::memory_order_relaxed)) {  // late or repeated: the newer scan stands
      outOfOrder_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    LaserScan& s = scratch_;
    s.stamp = stamp;
    s.angleMin = m.angle_min;
    s.angleIncrement = m.angle_increment;
    s.rangeMin = m.range_min;
    s.rangeMax = m.range_max;
    s.count = static_cast<int>(m.ranges._length);
    std::copy_n(m.ranges._buffer, m.ranges._length, s.ranges.begin());
    lastStamp_.store(s.stamp, std::memory_order_relaxed);
    mailbox_.publish(std::move(s));
    received_.fetch_add(1, std::memory_order_relaxed);
    ++n;
  });
  return n;
}

std::variant<std::unique_ptr<ClockInput>, dds::Status> ClockInput::create(const dds::Participant& p,
                                                                          rt::SimClock& clock) {
  constexpr std::string_view kClock = "rt/clock";
  auto r = dds::Reader<dds::Clock>::create(p, kClock, dds::qosOf(kClock));
  if (auto* s = std::get_if<dds::Status>(&r)) return *s;
  return std::unique_ptr<ClockInput>(new ClockInput(std::move(std::get<0>(r)), clock));
}

std::size_t ClockInput::poll() {
  std::size_t n = 0;
  reader_.take([&](const dds::Clock& m, const dds_sample_info_t&) {
    if (!clock_.advanceTo(stampOf(m.clock)) && stampOf(m.clock) < clock_.now()) {
      outOfOrder_.fetch_add(1, std::memory_order_relaxed);
    }
    received_.fetch_add(1, std::memory_order_relaxed);
    lastWall_.store(rt::monotonicNow(), std::memory_order_relaxed);
    ++n;
  });
  return n;
}

}  // namespace explorb::sensors
