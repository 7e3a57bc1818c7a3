#pragma once
// What every writer of the robot's telemetry shares: a DDS writer on its topic of the topic table
// (drivers/dds/Topics.hpp, whose QoS it takes), made at start-up, and the count of samples written
// and refused. The writers build their messages in storage fixed at start-up; Cyclone serialises
// them on the calling (low-priority) worker.
#include <atomic>
#include <cstdint>
#include <optional>
#include <string_view>

#include "drivers/dds/Endpoint.hpp"
#include "drivers/dds/Participant.hpp"
#include "drivers/dds/Topics.hpp"
#include "drivers/dds/Types.hpp"
#include "realtime/time/Time.hpp"

namespace explorb::telemetry {

struct PublisherCounters {
  std::atomic<std::uint64_t> published{0}, failed{0};
};

// header.stamp from the mission clock, header.frame_id `frame` (a string literal).
inline void stampHeader(std_msgs_msg_dds__Header_& h, rt::Nanos t, const char* frame) noexcept {
  h.stamp.sec = static_cast<std::int32_t>(t / rt::kNanosPerSecond);
  h.stamp.nanosec = static_cast<std::uint32_t>(t % rt::kNanosPerSecond);
  h.frame_id = const_cast<char*>(frame);
}

// The writer of message type M on `topic`, or none when DDS refuses it (the error in `refused`).
template <typename M>
[[nodiscard]] std::optional<dds::Writer<M>> makeWriter(const dds::Participant& p, std::string_view topic,
                                                       std::string* refused = nullptr) {
  auto created = dds::Writer<M>::create(p, topic, dds::qosOf(topic));
  if (auto* ok = std::get_if<dds::Writer<M>>(&created)) return std::move(*ok);
  if (refused != nullptr) *refused = std::string(topic) + " refused: " + std::get<dds::Status>(created).message();
  return std::nullopt;
}

}  // namespace explorb::telemetry
