// explorb-gs command: one mission command, acknowledged by the robot's reader or reported as not.
#include <chrono>
#include <thread>

#include "drivers/dds/Endpoint.hpp"
#include "drivers/dds/Topics.hpp"
#include "sim_bridge/ground/station/Views.hpp"

namespace explorb::gs {

CommandResult sendCommand(const dds::Participant& p, dds::CommandKind kind, double waitSeconds) {
  auto w = dds::Writer<dds::Command>::create(p, "rt/explorb/command", dds::qosOf("rt/explorb/command"));
  if (auto* s = std::get_if<dds::Status>(&w)) return CommandResult::failed(s->message());
  auto& writer = std::get<0>(w);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(waitSeconds);
  while (writer.matchedReaders() == 0 && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  dds::Command c{};
  c.header.stamp.sec = static_cast<std::int32_t>(std::chrono::duration_cast<std::chrono::seconds>(now).count());
  c.header.stamp.nanosec =
      static_cast<std::uint32_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(now).count() % 1000000000);
  c.header.frame_id = const_cast<char*>("");
  c.command = static_cast<std::uint8_t>(kind);
  c.sequence_number = static_cast<std::uint32_t>(std::chrono::duration_cast<std::chrono::milliseconds>(now).count());
  if (dds::Status s = writer.write(c); !s.ok()) return CommandResult::failed(s.message());
  CommandResult r;
  r.delivered = writer.matchedReaders() > 0 && dds_wait_for_acks(writer.get(), DDS_SECS(2)) == DDS_RETCODE_OK;
  return r;
}

}  // namespace explorb::gs
