// The emulated CANopen wheel drives (sim_bridge/simulator/drives): boot-up and heartbeat, the SDO server
// and its aborts, NMT states, the CiA 402 enable sequence seen through TPDO1, the motor's step
// response, acceleration limit and position wrap-around, quick stop, every injected fault, the
// communication-loss watchdog, the DriveBus on a VirtualBus, and no allocation after construction.
// Time is driven by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "drivers/can/protocol/Pdo.hpp"
#include "drivers/can/protocol/Sdo.hpp"
#include "drivers/can/transport/VirtualBus.hpp"
#include "sim_bridge/simulator/drives/DriveBus.hpp"
#include "sim_bridge/simulator/drives/EmulatedDrive.hpp"
#include "tests/support/AllocCounter.hpp"

namespace explorb::sim::drives {
namespace {

namespace canopen = can::canopen;
namespace cia402 = can::cia402;
using can::CanFrame;
using canopen::NmtCommand;
using canopen::NmtState;
using canopen::SdoAbort;
using canopen::SdoRequest;
using canopen::SdoResponse;
using cia402::State;

constexpr rt::Nanos ms(std::int64_t v) { return v * rt::kNanosPerMilli; }

SdoRequest readOf(std::uint16_t index, std::uint8_t sub = 0) { return {SdoRequest::Kind::Upload, {index, sub}, 0, 4}; }
SdoRequest writeOf(std::uint16_t index, std::uint32_t value, std::uint8_t size, std::uint8_t sub = 0) {
  return {SdoRequest::Kind::Download, {index, sub}, value, size};
}

// One drive and a fake clock. Every call returns what the drive sent in it. Tests that leave the
// drive enabled for over 250 ms without an RPDO1 or SYNC set commLossMs = 0: no master feeds the
// communication-loss watchdog there.
class Rig {
 public:
  explicit Rig(DriveParams p = {}) : drive(p, 0) {}

  std::vector<CanFrame> pollAt(rt::Nanos t) {
    now = t;
    out_.clear();
    lastWake = drive.poll(t, out_);
    return {out_.begin(), out_.end()};
  }
  std::vector<CanFrame> deliver(const CanFrame& f, rt::Nanos t) {
    now = t;
    out_.clear();
    drive.onFrame(f, t, out_);
    return {out_.begin(), out_.end()};
  }
  std::vector<CanFrame> deliver(const CanFrame& f) { return deliver(f, now); }

  // An SDO exchange at `now`: the response of this drive, nullopt if it did not answer.
  std::optional<SdoResponse> sdo(const SdoRequest& r) { return sdoFrame(canopen::encodeRequest(drive.node(), r)); }
  std::optional<SdoResponse> sdoFrame(const CanFrame& request) {
    for (const CanFrame& f : deliver(request)) {
      if (auto resp = canopen::decodeResponse(f, drive.node())) return resp;
    }
    return std::nullopt;
  }
  void rpdo(std::uint16_t cw, std::int32_t target) {
    deliver(canopen::encode(drive.node(), canopen::Rpdo1{cw, target}));
  }

  struct Tpdos {
    std::optional<canopen::Tpdo1> t1;
    std::optional<canopen::Tpdo2> t2;
    std::size_t frames{0};
  };
  Tpdos sync(rt::Nanos t) {
    const auto frames = deliver(canopen::syncFrame(), t);
    Tpdos r;
    r.frames = frames.size();
    if (frames.size() >= 1) r.t1 = canopen::decodeTpdo1(frames[0], drive.node());
    if (frames.size() >= 2) r.t2 = canopen::decodeTpdo2(frames[1], drive.node());
    return r;
  }
  Tpdos sync() { return sync(now); }

  // Booted, operational, profile velocity mode, operation enabled, at `now`.
  void bootToEnabled() {
    pollAt(now);
    deliver(canopen::nmtCommand(NmtCommand::Start, drive.node()));
    ASSERT_EQ(sdo(writeOf(cia402::kModesOfOperation, 3, 1))->kind, SdoResponse::Kind::Downloaded);
    rpdo(cia402::kShutdown, 0);
    rpdo(cia402::kSwitchOn, 0);
    rpdo(cia402::kEnableOperation, 0);
    ASSERT_EQ(drive.state(), State::OperationEnabled);
  }
  // Polls every `step` from now to `until`.
  void runTo(rt::Nanos until, rt::Nanos step = ms(1)) {
    while (now < until) pollAt(std::min(now + step, until));
  }

  EmulatedDrive drive;
  rt::Nanos now{0};
  rt::Nanos lastWake{0};

 private:
  FrameBuffer out_;
};

std::vector<CanFrame> heartbeatsOf(const std::vector<CanFrame>& frames, canopen::NodeId node) {
  std::vector<CanFrame> r;
  for (const CanFrame& f : frames) {
    if (auto hb = canopen::parseHeartbeat(f); hb && hb->node == node) r.push_back(f);
  }
  return r;
}

// --- NMT slave and heartbeat -------------------------------------------------------------------

TEST(EmulatedDrive, BootUpThenHeartbeatEvery100ms) {
  Rig rig;
  EXPECT_EQ(rig.drive.nmtState(), NmtState::BootUp);
  EXPECT_EQ(rig.drive.state(), State::NotReadyToSwitchOn);
  const auto boot = rig.pollAt(0);
  ASSERT_EQ(boot.size(), 1u);
  EXPECT_EQ(boot[0].id, 0x701u);
  EXPECT_EQ(boot[0].len, 1);
  EXPECT_EQ(boot[0].data[0], 0x00) << "boot-up";
  EXPECT_EQ(rig.drive.nmtState(), NmtState::PreOperational);
  EXPECT_EQ(rig.drive.state(), State::SwitchOnDisabled);
  EXPECT_EQ(rig.lastWake, ms(100));

  EXPECT_TRUE(rig.pollAt(ms(99)).empty());
  std::vector<rt::Nanos> times;
  for (rt::Nanos t = ms(100); t <= ms(1000); t += ms(1)) {
    const auto frames = rig.pollAt(t);
    for (const CanFrame& f : frames) {
      EXPECT_EQ(f.id, 0x701u);
      ASSERT_EQ(f.len, 1);
      EXPECT_EQ(f.data[0], 0x7F) << "pre-operational";
      times.push_back(t);
    }
  }
  ASSERT_EQ(times.size(), 10u);
  for (std::size_t i = 0; i < times.size(); ++i) EXPECT_EQ(times[i], ms(100) * static_cast<rt::Nanos>(i + 1));

  // 0x1017 = 50: the new period counts from the write.
  rig.now = ms(1005);
  ASSERT_EQ(rig.sdo(writeOf(cia402::kProducerHeartbeat, 50, 2))->kind, SdoResponse::Kind::Downloaded);
  EXPECT_EQ(rig.drive.heartbeatMs(), 50);
  times.clear();
  for (rt::Nanos t = ms(1006); t <= ms(1300); t += ms(1)) {
    if (!rig.pollAt(t).empty()) times.push_back(t);
  }
  EXPECT_EQ(times, (std::vector<rt::Nanos>{ms(1055), ms(1105), ms(1155), ms(1205), ms(1255)}));

  // A late poll sends one heartbeat, not a burst, and stays on the grid.
  EXPECT_EQ(rig.pollAt(ms(1501)).size(), 1u);
  EXPECT_EQ(rig.lastWake, ms(1505));

  // 0 switches the heartbeat off.
  ASSERT_EQ(rig.sdo(writeOf(cia402::kProducerHeartbeat, 0, 2))->kind, SdoResponse::Kind::Downloaded);
  EXPECT_TRUE(rig.pollAt(ms(3000)).empty());
  EXPECT_EQ(rig.lastWake, rt::kNever);
}

TEST(EmulatedDrive, BootsAtItsStartTime) {
  EmulatedDrive drive(DriveParams{.node = 5}, ms(20));
  FrameBuffer out;
  EXPECT_EQ(drive.poll(ms(10), out), ms(20));
  EXPECT_TRUE(out.empty());
  drive.onFrame(canopen::nmtCommand(NmtCommand::Start, 0), ms(15), out);
  EXPECT_EQ(drive.nmtState(), NmtState::BootUp) << "deaf while initialising";
  EXPECT_EQ(drive.poll(ms(20), out), ms(120));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 0x705u);
}

TEST(EmulatedDrive, NmtStatesGatePdosAndSdo) {
  Rig rig(DriveParams{.node = 1});
  rig.pollAt(0);
  // Pre-operational: SDO yes, PDOs no.
  EXPECT_EQ(rig.sync().frames, 0u);
  rig.rpdo(cia402::kShutdown, 100);
  EXPECT_EQ(rig.drive.controlword(), 0) << "RPDO ignored in pre-operational";
  EXPECT_EQ(rig.drive.targetVelocity(), 0);
  EXPECT_TRUE(rig.sdo(readOf(cia402::kDeviceType)));

  // A start for another node changes nothing; start-all (01 00) does.
  rig.deliver(canopen::nmtCommand(NmtCommand::Start, 2));
  EXPECT_EQ(rig.drive.nmtState(), NmtState::PreOperational);
  CanFrame shortNmt = canopen::nmtCommand(NmtCommand::Start, 1);
  shortNmt.len = 1;
  rig.deliver(shortNmt);
  EXPECT_EQ(rig.drive.nmtState(), NmtState::PreOperational) << "NMT of the wrong length";
  EXPECT_EQ(rig.drive.counters().malformed, 1u);
  rig.deliver(canopen::nmtCommand(NmtCommand::Start, 0));
  EXPECT_EQ(rig.drive.nmtState(), NmtState::Operational);
  const auto tpdos = rig.sync();
  ASSERT_EQ(tpdos.frames, 2u);
  EXPECT_TRUE(tpdos.t1) << "TPDO1 first";
  EXPECT_TRUE(tpdos.t2) << "then TPDO2";
  rig.rpdo(cia402::kShutdown, 100);
  EXPECT_EQ(rig.drive.state(), State::ReadyToSwitchOn);
  EXPECT_EQ(rig.drive.targetVelocity(), 100);
  auto hb = heartbeatsOf(rig.pollAt(ms(100)), 1);
  ASSERT_EQ(hb.size(), 1u);
  EXPECT_EQ(hb[0].data[0], 0x05) << "operational";

  // Stopped: only NMT and heartbeat.
  rig.deliver(canopen::nmtCommand(NmtCommand::Stop, 1));
  EXPECT_EQ(rig.drive.nmtState(), NmtState::Stopped);
  EXPECT_EQ(rig.sync().frames, 0u);
  EXPECT_FALSE(rig.sdo(readOf(cia402::kDeviceType)));
  rig.rpdo(cia402::kSwitchOn, 0);
  EXPECT_EQ(rig.drive.state(), State::ReadyToSwitchOn);
  hb = heartbeatsOf(rig.pollAt(ms(200)), 1);
  ASSERT_EQ(hb.size(), 1u);
  EXPECT_EQ(hb[0].data[0], 0x04) << "stopped";

  rig.deliver(canopen::nmtCommand(NmtCommand::PreOperational, 1));
  EXPECT_EQ(rig.drive.nmtState(), NmtState::PreOperational);
  EXPECT_TRUE(rig.sdo(readOf(cia402::kDeviceType)));
  EXPECT_EQ(rig.sync().frames, 0u);
}

TEST(EmulatedDrive, LeavingOperationalWhileEnabledQuickStops) {
  Rig rig(DriveParams{.node = 1});
  rig.bootToEnabled();
  rig.deliver(canopen::nmtCommand(NmtCommand::PreOperational, 0));
  EXPECT_EQ(rig.drive.state(), State::QuickStopActive);
  rig.deliver(canopen::nmtCommand(NmtCommand::Start, 0));
  rig.rpdo(cia402::kEnableOperation, 0);
  EXPECT_EQ(rig.drive.state(), State::OperationEnabled);
  rig.deliver(canopen::nmtCommand(NmtCommand::Stop, 0));
  EXPECT_EQ(rig.drive.state(), State::QuickStopActive);
}

TEST(EmulatedDrive, ResetCommunicationAndResetNodeBootAgain) {
  Rig rig(DriveParams{.node = 2});
  rig.pollAt(0);
  rig.deliver(canopen::nmtCommand(NmtCommand::Start, 2));
  ASSERT_EQ(rig.sdo(writeOf(cia402::kProducerHeartbeat, 50, 2))->kind, SdoResponse::Kind::Downloaded);
  ASSERT_EQ(rig.sdo(writeOf(cia402::kModesOfOperation, 3, 1))->kind, SdoResponse::Kind::Downloaded);
  rig.rpdo(cia402::kShutdown, 500);

  rig.now = ms(30);
  auto frames = rig.deliver(canopen::nmtCommand(NmtCommand::ResetCommunication, 2));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, 0x702u);
  EXPECT_EQ(frames[0].data[0], 0x00) << "boot-up";
  EXPECT_EQ(rig.drive.nmtState(), NmtState::PreOperational);
  EXPECT_EQ(rig.drive.heartbeatMs(), 100) << "communication parameters back to their defaults";
  EXPECT_EQ(rig.drive.modeOfOperation(), 3) << "application parameters kept";
  EXPECT_EQ(rig.drive.state(), State::ReadyToSwitchOn);
  EXPECT_TRUE(rig.pollAt(ms(129)).empty());
  EXPECT_EQ(heartbeatsOf(rig.pollAt(ms(130)), 2).size(), 1u);

  frames = rig.deliver(canopen::nmtCommand(NmtCommand::ResetNode, 0));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].data[0], 0x00);
  EXPECT_EQ(rig.drive.state(), State::SwitchOnDisabled);
  EXPECT_EQ(rig.drive.modeOfOperation(), 0);
  EXPECT_EQ(rig.drive.targetVelocity(), 0);
  EXPECT_EQ(rig.drive.controlword(), 0);
}

// --- SDO server --------------------------------------------------------------------------------

TEST(EmulatedDrive, SdoReadsEveryObject) {
  Rig rig(DriveParams{.node = 1, .initialPosition = -5});
  rig.pollAt(0);
  struct Expect {
    std::uint16_t index;
    std::uint32_t value;
    std::uint8_t size;
  };
  for (const Expect& e :
       {Expect{0x1000, 0x00020192, 4}, Expect{0x1017, 100, 2}, Expect{0x6040, 0, 2}, Expect{0x6041, 0x0240, 2},
        Expect{0x6060, 0, 1}, Expect{0x6061, 0, 1}, Expect{0x6064, 0xFFFFFFFB, 4}, Expect{0x606C, 0, 4},
        Expect{0x6083, 30000, 4}, Expect{0x60FF, 0, 4}}) {
    const auto r = rig.sdo(readOf(e.index));
    ASSERT_TRUE(r) << std::hex << e.index;
    EXPECT_EQ(r->kind, SdoResponse::Kind::Uploaded) << std::hex << e.index;
    EXPECT_EQ(r->address.index, e.index);
    EXPECT_EQ(r->value, e.value) << std::hex << e.index;
    EXPECT_EQ(r->size, e.size) << std::hex << e.index;
  }
}

TEST(EmulatedDrive, SdoWritesTakeEffect) {
  Rig rig;
  rig.pollAt(0);
  auto written = [&](std::uint16_t index, std::uint32_t value, std::uint8_t size) {
    const auto r = rig.sdo(writeOf(index, value, size));
    return r && r->kind == SdoResponse::Kind::Downloaded && r->address.index == index;
  };
  EXPECT_TRUE(written(0x60FF, static_cast<std::uint32_t>(-1234), 4));
  EXPECT_EQ(rig.drive.targetVelocity(), -1234);
  EXPECT_EQ(rig.sdo(readOf(0x60FF))->value, static_cast<std::uint32_t>(-1234));
  EXPECT_TRUE(written(0x6083, 5000, 4));
  EXPECT_EQ(rig.sdo(readOf(0x6083))->value, 5000u);
  EXPECT_TRUE(written(0x6060, 3, 1));
  EXPECT_EQ(rig.sdo(readOf(0x6061))->value, 3u);
  EXPECT_TRUE(written(0x6040, cia402::kShutdown, 2));
  EXPECT_EQ(rig.drive.state(), State::ReadyToSwitchOn);
  EXPECT_EQ(cia402::stateOf(static_cast<std::uint16_t>(rig.sdo(readOf(0x6041))->value)), State::ReadyToSwitchOn);
}

TEST(EmulatedDrive, SdoAbortsEveryCase) {
  Rig rig;
  rig.pollAt(0);
  auto abortOf = [&](const SdoRequest& r) -> std::uint32_t {
    const auto resp = rig.sdo(r);
    if (!resp || resp->kind != SdoResponse::Kind::Aborted || resp->address != r.address) return 0;
    return resp->value;
  };
  auto code = [](SdoAbort a) { return static_cast<std::uint32_t>(a); };
  EXPECT_EQ(abortOf(readOf(0x2000)), code(SdoAbort::NoObject));
  EXPECT_EQ(abortOf(writeOf(0x2000, 1, 4)), code(SdoAbort::NoObject));
  EXPECT_EQ(abortOf(readOf(0x6041, 1)), code(SdoAbort::NoSubIndex));
  EXPECT_EQ(abortOf(writeOf(0x60FF, 1, 4, 2)), code(SdoAbort::NoSubIndex));
  EXPECT_EQ(abortOf(writeOf(0x6041, 1, 2)), code(SdoAbort::ReadOnly));
  EXPECT_EQ(abortOf(writeOf(0x1000, 1, 4)), code(SdoAbort::ReadOnly));
  EXPECT_EQ(abortOf(writeOf(0x6064, 1, 4)), code(SdoAbort::ReadOnly));
  EXPECT_EQ(abortOf(writeOf(0x1017, 50, 4)), code(SdoAbort::LengthMismatch));
  EXPECT_EQ(abortOf(writeOf(0x6060, 3, 2)), code(SdoAbort::LengthMismatch));
  EXPECT_EQ(abortOf(writeOf(0x60FF, 1, 2)), code(SdoAbort::LengthMismatch));
  EXPECT_EQ(abortOf(writeOf(0x6060, 1, 1)), code(SdoAbort::ValueRange));
  EXPECT_EQ(abortOf(writeOf(0x6060, 0xFD, 1)), code(SdoAbort::ValueRange)) << "-3";
  EXPECT_EQ(abortOf(writeOf(0x6083, 0, 4)), code(SdoAbort::ValueRange));
  EXPECT_EQ(rig.drive.modeOfOperation(), 0) << "a refused write changes nothing";
  EXPECT_EQ(rig.drive.heartbeatMs(), 100);

  // Not expedited (segmented download initiate, block upload): the abort decodeRequest gives.
  for (const std::uint8_t cmd : {std::uint8_t{0x21}, std::uint8_t{0xA0}, std::uint8_t{0xE0}}) {
    CanFrame f = canopen::encodeRequest(1, readOf(0x1000));
    f.data[0] = cmd;
    std::optional<SdoResponse> expected;
    ASSERT_FALSE(canopen::decodeRequest(f, 1, expected));
    ASSERT_TRUE(expected) << int{cmd};
    const auto resp = rig.sdoFrame(f);
    ASSERT_TRUE(resp) << int{cmd};
    EXPECT_EQ(resp->kind, SdoResponse::Kind::Aborted);
    EXPECT_EQ(resp->value, expected->value);
    EXPECT_EQ(resp->address.index, 0x1000);
  }
  // Not answered at all: another node's request, a request of the wrong length, a client abort.
  EXPECT_TRUE(rig.deliver(canopen::encodeRequest(2, readOf(0x1000))).empty());
  CanFrame shortReq = canopen::encodeRequest(1, readOf(0x1000));
  shortReq.len = 7;
  const auto malformedBefore = rig.drive.counters().malformed;
  EXPECT_TRUE(rig.deliver(shortReq).empty());
  EXPECT_EQ(rig.drive.counters().malformed, malformedBefore + 1);
  CanFrame clientAbort = canopen::encodeRequest(1, readOf(0x1000));
  clientAbort.data[0] = 0x80;
  EXPECT_TRUE(rig.deliver(clientAbort).empty());
}

// --- CiA 402 through the PDOs ------------------------------------------------------------------

TEST(EmulatedDrive, EnableSequenceSeenThroughTpdo1) {
  Rig rig(DriveParams{.node = 1});
  rig.pollAt(0);
  rig.deliver(canopen::nmtCommand(NmtCommand::Start, 1));
  auto stateAfter = [&](std::uint16_t cw) {
    rig.rpdo(cw, 0);
    const auto t = rig.sync();
    EXPECT_TRUE(t.t1);
    return t.t1 ? cia402::stateOf(t.t1->statusword) : State::NotReadyToSwitchOn;
  };
  EXPECT_EQ(cia402::stateOf(rig.sync().t1->statusword), State::SwitchOnDisabled);
  EXPECT_EQ(stateAfter(0x0F), State::SwitchOnDisabled) << "no jump from switch on disabled";
  EXPECT_EQ(stateAfter(0x06), State::ReadyToSwitchOn);
  EXPECT_EQ(stateAfter(0x07), State::SwitchedOn);
  EXPECT_EQ(stateAfter(0x0F), State::OperationEnabled);
  const auto sw = rig.sync().t1->statusword;
  EXPECT_EQ(sw & 0x6F, 0x27);
  EXPECT_NE(sw & cia402::kRemote, 0);
  EXPECT_EQ(stateAfter(0x07), State::SwitchedOn) << "disable operation";
  EXPECT_EQ(stateAfter(0x06), State::ReadyToSwitchOn) << "shutdown";
  EXPECT_EQ(stateAfter(0x0F), State::OperationEnabled) << "ready -> enabled directly";
  EXPECT_EQ(stateAfter(0x06), State::ReadyToSwitchOn) << "shutdown from enabled";
  EXPECT_EQ(stateAfter(0x02), State::SwitchOnDisabled) << "quick stop from ready";
  EXPECT_EQ(stateAfter(0x06), State::ReadyToSwitchOn);
  EXPECT_EQ(stateAfter(0x07), State::SwitchedOn);
  EXPECT_EQ(stateAfter(0x00), State::SwitchOnDisabled) << "disable voltage";
  EXPECT_EQ(stateAfter(0x06), State::ReadyToSwitchOn);
  EXPECT_EQ(stateAfter(0x0F), State::OperationEnabled);
  EXPECT_EQ(stateAfter(0x0D), State::SwitchOnDisabled) << "disable voltage from enabled (bit 1 clear)";
  EXPECT_EQ(stateAfter(0x80), State::SwitchOnDisabled) << "fault reset outside fault does nothing";
  CanFrame shortRpdo = canopen::encode(1, canopen::Rpdo1{0x06, 0});
  shortRpdo.len = 5;
  rig.deliver(shortRpdo);
  EXPECT_EQ(rig.drive.state(), State::SwitchOnDisabled) << "malformed RPDO1 ignored";
  EXPECT_EQ(rig.drive.counters().malformed, 1u);
}

// --- the motor ---------------------------------------------------------------------------------

TEST(EmulatedDrive, VelocityStepResponseIsFirstOrder) {
  Rig rig(DriveParams{.node = 1, .modeOfOperation = 3, .commLossMs = 0});
  rig.bootToEnabled();
  const double target = 1000;  // counts/s: target / tau = 20000 < 30000, the limit stays out of it
  rig.rpdo(cia402::kEnableOperation, static_cast<std::int32_t>(target));
  const rt::Nanos t0 = rig.now;
  rig.runTo(t0 + ms(50), ms(10));
  EXPECT_NEAR(rig.drive.motor().velocity(), 0.632 * target, 0.02 * target) << "63 % at one time constant";
  EXPECT_EQ(rig.sync().t1->velocityActual, rig.drive.velocityCounts());
  rig.runTo(t0 + ms(250), ms(10));
  EXPECT_NEAR(rig.drive.motor().velocity(), target * (1 - std::exp(-5.0)), 1.0);
  // The position is the integral: target * (t - tau (1 - e^(-t/tau))).
  const double expected = target * (0.25 - 0.05 * (1 - std::exp(-5.0)));
  EXPECT_NEAR(static_cast<double>(rig.drive.positionUnwrapped()), expected, 1.5);
  EXPECT_NEAR(rig.drive.wheelVelocity(), rig.drive.motor().velocity() / 4096 * 2 * std::numbers::pi, 1e-12);
  rig.runTo(t0 + ms(600), ms(10));
  const auto sw = rig.sync().t1->statusword;
  EXPECT_EQ(rig.drive.velocityCounts(), 1000);
  EXPECT_NE(sw & cia402::kTargetReached, 0);
}

TEST(EmulatedDrive, MotorResultDoesNotDependOnPollRate) {
  Rig fine(DriveParams{.node = 1, .modeOfOperation = 3}), coarse(DriveParams{.node = 1, .modeOfOperation = 3});
  fine.bootToEnabled();
  coarse.bootToEnabled();
  fine.rpdo(cia402::kEnableOperation, 3725);
  coarse.rpdo(cia402::kEnableOperation, 3725);
  fine.runTo(ms(170), ms(1));
  coarse.pollAt(ms(170));
  EXPECT_NEAR(fine.drive.motor().velocity(), coarse.drive.motor().velocity(), 1e-6);
  EXPECT_NEAR(fine.drive.motor().exactPosition(), coarse.drive.motor().exactPosition(), 1e-6);
}

TEST(EmulatedDrive, AccelerationLimitedAndReaches02MetresPerSecondIn03s) {
  Rig rig(DriveParams{.node = 1, .modeOfOperation = 3, .commLossMs = 0});
  rig.bootToEnabled();
  const double target = 0.2 / 0.035 / (2 * std::numbers::pi) * 4096;  // 0.2 m/s at a 0.035 m wheel: 3725 counts/s
  rig.rpdo(cia402::kEnableOperation, static_cast<std::int32_t>(std::lround(target)));
  double maxAccel = 0, last = 0;
  for (int i = 1; i <= 300; ++i) {
    rig.pollAt(ms(i));
    const double v = rig.drive.motor().velocity();
    maxAccel = std::max(maxAccel, (v - last) / 1e-3);
    last = v;
  }
  EXPECT_LE(maxAccel, 30000 * 1.0001);
  EXPECT_GE(maxAccel, 30000 * 0.999) << "the limit was active";
  EXPECT_GE(rig.drive.motor().velocity(), 0.99 * target) << "0.2 m/s within 0.3 s";

  // A lower 0x6083 lowers the limit.
  ASSERT_EQ(rig.sdo(writeOf(cia402::kProfileAcceleration, 5000, 4))->kind, SdoResponse::Kind::Downloaded);
  rig.rpdo(cia402::kEnableOperation, 0);
  const double v0 = rig.drive.motor().velocity();
  rig.pollAt(rig.now + ms(100));
  EXPECT_NEAR(v0 - rig.drive.motor().velocity(), 500, 1e-6);
}

TEST(EmulatedDrive, NoMotionWithoutProfileVelocityMode) {
  Rig rig(DriveParams{.node = 1});
  rig.pollAt(0);
  rig.deliver(canopen::nmtCommand(NmtCommand::Start, 1));
  rig.rpdo(0x06, 0);
  rig.rpdo(0x0F, 2000);
  ASSERT_EQ(rig.drive.state(), State::OperationEnabled);
  rig.pollAt(ms(200));
  EXPECT_EQ(rig.drive.velocityCounts(), 0) << "0x6060 is still 0";
}

TEST(EmulatedDrive, PositionExactAcrossInt32WrapAround) {
  constexpr std::int32_t start = std::numeric_limits<std::int32_t>::max() - 1000;
  Rig rig(DriveParams{.node = 1, .timeConstant = 0, .initialPosition = start, .modeOfOperation = 3, .commLossMs = 0});
  rig.bootToEnabled();
  rig.rpdo(cia402::kEnableOperation, 10000);
  const double angle0 = rig.drive.wheelAngle();
  // Ramp at 30000 counts/s^2 to 10000 counts/s (1/3 s, 1666.67 counts), then 10000 counts/s.
  rig.runTo(ms(1000), ms(10));
  const std::int64_t travelled = rig.drive.positionUnwrapped() - start;
  const double expected = 10000.0 * 1.0 - 0.5 * 10000.0 * (10000.0 / 30000.0);
  EXPECT_NEAR(static_cast<double>(travelled), expected, 1.0);
  EXPECT_LT(rig.drive.positionCounts(), 0) << "wrapped";
  const auto t2 = rig.sync().t2;
  ASSERT_TRUE(t2);
  EXPECT_EQ(t2->positionActual, rig.drive.positionCounts());
  EXPECT_EQ(t2->positionActual, static_cast<std::int32_t>(static_cast<std::uint32_t>(start + travelled)));
  // What a master does: the difference modulo 2^32.
  const auto delta =
      static_cast<std::int32_t>(static_cast<std::uint32_t>(t2->positionActual) - static_cast<std::uint32_t>(start));
  EXPECT_EQ(delta, travelled);
  EXPECT_NEAR(rig.drive.wheelAngle() - angle0, static_cast<double>(travelled) / 4096 * 2 * std::numbers::pi, 1e-3)
      << "unwrapped";
}

TEST(EmulatedDrive, QuickStopDeceleratesToZeroAndReenables) {
  Rig rig(DriveParams{.node = 1, .modeOfOperation = 3, .commLossMs = 0});
  rig.bootToEnabled();
  rig.rpdo(cia402::kEnableOperation, 3000);
  rig.runTo(ms(500), ms(10));
  ASSERT_NEAR(rig.drive.motor().velocity(), 3000, 1);
  rig.rpdo(cia402::kQuickStop, 3000);
  EXPECT_EQ(rig.drive.state(), State::QuickStopActive);
  EXPECT_EQ(cia402::stateOf(rig.sync().t1->statusword), State::QuickStopActive);
  rig.pollAt(ms(510));
  EXPECT_NEAR(rig.drive.motor().velocity(), 3000 - 60000 * 0.010, 1) << "quick-stop deceleration";
  rig.pollAt(ms(551));
  EXPECT_EQ(rig.drive.motor().velocity(), 0) << "3000 / 60000 = 50 ms";
  rig.rpdo(cia402::kShutdown, 3000);
  rig.pollAt(ms(700));
  EXPECT_EQ(rig.drive.state(), State::QuickStopActive) << "holds until enable or disable voltage";
  EXPECT_EQ(rig.drive.motor().velocity(), 0);
  EXPECT_NE(rig.sync().t1->statusword & cia402::kTargetReached, 0) << "halted";
  rig.rpdo(cia402::kEnableOperation, 3000);
  EXPECT_EQ(rig.drive.state(), State::OperationEnabled);
  rig.runTo(ms(1200), ms(10));
  EXPECT_NEAR(rig.drive.motor().velocity(), 3000, 1);
  rig.rpdo(cia402::kQuickStop, 3000);
  rig.rpdo(cia402::kDisableVoltage, 3000);
  EXPECT_EQ(rig.drive.state(), State::SwitchOnDisabled);
}

TEST(EmulatedDrive, DisabledMotorCoastsDown) {
  Rig rig(DriveParams{.node = 1, .modeOfOperation = 3, .commLossMs = 0});
  rig.bootToEnabled();
  rig.rpdo(cia402::kEnableOperation, -3000);
  rig.runTo(ms(500), ms(10));
  rig.rpdo(cia402::kDisableVoltage, -3000);
  rig.pollAt(ms(510));
  EXPECT_NEAR(rig.drive.motor().velocity(), -3000 + 600, 1) << "no jump to 0";
  rig.pollAt(ms(600));
  EXPECT_EQ(rig.drive.motor().velocity(), 0);
}

// --- fault injection ---------------------------------------------------------------------------

TEST(EmulatedDrive, EmergencyFaultAndFaultReset) {
  Rig rig(DriveParams{.node = 2, .modeOfOperation = 3, .commLossMs = 0});
  rig.bootToEnabled();
  rig.rpdo(cia402::kEnableOperation, 2000);
  rig.runTo(ms(50), ms(10));  // between heartbeats
  rig.drive.inject(Fault::Emergency);
  auto frames = rig.pollAt(ms(55));
  ASSERT_EQ(frames.size(), 1u);
  const CanFrame expected{0x082, 8, {0x10, 0x23, 0x01, 0, 0, 0, 0, 0}};
  EXPECT_EQ(frames[0], expected);
  const auto emcy = canopen::parseEmergency(frames[0]);
  ASSERT_TRUE(emcy);
  EXPECT_EQ(emcy->node, 2);
  EXPECT_EQ(emcy->errorCode, 0x2310);
  EXPECT_EQ(emcy->errorRegister, 0x01);
  EXPECT_EQ(rig.drive.state(), State::FaultReactionActive) << "still moving";
  EXPECT_EQ(cia402::stateOf(rig.sync().t1->statusword), State::FaultReactionActive);
  ASSERT_LT(rig.lastWake, ms(100)) << "wakes when the motor stands";
  rig.pollAt(rig.lastWake);
  EXPECT_EQ(rig.drive.state(), State::Fault);
  EXPECT_EQ(rig.drive.motor().velocity(), 0);
  EXPECT_EQ(cia402::stateOf(rig.sync().t1->statusword), State::Fault);
  rig.rpdo(cia402::kEnableOperation, 2000);
  EXPECT_EQ(rig.drive.state(), State::Fault) << "commands ignored in fault";

  // Fault reset: a rising edge of bit 7, answered with the EMCY error reset.
  frames = rig.deliver(canopen::encode(2, canopen::Rpdo1{cia402::kFaultReset, 0}));
  EXPECT_EQ(rig.drive.state(), State::SwitchOnDisabled);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], (CanFrame{0x082, 8, {}}));
  EXPECT_EQ(canopen::parseEmergency(frames[0])->errorCode, 0x0000);
  EXPECT_TRUE(rig.deliver(canopen::encode(2, canopen::Rpdo1{cia402::kFaultReset, 0})).empty()) << "no edge";
  rig.rpdo(cia402::kShutdown, 0);
  rig.rpdo(cia402::kSwitchOn, 0);
  rig.rpdo(cia402::kEnableOperation, 1000);
  EXPECT_EQ(rig.drive.state(), State::OperationEnabled);
  rig.runTo(rig.now + ms(300), ms(10));
  EXPECT_NEAR(rig.drive.motor().velocity(), 1000, 5) << "0.5 %";
}

TEST(EmulatedDrive, FaultResetNeedsAnEdgeAfterTheFault) {
  Rig rig(DriveParams{.node = 1});
  rig.bootToEnabled();
  rig.rpdo(cia402::kFaultReset, 0);  // bit 7 already high when the fault comes
  rig.drive.inject(Fault::Emergency);
  rig.pollAt(ms(10));
  EXPECT_EQ(rig.drive.state(), State::Fault) << "at standstill the reaction ends at once";
  rig.rpdo(cia402::kFaultReset, 0);
  EXPECT_EQ(rig.drive.state(), State::Fault);
  rig.rpdo(0, 0);
  rig.rpdo(cia402::kFaultReset, 0);
  EXPECT_EQ(rig.drive.state(), State::SwitchOnDisabled);
}

TEST(EmulatedDrive, StopHeartbeatKeepsEverythingElse) {
  Rig rig(DriveParams{.node = 1, .modeOfOperation = 3, .commLossMs = 0});
  rig.bootToEnabled();
  rig.drive.inject(Fault::StopHeartbeat);
  std::size_t heartbeats = 0;
  for (rt::Nanos t = ms(10); t <= ms(1000); t += ms(10)) {
    heartbeats += heartbeatsOf(rig.pollAt(t), 1).size();
    EXPECT_EQ(rig.sync().frames, 2u);
  }
  EXPECT_EQ(heartbeats, 0u);
  EXPECT_TRUE(rig.sdo(readOf(cia402::kStatusword)));
  rig.rpdo(cia402::kEnableOperation, 500);
  rig.drive.inject(Fault::Recover);
  rig.runTo(ms(1300), ms(10));
  EXPECT_NEAR(rig.drive.motor().velocity(), 500, 2.5) << "0.5 %";
  heartbeats = 0;
  for (rt::Nanos t = ms(1301); t <= ms(1600); t += ms(1)) heartbeats += heartbeatsOf(rig.pollAt(t), 1).size();
  EXPECT_EQ(heartbeats, 3u);
}

TEST(EmulatedDrive, SilentDriveIsOffTheBus) {
  Rig rig(DriveParams{.node = 1, .modeOfOperation = 3});
  rig.bootToEnabled();
  rig.rpdo(cia402::kEnableOperation, 3000);
  rig.runTo(ms(500), ms(10));
  rig.drive.inject(Fault::Silent);
  std::size_t sent = 0;
  for (rt::Nanos t = ms(510); t <= ms(1000); t += ms(10)) {
    sent += rig.pollAt(t).size();
    sent += rig.sync().frames;
    sent += rig.deliver(canopen::encodeRequest(1, readOf(0x1000))).size();
  }
  sent += rig.deliver(canopen::nmtCommand(NmtCommand::ResetNode, 0)).size();
  rig.drive.inject(Fault::Emergency);
  rig.drive.inject(Fault::Garbage);
  sent += rig.pollAt(ms(1010)).size();
  EXPECT_EQ(sent, 0u);
  EXPECT_EQ(rig.drive.nmtState(), NmtState::Operational) << "NMT ignored";
  EXPECT_EQ(rig.drive.motor().velocity(), 0) << "the motor stopped";
  rig.drive.inject(Fault::Recover);
  EXPECT_FALSE(heartbeatsOf(rig.pollAt(ms(1100)), 1).empty());
  const auto t = rig.sync();
  ASSERT_TRUE(t.t1);
  EXPECT_EQ(cia402::stateOf(t.t1->statusword), State::Fault) << "the over-current came while off the bus";
}

TEST(EmulatedDrive, SilentThenRecoverNeedsReenable) {
  Rig rig(DriveParams{.node = 1, .modeOfOperation = 3, .commLossMs = 0});
  rig.bootToEnabled();
  rig.rpdo(cia402::kEnableOperation, 3000);
  rig.runTo(ms(300), ms(10));
  rig.drive.inject(Fault::Silent);
  rig.runTo(ms(600), ms(10));
  rig.drive.inject(Fault::Recover);
  EXPECT_EQ(cia402::stateOf(rig.sync().t1->statusword), State::QuickStopActive) << "connection lost: quick stop";
  rig.pollAt(ms(700));
  EXPECT_EQ(rig.drive.motor().velocity(), 0);
  rig.rpdo(cia402::kEnableOperation, 3000);
  rig.runTo(ms(1100), ms(10));
  EXPECT_NEAR(rig.drive.motor().velocity(), 3000, 15) << "0.5 %";
}

// --- communication loss (0x6007 = 3: quick stop) ------------------------------------------------

TEST(EmulatedDrive, CommLossQuickStopsWithin250msOfTheLastRpdo) {
  Rig rig(DriveParams{.node = 1, .modeOfOperation = 3});
  Rig coarse(DriveParams{.node = 1, .modeOfOperation = 3});
  rig.bootToEnabled();
  coarse.bootToEnabled();
  for (rt::Nanos t = ms(10); t <= ms(500); t += ms(10)) {
    for (Rig* r : {&rig, &coarse}) {
      r->pollAt(t);
      r->rpdo(cia402::kEnableOperation, 3000);
    }
  }
  ASSERT_NEAR(rig.drive.motor().velocity(), 3000, 1);
  rig.runTo(ms(749));
  EXPECT_EQ(rig.drive.state(), State::OperationEnabled) << "not before 250 ms";
  EXPECT_EQ(rig.drive.counters().commLoss, 0u);
  EXPECT_EQ(rig.lastWake, ms(750)) << "the watchdog's deadline, before the heartbeat at 800 ms";
  rig.pollAt(ms(750));
  EXPECT_EQ(rig.drive.state(), State::QuickStopActive) << "250 ms after the last RPDO1";
  EXPECT_EQ(rig.drive.counters().commLoss, 1u);
  EXPECT_EQ(rig.drive.targetVelocity(), 0);
  EXPECT_EQ(cia402::stateOf(rig.sync().t1->statusword), State::QuickStopActive);
  rig.runTo(ms(780));
  // Polled once, 30 ms after the deadline: the motor followed until 750 ms, then decelerated.
  coarse.pollAt(ms(780));
  EXPECT_EQ(coarse.drive.state(), State::QuickStopActive);
  EXPECT_NEAR(coarse.drive.motor().velocity(), 3000 - 60000 * 0.030, 1);
  EXPECT_NEAR(coarse.drive.motor().velocity(), rig.drive.motor().velocity(), 1e-6);
  rig.runTo(ms(801));
  EXPECT_EQ(rig.drive.motor().velocity(), 0) << "3000 / 60000 = 50 ms";
  rig.runTo(ms(2000), ms(10));
  EXPECT_EQ(rig.drive.counters().commLoss, 1u) << "one event per loss";
}

TEST(EmulatedDrive, CommLossFedBySyncAloneAndOffAtZero) {
  Rig synced(DriveParams{.node = 1, .modeOfOperation = 3});
  Rig off(DriveParams{.node = 1, .modeOfOperation = 3, .commLossMs = 0});
  synced.bootToEnabled();
  off.bootToEnabled();
  synced.rpdo(cia402::kEnableOperation, 1000);
  off.rpdo(cia402::kEnableOperation, 1000);
  for (rt::Nanos t = ms(10); t <= ms(1000); t += ms(10)) {
    synced.pollAt(t);
    synced.sync();
    off.pollAt(t);
  }
  EXPECT_EQ(synced.drive.state(), State::OperationEnabled) << "SYNC keeps it alive";
  EXPECT_EQ(off.drive.state(), State::OperationEnabled) << "commLossMs = 0: no watchdog";
  EXPECT_NEAR(off.drive.motor().velocity(), 1000, 5);
  EXPECT_EQ(synced.drive.counters().commLoss + off.drive.counters().commLoss, 0u);
  EXPECT_EQ(off.lastWake, ms(1100)) << "only the heartbeat";
}

TEST(EmulatedDrive, CommLossRecoversAfterTheEnableSequence) {
  Rig rig(DriveParams{.node = 2, .modeOfOperation = 3});
  rig.bootToEnabled();
  rig.rpdo(cia402::kEnableOperation, 2000);
  rig.runTo(ms(400));
  ASSERT_EQ(rig.drive.state(), State::QuickStopActive);
  ASSERT_EQ(rig.drive.counters().commLoss, 1u);
  // The master is back: disable voltage, shutdown, switch on, enable operation, then its 100 Hz
  // cycle (SYNC and RPDO1).
  for (std::uint16_t cw : {cia402::kDisableVoltage, cia402::kShutdown, cia402::kSwitchOn}) rig.rpdo(cw, 0);
  rig.rpdo(cia402::kEnableOperation, 2000);
  EXPECT_EQ(rig.drive.state(), State::OperationEnabled);
  EXPECT_EQ(rig.drive.targetVelocity(), 2000);
  for (rt::Nanos t = ms(410); t <= ms(1000); t += ms(10)) {
    rig.pollAt(t);
    rig.sync();
    rig.rpdo(cia402::kEnableOperation, 2000);
  }
  EXPECT_EQ(rig.drive.state(), State::OperationEnabled);
  EXPECT_NEAR(rig.drive.motor().velocity(), 2000, 10) << "0.5 %";
  EXPECT_EQ(rig.drive.counters().commLoss, 1u);

  // Enabled again through SDO 0x6040 (no RPDO1): the watchdog counts from entering operation enabled.
  rig.rpdo(cia402::kQuickStop, 0);
  rig.runTo(ms(1100));
  ASSERT_EQ(rig.drive.state(), State::QuickStopActive);
  ASSERT_EQ(rig.sdo(writeOf(cia402::kControlword, cia402::kEnableOperation, 2))->kind, SdoResponse::Kind::Downloaded);
  ASSERT_EQ(rig.drive.state(), State::OperationEnabled);
  rig.runTo(ms(1349));
  EXPECT_EQ(rig.drive.state(), State::OperationEnabled);
  rig.runTo(ms(1350));
  EXPECT_EQ(rig.drive.state(), State::QuickStopActive);
  EXPECT_EQ(rig.drive.counters().commLoss, 2u);
}

TEST(EmulatedDrive, GarbageIsMalformedForEveryDecoder) {
  Rig rig(DriveParams{.node = 1});
  rig.bootToEnabled();
  rig.drive.inject(Fault::Garbage);
  const auto frames = rig.pollAt(ms(50));  // no heartbeat due
  EXPECT_GE(frames.size(), 10u);
  std::size_t randomIds = 0;
  for (const CanFrame& f : frames) {
    EXPECT_NE(f.canId(), canopen::kNmt) << "never commands anyone";
    EXPECT_NE(f.canId(), canopen::kSync);
    if (!f.extended() && f.canId() > 0x100 && f.canId() < 0x180) ++randomIds;
    EXPECT_FALSE(canopen::parseHeartbeat(f)) << std::hex << f.id;
    EXPECT_FALSE(canopen::parseEmergency(f)) << std::hex << f.id;
    for (int n = 1; n <= 127; ++n) {
      const auto node = static_cast<canopen::NodeId>(n);
      std::optional<SdoResponse> abort;
      EXPECT_FALSE(canopen::decodeTpdo1(f, node)) << std::hex << f.id;
      EXPECT_FALSE(canopen::decodeTpdo2(f, node)) << std::hex << f.id;
      EXPECT_FALSE(canopen::decodeRpdo1(f, node)) << std::hex << f.id;
      EXPECT_FALSE(canopen::decodeResponse(f, node)) << std::hex << f.id;
      EXPECT_FALSE(canopen::decodeRequest(f, node, abort)) << std::hex << f.id;
      EXPECT_FALSE(abort) << std::hex << f.id;
    }
  }
  EXPECT_EQ(randomIds, 3u);
  EXPECT_EQ(rig.drive.counters().garbage, frames.size());
  EXPECT_TRUE(rig.pollAt(ms(60)).empty()) << "one burst only";
  EXPECT_EQ(rig.drive.state(), State::OperationEnabled);
}

// --- DriveBus ----------------------------------------------------------------------------------

std::vector<CanFrame> drain(can::Transport& t) {
  std::vector<CanFrame> r;
  CanFrame f;
  while (t.receive(f, 0)) r.push_back(f);
  return r;
}

TEST(DriveBus, TwoDrivesOnAVirtualBus) {
  can::VirtualBus bus;
  auto& master = bus.connect();
  auto& drivesEnd = bus.connect();
  DriveBus drives(drivesEnd);
  EmulatedDrive* left = drives.add(DriveParams{.node = 1});
  EmulatedDrive* right = drives.add(DriveParams{.node = 2});
  ASSERT_NE(left, nullptr);
  ASSERT_NE(right, nullptr);
  EXPECT_EQ(drives.add(DriveParams{.node = 1}), nullptr) << "node taken";
  EXPECT_EQ(drives.add(DriveParams{.node = 0}), nullptr) << "not a node id";
  EXPECT_EQ(drives.size(), 2u);
  EXPECT_EQ(drives.drive(2), right);

  EXPECT_EQ(drives.step(0), ms(100));
  auto frames = drain(master);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].id, 0x701u);
  EXPECT_EQ(frames[1].id, 0x702u);

  // The master's start-up: NMT start all, 0x6060 = 3 on both, the enable sequence, then SYNC.
  master.send(canopen::nmtCommand(NmtCommand::Start, 0));
  for (canopen::NodeId n : {1, 2}) master.send(canopen::encodeRequest(n, writeOf(cia402::kModesOfOperation, 3, 1)));
  drives.step(ms(1));
  frames = drain(master);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(canopen::decodeResponse(frames[0], 1)->kind, SdoResponse::Kind::Downloaded);
  EXPECT_EQ(canopen::decodeResponse(frames[1], 2)->kind, SdoResponse::Kind::Downloaded);
  for (std::uint16_t cw : {cia402::kShutdown, cia402::kSwitchOn, cia402::kEnableOperation}) {
    master.send(canopen::encode(1, canopen::Rpdo1{cw, 1000}));
    master.send(canopen::encode(2, canopen::Rpdo1{cw, -1000}));
  }
  drives.step(ms(2));
  EXPECT_TRUE(drain(master).empty());
  master.send(canopen::syncFrame());
  drives.step(ms(50));
  frames = drain(master);
  ASSERT_EQ(frames.size(), 4u);
  const auto l1 = canopen::decodeTpdo1(frames[0], 1);
  const auto l2 = canopen::decodeTpdo2(frames[1], 1);
  const auto r1 = canopen::decodeTpdo1(frames[2], 2);
  const auto r2 = canopen::decodeTpdo2(frames[3], 2);
  ASSERT_TRUE(l1 && l2 && r1 && r2);
  EXPECT_EQ(cia402::stateOf(l1->statusword), State::OperationEnabled);
  EXPECT_EQ(cia402::stateOf(r1->statusword), State::OperationEnabled);
  EXPECT_GT(l1->velocityActual, 500);
  EXPECT_EQ(r1->velocityActual, -l1->velocityActual);
  EXPECT_GT(l2->positionActual, 0);
  EXPECT_NEAR(r2->positionActual, -l2->positionActual, 1) << "whole counts, floored";

  EXPECT_EQ(drives.step(ms(100)), ms(200));
  EXPECT_EQ(heartbeatsOf(drain(master), 1).size(), 1u);
  EXPECT_EQ(drives.counters().framesIn, 10u);
  EXPECT_EQ(drives.counters().framesOut, 10u);
  EXPECT_EQ(drives.counters().sendDropped, 0u);
  EXPECT_EQ(drives.counters().bufferOverflow, 0u);
}

// --- no allocation after construction ----------------------------------------------------------

TEST(EmulatedDrive, NothingAllocatesAfterConstruction) {
  can::VirtualBus bus;
  auto& master = bus.connect(1024);
  auto& drivesEnd = bus.connect(1024);
  DriveBus drives(drivesEnd);
  ASSERT_NE(drives.add(DriveParams{.node = 1}), nullptr);
  ASSERT_NE(drives.add(DriveParams{.node = 2}), nullptr);
  EmulatedDrive single(DriveParams{.node = 3});
  FrameBuffer out;
  CanFrame f;
  std::uint64_t received = 0;

  explorb::test::AllocationScope scope;
  drives.step(0);
  single.poll(0, out);
  master.send(canopen::nmtCommand(NmtCommand::Start, 0));
  for (canopen::NodeId n : {1, 2}) master.send(canopen::encodeRequest(n, writeOf(cia402::kModesOfOperation, 3, 1)));
  master.send(canopen::encodeRequest(1, readOf(0x2000)));
  for (rt::Nanos t = ms(1); t <= ms(1000); t += ms(10)) {
    const std::uint16_t cw = t < ms(30) ? cia402::kShutdown : t < ms(60) ? cia402::kSwitchOn : cia402::kEnableOperation;
    master.send(canopen::encode(1, canopen::Rpdo1{cw, 2000}));
    master.send(canopen::encode(2, canopen::Rpdo1{cw, -2000}));
    master.send(canopen::syncFrame());
    if (t == ms(501)) {
      drives.drive(1)->inject(Fault::Emergency);
      drives.drive(2)->inject(Fault::Garbage);
    }
    drives.step(t);
    while (master.receive(f, 0)) ++received;
    out.clear();
    single.onFrame(canopen::syncFrame(), t, out);
    single.inject(Fault::Garbage);
    single.poll(t, out);
  }
  master.send(canopen::encode(1, canopen::Rpdo1{cia402::kFaultReset, 0}));
  master.send(canopen::nmtCommand(NmtCommand::ResetNode, 0));
  drives.step(ms(1100));
  while (master.receive(f, 0)) ++received;
  const std::uint64_t allocations = scope.count();

  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(received, 400u);
  EXPECT_EQ(drives.counters().sendDropped, 0u);
}

}  // namespace
}  // namespace explorb::sim::drives
