#include "drivers/can/device/DriveSetup.hpp"

#include <cstdio>

#include "drivers/can/protocol/Cia402.hpp"
#include "drivers/can/protocol/SdoClient.hpp"
#include "realtime/time/Clock.hpp"

namespace explorb::can {
namespace {

using canopen::SdoClient;
using canopen::SdoRequest;

std::string hex(std::uint32_t v, int digits) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%0*X", digits, v);
  return b;
}

// One transfer, retried on timeout; other traffic on the bus (PDOs, heartbeats) is skipped.
std::string transfer(Transport& bus, SdoClient& c, const SdoRequest& r, const DriveSetupOptions& o,
                     std::uint32_t& value) {
  const std::string what = "drive " + std::to_string(c.server()) + ", object " + hex(r.address.index, 4) + ":" +
                           std::to_string(r.address.subIndex);
  for (int attempt = 0; attempt < o.attempts; ++attempt) {
    const auto frame = c.start(r, rt::monotonicNow());
    if (!frame || !bus.send(*frame))
      return what + ": cannot send the SDO request (bus " + toString(bus.status().state) + ")";
    while (c.status() == SdoClient::Status::Pending) {
      CanFrame f;
      const rt::Nanos left = c.deadline() - rt::monotonicNow();
      if (bus.receive(f, left > 0 ? left : 0)) (void)c.onFrame(f);
      c.poll(rt::monotonicNow());
    }
    if (c.status() == SdoClient::Status::Done) {
      value = c.response().value;
      return {};
    }
    if (c.status() == SdoClient::Status::Aborted) {
      const auto code = static_cast<canopen::SdoAbort>(c.response().value);
      return what + ": the drive refused (" + hex(c.response().value, 8) + ", " + canopen::describe(code) + ")";
    }
  }
  return what + ": no answer within " + std::to_string(o.sdoTimeout / rt::kNanosPerMilli) + " ms, " +
         std::to_string(o.attempts) + " attempts (is the drive powered and on the bus?)";
}

std::string configureOne(Transport& bus, canopen::NodeId node, const DriveSetupOptions& o) {
  SdoClient c(node, o.sdoTimeout);
  for (const SetupStep& step : setupSteps(o)) {
    std::uint32_t v = 0;
    if (auto e = transfer(bus, c, step.request, o, v); !e.empty()) return e;
    if (const char* wrong = step.check(v); wrong != nullptr) {
      return "drive " + std::to_string(node) + ", object " + hex(step.request.address.index, 4) + ": " + hex(v, 8) +
             " " + wrong;
    }
  }
  return {};
}

}  // namespace

std::array<SetupStep, kSetupSteps> setupSteps(const DriveSetupOptions& o) noexcept {
  using Kind = SdoRequest::Kind;
  constexpr auto any = [](std::uint32_t) noexcept -> const char* { return nullptr; };
  return {{
      {{Kind::Upload, {cia402::kDeviceType, 0}, 0, 4},
       [](std::uint32_t v) noexcept -> const char* {
         return (v & 0xFFFF) == 402 ? nullptr
                                    : "is not a CiA 402 drive (expected profile 402 = 0x0192 in the low 16 bits)";
       }},
      {{Kind::Download, {cia402::kModesOfOperation, 0}, static_cast<std::uint32_t>(cia402::kProfileVelocityMode), 1},
       any},
      {{Kind::Upload, {cia402::kModesDisplay, 0}, 0, 4},
       [](std::uint32_t v) noexcept -> const char* {
         return static_cast<std::int8_t>(v) == cia402::kProfileVelocityMode
                    ? nullptr
                    : "in mode display 0x6061 after setting profile velocity mode (expected 3)";
       }},
      {{Kind::Download, {cia402::kProducerHeartbeat, 0}, o.heartbeatMs, 2}, any},
  }};
}

std::string configureDrives(Transport& bus, std::span<const canopen::NodeId> nodes, const DriveSetupOptions& o) {
  for (const canopen::NodeId n : nodes) {
    if (auto e = configureOne(bus, n, o); !e.empty()) return e;
  }
  for (const canopen::NodeId n : nodes) {
    if (!bus.send(canopen::nmtCommand(canopen::NmtCommand::Start, n)))
      return "cannot send NMT start to drive " + std::to_string(n);
  }
  return {};
}

}  // namespace explorb::can
