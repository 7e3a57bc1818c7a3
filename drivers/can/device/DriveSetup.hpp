#pragma once
// Start-up of the wheel drives (SPEC section 4), before the real-time loop: for each drive, by
// expedited SDO, check the device type (0x1000: a CiA 402 device), set profile velocity mode
// (0x6060 = 3, read back from 0x6061) and the heartbeat period (0x1017), then NMT start. Blocking
// with timeouts, on the start-up thread only; a failure names the drive, the object and the
// reason (the abort code's text, or the timeout), and nothing is started.
#include <array>
#include <span>
#include <string>

#include "drivers/can/protocol/Cia301.hpp"
#include "drivers/can/protocol/Sdo.hpp"
#include "drivers/can/transport/Transport.hpp"

namespace explorb::can {

struct DriveSetupOptions {
  rt::Nanos sdoTimeout{100 * rt::kNanosPerMilli};
  int attempts{3};                 // per SDO transfer (a lost frame is retried)
  std::uint16_t heartbeatMs{100};  // what the drives are told to produce
};

// The set-up of one drive, the same at start-up and after a drive rebooted (DriveRestart): its
// expedited SDO transfers in order, each with what its answer must be.
struct SetupStep {
  canopen::SdoRequest request;
  // nullptr when the answer's value is right, else what is wrong with it (for the message).
  const char* (*check)(std::uint32_t value) noexcept;
};
inline constexpr std::size_t kSetupSteps = 4;
[[nodiscard]] std::array<SetupStep, kSetupSteps> setupSteps(const DriveSetupOptions& o) noexcept;

// Empty string on success, else what failed.
std::string configureDrives(Transport& bus, std::span<const canopen::NodeId> nodes, const DriveSetupOptions& o = {});

}  // namespace explorb::can
