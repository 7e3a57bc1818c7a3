// EmulatedDrive: NMT slave, heartbeat producer, PDOs, the motor and the injected faults. The SDO
// server (the object dictionary) is in EmulatedDriveSdo.cpp.
#include "sim_bridge/simulator/drives/EmulatedDrive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "drivers/can/protocol/Pdo.hpp"

namespace explorb::sim::drives {

namespace canopen = can::canopen;
namespace cia402 = can::cia402;
using canopen::NmtState;
using cia402::State;

namespace {

constexpr double kVelocityWindow = 20;  // counts/s: 0x606D, the "target reached" window
constexpr std::uint8_t kErrorRegisterGeneric = 0x01;

std::uint32_t profileAccelerationOf(double a) noexcept {
  if (!(a >= 1)) return 1;  // also NaN
  if (a >= 4294967295.0) return std::numeric_limits<std::uint32_t>::max();
  return static_cast<std::uint32_t>(std::lround(a));
}

}  // namespace

EmulatedDrive::EmulatedDrive(const DriveParams& params, rt::Nanos start) noexcept
    : params_(params),
      motor_(params.timeConstant, params.initialPosition),
      bootAt_(start),
      lastUpdate_(start),
      lastMasterAt_(start),
      heartbeatMs_(params.heartbeatMs),
      modeOfOperation_(params.modeOfOperation),
      profileAcceleration_(profileAccelerationOf(params.maxAcceleration)),
      rng_(0x9E3779B9U ^ (std::uint32_t{params.node} * 0x01000193U)) {
  if (!(params_.countsPerRev > 0)) params_.countsPerRev = 4096;
  if (!(params_.quickStopDeceleration > 0)) params_.quickStopDeceleration = 60000;
}

// --- time -------------------------------------------------------------------------------------

// The motor runs to the watchdog's deadline first, so where it stops does not depend on when the
// drive is polled.
void EmulatedDrive::advance(rt::Nanos now) noexcept {
  if (const rt::Nanos lossAt = commLossAt(); lossAt <= now) {
    moveMotor(lossAt);
    ++counters_.commLoss;
    targetVelocity_ = 0;
    power_.connectionLost();
  }
  moveMotor(now);
  settle();
}

void EmulatedDrive::moveMotor(rt::Nanos to) noexcept {
  if (to <= lastUpdate_) return;
  const double dt = rt::toSeconds(to - lastUpdate_);
  const bool following = power_.operationEnabled() && modeOfOperation_ == cia402::kProfileVelocityMode && !silent_;
  if (following) {
    motor_.follow(dt, static_cast<double>(targetVelocity_), static_cast<double>(profileAcceleration_));
  } else {
    motor_.stop(dt, params_.quickStopDeceleration);
  }
  lastUpdate_ = to;
}

rt::Nanos EmulatedDrive::commLossAt() const noexcept {
  if (params_.commLossMs == 0 || !power_.operationEnabled() || silent_) return rt::kNever;
  return lastMasterAt_ + rt::Nanos{params_.commLossMs} * rt::kNanosPerMilli;
}

void EmulatedDrive::settle() noexcept {
  if (power_.state() == State::FaultReactionActive && motor_.velocity() == 0) power_.faultReactionDone();
}

rt::Nanos EmulatedDrive::poll(rt::Nanos now, FrameBuffer& out) noexcept {
  advance(now);
  if (rebootPending_) {
    rebootPending_ = false;
    leaveOperational();
    resetApplication();
    heartbeatMs_ = params_.heartbeatMs;
    nmt_ = NmtState::BootUp;
    bootAt_ = now + rt::Nanos{kRebootMs} * rt::kNanosPerMilli;
  }
  if (nmt_ == NmtState::BootUp) {
    if (now < bootAt_) return bootAt_;
    boot(now, out);
  }
  if (emergencyPending_) {
    emergencyPending_ = false;
    raiseEmergency(out);
  }
  if (garbagePending_) {
    garbagePending_ = false;
    sendGarbage(out);
  }
  produceHeartbeat(now, out);

  rt::Nanos wake = std::min(nextHeartbeat_, commLossAt());
  if (emergencyPending_ || garbagePending_) wake = now;
  if (power_.state() == State::FaultReactionActive) {
    const double t = motor_.timeToStop(params_.quickStopDeceleration);
    const rt::Nanos stopAt = t < 1e6 ? now + static_cast<rt::Nanos>(std::ceil(t * 1e9)) + 1 : rt::kNever;
    wake = std::min(wake, stopAt);
  }
  return wake;
}

void EmulatedDrive::inject(Fault fault) noexcept {
  switch (fault) {
    case Fault::StopHeartbeat:
      heartbeatStopped_ = true;
      break;
    case Fault::Emergency:
      emergencyPending_ = true;
      break;
    case Fault::Silent:
      silent_ = true;
      power_.connectionLost();
      break;
    case Fault::Garbage:
      garbagePending_ = true;
      break;
    case Fault::Recover:
      heartbeatStopped_ = false;
      silent_ = false;
      break;
    case Fault::Reboot:
      rebootPending_ = true;
      break;
  }
}

// --- NMT and heartbeat -------------------------------------------------------------------------

void EmulatedDrive::boot(rt::Nanos now, FrameBuffer& out) noexcept {
  nmt_ = NmtState::PreOperational;
  power_.boot();
  ++counters_.heartbeats;
  send(canopen::heartbeatFrame(params_.node, NmtState::BootUp), out);
  restartHeartbeat(now);
}

void EmulatedDrive::resetApplication() noexcept {
  power_.reset();
  targetVelocity_ = 0;
  modeOfOperation_ = params_.modeOfOperation;
  profileAcceleration_ = profileAccelerationOf(params_.maxAcceleration);
  errorActive_ = false;
}

void EmulatedDrive::restartHeartbeat(rt::Nanos now) noexcept {
  nextHeartbeat_ = heartbeatMs_ == 0 ? rt::kNever : now + rt::Nanos{heartbeatMs_} * rt::kNanosPerMilli;
}

void EmulatedDrive::produceHeartbeat(rt::Nanos now, FrameBuffer& out) noexcept {
  if (heartbeatMs_ == 0 || now < nextHeartbeat_) return;
  const rt::Nanos period = rt::Nanos{heartbeatMs_} * rt::kNanosPerMilli;
  nextHeartbeat_ += ((now - nextHeartbeat_) / period + 1) * period;  // late: one frame, missed slots skipped
  if (heartbeatStopped_ || silent_) return;
  ++counters_.heartbeats;
  send(canopen::heartbeatFrame(params_.node, nmt_), out);
}

void EmulatedDrive::leaveOperational() noexcept {
  if (nmt_ == NmtState::Operational) power_.connectionLost();
}

void EmulatedDrive::onNmt(const can::CanFrame& f, rt::Nanos now, FrameBuffer& out) noexcept {
  if (f.len != 2) {
    ++counters_.malformed;
    return;
  }
  if (f.data[1] != 0 && f.data[1] != params_.node) {
    ++counters_.ignored;
    return;
  }
  switch (static_cast<canopen::NmtCommand>(f.data[0])) {
    case canopen::NmtCommand::Start:
      nmt_ = NmtState::Operational;
      break;
    case canopen::NmtCommand::Stop:
      leaveOperational();
      nmt_ = NmtState::Stopped;
      break;
    case canopen::NmtCommand::PreOperational:
      leaveOperational();
      nmt_ = NmtState::PreOperational;
      break;
    case canopen::NmtCommand::ResetNode:
      resetApplication();
      heartbeatMs_ = params_.heartbeatMs;
      boot(now, out);
      break;
    case canopen::NmtCommand::ResetCommunication:
      leaveOperational();
      heartbeatMs_ = params_.heartbeatMs;
      boot(now, out);
      break;
    default:
      ++counters_.malformed;
      return;
  }
  ++counters_.nmtCommands;
}

// --- frames in ---------------------------------------------------------------------------------

void EmulatedDrive::onFrame(const can::CanFrame& frame, rt::Nanos now, FrameBuffer& out) noexcept {
  ++counters_.framesSeen;
  advance(now);
  if (silent_ || nmt_ == NmtState::BootUp || frame.error() || frame.extended() || (frame.id & can::kRtrFlag) != 0) {
    ++counters_.ignored;
    return;
  }
  const std::uint32_t id = frame.canId();
  if (id == canopen::kNmt) {
    onNmt(frame, now, out);
  } else if (id == canopen::kSync) {
    onSync(frame, out);
  } else if (id == canopen::kRpdo1 + params_.node) {
    onRpdo1(frame, out);
  } else if (id == canopen::kSdoRx + params_.node) {
    onSdo(frame, now, out);
  } else {
    ++counters_.ignored;
  }
}

void EmulatedDrive::onSync(const can::CanFrame& f, FrameBuffer& out) noexcept {
  if (f.len > 1) {  // 0, or 1 with a SYNC counter
    ++counters_.malformed;
    return;
  }
  heardMaster();
  if (nmt_ != NmtState::Operational) {
    ++counters_.ignored;
    return;
  }
  ++counters_.syncs;
  send(canopen::encode(params_.node, canopen::Tpdo1{statusword(), velocityCounts()}), out);
  send(canopen::encode(params_.node, canopen::Tpdo2{positionCounts()}), out);
}

void EmulatedDrive::onRpdo1(const can::CanFrame& f, FrameBuffer& out) noexcept {
  if (nmt_ != NmtState::Operational) {
    ++counters_.ignored;
    return;
  }
  const auto pdo = canopen::decodeRpdo1(f, params_.node);
  if (!pdo) {
    ++counters_.malformed;
    return;
  }
  heardMaster();
  ++counters_.rpdos;
  targetVelocity_ = pdo->targetVelocity;
  applyControlword(pdo->controlword, out);
}

void EmulatedDrive::applyControlword(std::uint16_t cw, FrameBuffer& out) noexcept {
  const bool wasEnabled = power_.operationEnabled();
  const PowerStateMachine::Event event = power_.apply(cw);
  if (!wasEnabled && power_.operationEnabled()) heardMaster();  // the watchdog starts afresh (also by SDO)
  if (event == PowerStateMachine::Event::FaultReset && errorActive_) {
    errorActive_ = false;
    if (canSendEmergency()) sendEmergency(kEmcyErrorReset, 0x00, out);
  }
}

// --- faults and frames out ---------------------------------------------------------------------

bool EmulatedDrive::canSendEmergency() const noexcept {
  return nmt_ == NmtState::PreOperational || nmt_ == NmtState::Operational;  // CiA 301: not when stopped
}

void EmulatedDrive::raiseEmergency(FrameBuffer& out) noexcept {
  if (power_.state() == State::Fault || power_.state() == State::FaultReactionActive) return;
  power_.fault();
  errorActive_ = true;
  if (canSendEmergency()) sendEmergency(kEmcyOverCurrent, kErrorRegisterGeneric, out);
  settle();
}

void EmulatedDrive::sendEmergency(std::uint16_t code, std::uint8_t errorRegister, FrameBuffer& out) noexcept {
  can::CanFrame f;
  f.id = canopen::kEmcy + params_.node;
  f.len = 8;
  canopen::putU16(&f.data[0], code);
  f.data[2] = errorRegister;
  ++counters_.emergencies;
  send(f, out);
}

void EmulatedDrive::send(const can::CanFrame& f, FrameBuffer& out) noexcept {
  if (!silent_) out.push(f);
}

std::uint32_t EmulatedDrive::nextRandom() noexcept {  // xorshift32: deterministic per node
  rng_ ^= rng_ << 13;
  rng_ ^= rng_ >> 17;
  rng_ ^= rng_ << 5;
  return rng_;
}

// Frames every decoder of the protocol layer rejects: this node's TPDOs and heartbeat with wrong
// lengths or contents, SDO responses nobody asked for that are not valid responses either, the
// TPDO1 identifier as a 29-bit and as a remote frame, and random data on identifiers of the block
// 0x101..0x17F, which the predefined connection set leaves unused (so no one is commanded by them).
void EmulatedDrive::sendGarbage(FrameBuffer& out) noexcept {
  if (silent_) return;
  const std::uint32_t node = params_.node;
  auto emit = [&](std::uint32_t id, std::uint8_t len, std::uint8_t first) {
    can::CanFrame f;
    f.id = id;
    f.len = len;
    f.data[0] = first;
    for (std::size_t i = 1; i < f.data.size(); ++i) f.data[i] = static_cast<std::uint8_t>(nextRandom());
    ++counters_.garbage;
    out.push(f);
  };
  emit(canopen::kTpdo1 + node, 5, 0x37);  // statusword + 3 bytes of velocity
  emit(canopen::kTpdo1 + node, 8, 0x37);
  emit(canopen::kTpdo2 + node, 3, 0x00);
  emit(canopen::kHeartbeat + node, 0, 0x00);
  emit(canopen::kHeartbeat + node, 2, 0x05);
  emit(canopen::kHeartbeat + node, 1, 0x33);  // not an NMT state
  emit(canopen::kSdoTx + node, 8, 0xE0);      // command specifier 7: no such response
  emit(canopen::kSdoTx + node, 4, 0x4F);      // an upload response cut short
  emit(canopen::kEmcy + node, 3, 0x10);       // EMCY cut short
  for (int i = 0; i < 3; ++i) {
    emit(0x101 + nextRandom() % 0x7F, static_cast<std::uint8_t>(nextRandom() % 9),
         static_cast<std::uint8_t>(nextRandom()));
  }
  emit(can::kEffFlag | (canopen::kTpdo1 + node), 6, 0x37);
  emit(can::kRtrFlag | (canopen::kTpdo1 + node), 0, 0x00);
}

// --- what the drive reports --------------------------------------------------------------------

std::uint16_t EmulatedDrive::statusword() const noexcept {
  std::uint16_t sw = static_cast<std::uint16_t>(cia402::statuswordOf(power_.state()) | cia402::kRemote);
  const double v = motor_.velocity();
  const bool reached = (power_.state() == State::OperationEnabled && modeOfOperation_ == cia402::kProfileVelocityMode &&
                        std::abs(v - static_cast<double>(targetVelocity_)) <= kVelocityWindow) ||
                       (power_.state() == State::QuickStopActive && v == 0);
  if (reached) sw = static_cast<std::uint16_t>(sw | cia402::kTargetReached);
  return sw;
}

std::int32_t EmulatedDrive::velocityCounts() const noexcept {
  const double v = std::round(motor_.velocity());
  constexpr double kMax = std::numeric_limits<std::int32_t>::max(), kMin = std::numeric_limits<std::int32_t>::min();
  return static_cast<std::int32_t>(std::clamp(v, kMin, kMax));
}

double EmulatedDrive::wheelVelocity() const noexcept {
  return motor_.velocity() / params_.countsPerRev * 2 * std::numbers::pi;
}

double EmulatedDrive::wheelAngle() const noexcept {
  return motor_.exactPosition() / params_.countsPerRev * 2 * std::numbers::pi;
}

}  // namespace explorb::sim::drives
