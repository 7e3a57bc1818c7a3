// EmulatedDrive's SDO server: expedited transfers over a small object dictionary.
//   index   type  access  object
//   0x1000  u32   ro      device type (0x00020192: CiA 402, servo)
//   0x1017  u16   rw      producer heartbeat time, ms (0: off)
//   0x6040  u16   rw      controlword (drives the power state machine, as RPDO1 does)
//   0x6041  u16   ro      statusword
//   0x6060  i8    rw      modes of operation (only 3, profile velocity, is accepted)
//   0x6061  i8    ro      modes of operation display
//   0x6064  i32   ro      position actual value, counts
//   0x606C  i32   ro      velocity actual value, counts/s
//   0x6083  u32   rw      profile acceleration, counts/s^2 (> 0)
//   0x60FF  i32   rw      target velocity, counts/s
// Aborts: unknown index NoObject, sub-index other than 0 NoSubIndex, write to a read-only object
// ReadOnly, a size other than the object's LengthMismatch, a bad value ValueRange, and what
// decodeRequest answers for transfers that are not expedited.
#include <array>

#include "sim_bridge/simulator/drives/EmulatedDrive.hpp"

namespace explorb::sim::drives {

namespace canopen = can::canopen;
namespace cia402 = can::cia402;
using canopen::SdoAbort;
using canopen::SdoAddress;
using canopen::SdoRequest;
using canopen::SdoResponse;

namespace {

struct ObjectInfo {
  std::uint16_t index;
  std::uint8_t size;  // bytes
  bool writable;
};

constexpr std::array<ObjectInfo, 10> kDictionary{{
    {cia402::kDeviceType, 4, false},
    {cia402::kProducerHeartbeat, 2, true},
    {cia402::kControlword, 2, true},
    {cia402::kStatusword, 2, false},
    {cia402::kModesOfOperation, 1, true},
    {cia402::kModesDisplay, 1, false},
    {cia402::kPositionActual, 4, false},
    {cia402::kVelocityActual, 4, false},
    {cia402::kProfileAcceleration, 4, true},
    {cia402::kTargetVelocity, 4, true},
}};

const ObjectInfo* find(std::uint16_t index) noexcept {
  for (const auto& o : kDictionary) {
    if (o.index == index) return &o;
  }
  return nullptr;
}

SdoResponse aborted(SdoAddress a, SdoAbort code) noexcept {
  return SdoResponse{SdoResponse::Kind::Aborted, a, static_cast<std::uint32_t>(code), 4};
}

// Checks common to both directions; nullptr with `abort` set when the address is not served.
const ObjectInfo* lookUp(SdoAddress a, SdoResponse& abort) noexcept {
  const ObjectInfo* o = find(a.index);
  if (o == nullptr) {
    abort = aborted(a, SdoAbort::NoObject);
  } else if (a.subIndex != 0) {
    abort = aborted(a, SdoAbort::NoSubIndex);
    o = nullptr;
  }
  return o;
}

std::uint32_t bitsOf(std::int32_t v) noexcept { return static_cast<std::uint32_t>(v); }
std::uint32_t bitsOf(std::int8_t v) noexcept { return static_cast<std::uint8_t>(v); }

}  // namespace

void EmulatedDrive::onSdo(const can::CanFrame& f, rt::Nanos now, FrameBuffer& out) noexcept {
  if (nmt_ != canopen::NmtState::PreOperational && nmt_ != canopen::NmtState::Operational) {
    ++counters_.ignored;  // stopped: only NMT and heartbeat
    return;
  }
  std::optional<SdoResponse> abort;
  const auto request = canopen::decodeRequest(f, params_.node, abort);
  SdoResponse response;
  if (request) {
    response = request->kind == SdoRequest::Kind::Upload ? upload(request->address) : download(*request, now, out);
  } else if (abort) {
    response = *abort;
  } else {
    if (f.len != 8) {
      ++counters_.malformed;
    } else {
      ++counters_.ignored;  // the client's own abort: nothing to answer
    }
    return;
  }
  ++counters_.sdoRequests;
  if (response.kind == SdoResponse::Kind::Aborted) ++counters_.sdoAborts;
  send(canopen::encodeResponse(params_.node, response), out);
}

SdoResponse EmulatedDrive::upload(SdoAddress a) const noexcept {
  SdoResponse abort;
  const ObjectInfo* o = lookUp(a, abort);
  if (o == nullptr) return abort;
  std::uint32_t value = 0;
  switch (o->index) {
    case cia402::kDeviceType:
      value = cia402::kDeviceTypeServo;
      break;
    case cia402::kProducerHeartbeat:
      value = heartbeatMs_;
      break;
    case cia402::kControlword:
      value = power_.controlword();
      break;
    case cia402::kStatusword:
      value = statusword();
      break;
    case cia402::kModesOfOperation:
    case cia402::kModesDisplay:
      value = bitsOf(modeOfOperation_);
      break;
    case cia402::kPositionActual:
      value = bitsOf(positionCounts());
      break;
    case cia402::kVelocityActual:
      value = bitsOf(velocityCounts());
      break;
    case cia402::kProfileAcceleration:
      value = profileAcceleration_;
      break;
    case cia402::kTargetVelocity:
      value = bitsOf(targetVelocity_);
      break;
    default:
      return aborted(a, SdoAbort::General);
  }
  return SdoResponse{SdoResponse::Kind::Uploaded, a, value, o->size};
}

SdoResponse EmulatedDrive::download(const SdoRequest& r, rt::Nanos now, FrameBuffer& out) noexcept {
  SdoResponse abort;
  const ObjectInfo* o = lookUp(r.address, abort);
  if (o == nullptr) return abort;
  if (!o->writable) return aborted(r.address, SdoAbort::ReadOnly);
  if (r.size != o->size) return aborted(r.address, SdoAbort::LengthMismatch);
  switch (o->index) {
    case cia402::kProducerHeartbeat:
      heartbeatMs_ = static_cast<std::uint16_t>(r.value);
      restartHeartbeat(now);  // the new period counts from the write
      break;
    case cia402::kControlword:
      applyControlword(static_cast<std::uint16_t>(r.value), out);
      break;
    case cia402::kModesOfOperation: {
      const auto mode = static_cast<std::int8_t>(static_cast<std::uint8_t>(r.value));
      if (mode != cia402::kProfileVelocityMode) return aborted(r.address, SdoAbort::ValueRange);
      modeOfOperation_ = mode;
      break;
    }
    case cia402::kProfileAcceleration:
      if (r.value == 0) return aborted(r.address, SdoAbort::ValueRange);
      profileAcceleration_ = r.value;
      break;
    case cia402::kTargetVelocity:
      targetVelocity_ = static_cast<std::int32_t>(r.value);
      break;
    default:
      return aborted(r.address, SdoAbort::General);
  }
  return SdoResponse{SdoResponse::Kind::Downloaded, r.address, 0, 0};
}

}  // namespace explorb::sim::drives
