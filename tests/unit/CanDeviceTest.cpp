// The device layer: the master's CiA 402 drive logic (enable sequence, quick stop, fault reset
// edges and the retry limit) and the differential base (limits, ramps, wheel targets, odometry
// across counter wrap-around).
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/can/device/BaseController.hpp"
#include "drivers/can/device/Cia402Drive.hpp"
#include "drivers/can/device/DiffBase.hpp"

namespace explorb::can {
namespace {

using cia402::State;
constexpr rt::Nanos ms(std::int64_t v) { return v * rt::kNanosPerMilli; }

TEST(Cia402Drive, EnableSequenceFromSwitchOnDisabled) {
  Cia402Drive d;
  d.setGoal(Cia402Drive::Goal::Enabled);
  EXPECT_EQ(d.controlword(ms(0)), cia402::kDisableVoltage) << "nothing is known about the drive yet";
  const State seq[] = {State::SwitchOnDisabled, State::ReadyToSwitchOn, State::SwitchedOn, State::OperationEnabled};
  const std::uint16_t expected[] = {cia402::kShutdown, cia402::kSwitchOn, cia402::kEnableOperation,
                                    cia402::kEnableOperation};
  for (int i = 0; i < 4; ++i) {
    d.onStatusword(cia402::statuswordOf(seq[i]));
    EXPECT_EQ(d.controlword(ms(10 * i)), expected[i]) << cia402::toString(seq[i]);
  }
  EXPECT_TRUE(d.enabled());
  d.setGoal(Cia402Drive::Goal::QuickStop);
  EXPECT_EQ(d.controlword(ms(50)), cia402::kQuickStop);
  d.onStatusword(cia402::statuswordOf(State::QuickStopActive));
  EXPECT_EQ(d.controlword(ms(60)), cia402::kQuickStop) << "held while the goal is quick stop";
  d.setGoal(Cia402Drive::Goal::Enabled);
  EXPECT_EQ(d.controlword(ms(70)), cia402::kEnableOperation) << "re-enabled from quick stop";
  d.onStatusword(cia402::statuswordOf(State::OperationEnabled));
  d.setGoal(Cia402Drive::Goal::Disabled);
  EXPECT_EQ(d.controlword(ms(80)), cia402::kShutdown);
  d.forget();
  EXPECT_FALSE(d.enabled());
}

TEST(Cia402Drive, FaultResetEdgesPacedAndLimited) {
  Cia402Drive d({3, ms(500)});
  d.setGoal(Cia402Drive::Goal::Enabled);
  d.onStatusword(cia402::statuswordOf(State::Fault));
  int resets = 0;
  std::uint16_t prev = 0;
  for (rt::Nanos t = 0; t < ms(5000); t += ms(10)) {
    const std::uint16_t cw = d.controlword(t);
    if ((cw & cia402::kFaultReset) != 0) {
      EXPECT_EQ(prev & cia402::kFaultReset, 0) << "each reset is a rising edge";
      ++resets;
    }
    prev = cw;
  }
  EXPECT_EQ(resets, 3) << "the retry limit";
  EXPECT_TRUE(d.faultLatched());
  d.clearFaultLatch();
  EXPECT_EQ(d.controlword(ms(6000)), cia402::kFaultReset) << "a person cleared the latch";
  // A reset that works: the counter starts again.
  d.onStatusword(cia402::statuswordOf(State::OperationEnabled));
  EXPECT_EQ(d.faultResets(), 0);
}

TEST(DiffBase, LimitsRampsAndWheelTargets) {
  DiffBase b({});
  WheelTargets t = b.command(1.0, 0.0, 0.1);  // 0.7 m/s^2 for 0.1 s: 0.07 m/s
  EXPECT_NEAR(b.rampedV(), 0.07, 1e-12);
  EXPECT_EQ(t.left, t.right);
  EXPECT_NEAR(t.left, 0.07 / (M_PI * 0.070) * 4096, 0.5);
  for (int i = 0; i < 100; ++i) t = b.command(1.0, 0.0, 0.01);
  EXPECT_NEAR(b.rampedV(), 0.2, 1e-12) << "the 0.2 m/s limit";
  b.resetRamp();
  for (int i = 0; i < 200; ++i) t = b.command(0.0, 0.5, 0.01);
  EXPECT_EQ(t.left, -t.right) << "turning in place";
  EXPECT_NEAR(t.right, 0.5 * 0.115 / (M_PI * 0.070) * 4096, 0.5);
  t = b.command(std::nan(""), 0.0, 0.01);
  EXPECT_NEAR(b.rampedW(), 0.5 - 0.007, 1e-12) << "a NaN command means stop, ramped";
}

TEST(DiffBase, OdometryStraightTurnAndCounterWrap) {
  DiffBase b({});
  const double perMetre = b.metresToCounts(1.0);
  // Start just below the wrap: 1 m straight ahead in 100 steps crosses INT32_MAX.
  const std::int64_t start = INT32_MAX - static_cast<std::int64_t>(perMetre / 2);
  auto wrap = [](std::int64_t c) {
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(c)));
  };
  b.updateOdometry(wrap(start), wrap(-start), 0.01);
  for (int i = 1; i <= 100; ++i) {
    const auto c = static_cast<std::int64_t>(std::llround(perMetre * i / 100));
    b.updateOdometry(wrap(start + c), wrap(-start + c), 0.01);
  }
  EXPECT_NEAR(b.odometry().x, 1.0, 1e-3);
  EXPECT_NEAR(b.odometry().y, 0.0, 1e-9);
  EXPECT_NEAR(b.odometry().v, 1.0, 0.01);
  // A quarter turn in place: each wheel moves (pi/2) * 0.115 m, opposite ways.
  const auto arc = static_cast<std::int64_t>(std::llround(b.metresToCounts(M_PI / 2 * 0.115)));
  const std::int64_t l = start + static_cast<std::int64_t>(std::llround(perMetre)),
                     r = -start + static_cast<std::int64_t>(std::llround(perMetre));
  b.updateOdometry(wrap(l - arc), wrap(r + arc), 0.01);
  EXPECT_NEAR(b.odometry().yaw, M_PI / 2, 1e-3);
  EXPECT_NEAR(b.odometry().x, 1.0, 1e-3) << "no translation while turning in place";
}

// Both drives heard from (heartbeat, TPDO1 with `state`) at `now`.
void report(BaseController& c, State state, rt::Nanos now) {
  for (canopen::NodeId n : {1, 2}) {
    c.onFrame(canopen::heartbeatFrame(n, canopen::NmtState::Operational), now);
    c.onFrame(canopen::encode(n, canopen::Tpdo1{cia402::statuswordOf(state), 0}), now);
  }
}

TEST(BaseController, SpuriousEmergencyStopsThenResumes) {
  BaseController c;
  FrameBuffer out;
  report(c, State::OperationEnabled, ms(0));
  c.cycle(ms(0), {0.1, 0, ms(0)}, out);
  ASSERT_EQ(c.mode(), BaseMode::Running);
  // An EMCY from drive 1 while it keeps reporting operation enabled (a glitch, or a stray frame).
  CanFrame emcy;
  emcy.id = 0x081;
  emcy.len = 8;
  emcy.data = {0x10, 0x23, 0x01, 0, 0, 0, 0, 0};
  c.onFrame(emcy, ms(5));
  rt::Nanos resumedAt = -1;
  for (rt::Nanos t = ms(10); t <= ms(500); t += ms(10)) {
    report(c, State::OperationEnabled, t);
    out.clear();
    c.cycle(t, {0.1, 0, t}, out);
    if (t == ms(10)) {
      EXPECT_EQ(c.mode(), BaseMode::Stopping);
      EXPECT_EQ(c.lastTargets().left, 0);
      EXPECT_EQ(canopen::decodeRpdo1(out[1], 2)->controlword, cia402::kQuickStop) << "the other drive quick-stops";
    }
    if (resumedAt < 0 && c.mode() == BaseMode::Running) resumedAt = t;
  }
  EXPECT_GT(resumedAt, ms(200)) << "not before two heartbeat periods without another EMCY";
  EXPECT_LT(resumedAt, ms(300));
  EXPECT_EQ(c.counters().emergencies, 1u);
}

// SPEC section 8: a bus that goes error-passive, bus-off or down is a drive fault: both drives
// quick-stop at once, and the base moves again only after the bus has been good for busRecovery.
TEST(BaseController, ABusInTroubleQuickStopsUntilItHasBeenGoodForTheRecoveryTime) {
  for (const BusState bad : {BusState::ErrorPassive, BusState::BusOff, BusState::Down}) {
    SCOPED_TRACE(toString(bad));
    BaseController c;  // busRecovery 500 ms
    FrameBuffer out;
    report(c, State::OperationEnabled, ms(0));
    c.cycle(ms(0), {0.1, 0, ms(0)}, out);
    ASSERT_EQ(c.mode(), BaseMode::Running);
    rt::Nanos resumedAt = -1;
    for (rt::Nanos t = ms(10); t <= ms(1200); t += ms(10)) {
      report(c, State::OperationEnabled, t);
      out.clear();
      c.cycle(t, {0.1, 0, t}, out, t >= ms(100) && t < ms(200) ? bad : BusState::Active);
      if (t == ms(100)) {
        EXPECT_EQ(c.mode(), BaseMode::Stopping) << "in the cycle that saw the bus";
        EXPECT_EQ(c.lastTargets().left, 0);
        EXPECT_EQ(canopen::decodeRpdo1(out[0], 1)->controlword, cia402::kQuickStop);
        EXPECT_EQ(canopen::decodeRpdo1(out[1], 2)->controlword, cia402::kQuickStop);
      }
      if (t == ms(600)) {
        EXPECT_EQ(c.mode(), BaseMode::Stopping) << "good for 400 ms only";
      }
      if (resumedAt < 0 && t > ms(100) && c.mode() == BaseMode::Running) resumedAt = t;
    }
    EXPECT_GE(resumedAt, ms(700)) << "the bus good again at 200 ms, plus the 500 ms recovery";
    EXPECT_LE(resumedAt, ms(720));
    EXPECT_EQ(c.counters().busFaults, 1u);
  }
}

// A halt (the commander cannot see: SPEC section 8's stop within 200 ms) is zero in the next cycle,
// not down the acceleration ramp a zero command takes.
TEST(BaseController, AHaltIsZeroAtOnceAZeroCommandRampsDown) {
  for (const bool halt : {false, true}) {
    BaseController c;
    FrameBuffer out;
    for (rt::Nanos t = 0; t <= ms(1000); t += ms(10)) {
      report(c, State::OperationEnabled, t);
      out.clear();
      c.cycle(t, {0.2, 0, t}, out);
    }
    ASSERT_GT(c.lastTargets().left, 0);
    out.clear();
    c.cycle(ms(1010), {0, 0, ms(1010), halt}, out);
    if (halt) {
      EXPECT_EQ(c.lastTargets().left, 0) << "a halt: zero in this cycle";
      EXPECT_EQ(c.lastTargets().right, 0);
    } else {
      EXPECT_GT(c.lastTargets().left, 0) << "a zero command: down the ramp";
    }
  }
}

// A rebooted drive's set-up, one SDO transfer in flight at a time inside the control cycle: the
// answers it needs, a lost one sent again, a wrong one a failure naming the object.
TEST(DriveRestart, RunsTheSetUpStepByStepThenStartsTheDrive) {
  using canopen::SdoRequest;
  using canopen::SdoResponse;
  const auto answer = [](const CanFrame& request, std::uint32_t value) {
    std::optional<SdoResponse> abort;
    const auto r = canopen::decodeRequest(request, 2, abort);
    EXPECT_TRUE(r.has_value());
    const SdoResponse::Kind kind =
        r->kind == SdoRequest::Kind::Upload ? SdoResponse::Kind::Uploaded : SdoResponse::Kind::Downloaded;
    return canopen::encodeResponse(2, SdoResponse{kind, r->address, value, 4});
  };
  DriveRestart r(2, DriveSetupOptions{});
  FrameBuffer out;
  r.begin();
  rt::Nanos t = 0;
  const std::uint32_t values[] = {0x00020192, 0, 3, 0};  // device type, mode set, mode display, heartbeat set
  for (std::size_t step = 0; step < 4; ++step) {
    out.clear();
    ASSERT_EQ(r.cycle(t += ms(10), out), DriveRestart::Status::Working);
    ASSERT_EQ(out.size(), 1u) << "step " << step;
    if (step == 1) {  // this answer is lost: after the SDO timeout the request goes out again
      const CanFrame lost = out[0];
      for (int i = 0; i < 10; ++i) {  // the 100 ms SDO timeout
        out.clear();
        (void)r.cycle(t += ms(10), out);
        ASSERT_EQ(out.size(), 0u) << "waits for the answer";
      }
      out.clear();
      (void)r.cycle(t += ms(10), out);
      ASSERT_EQ(out.size(), 1u) << "sent again after the timeout";
      EXPECT_EQ(out[0], lost);
    }
    EXPECT_TRUE(r.onFrame(answer(out[0], values[step])));
  }
  out.clear();
  EXPECT_EQ(r.cycle(t += ms(10), out), DriveRestart::Status::Done) << "the last answer taken, the drive started";
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], canopen::nmtCommand(canopen::NmtCommand::Start, 2));

  // A drive that says it is not a CiA 402 device: failed, on object 0x1000.
  r.begin();
  out.clear();
  (void)r.cycle(t += ms(10), out);
  EXPECT_TRUE(r.onFrame(answer(out[0], 0x00000191)));
  out.clear();
  EXPECT_EQ(r.cycle(t += ms(10), out), DriveRestart::Status::Failed);
  EXPECT_EQ(r.failedObject(), 0x1000);
}

TEST(BaseController, StaleCommandsAndMalformedPdos) {
  BaseController c;
  FrameBuffer out;
  report(c, State::OperationEnabled, ms(0));
  c.cycle(ms(0), {0.1, 0, ms(0)}, out);
  EXPECT_GT(c.lastTargets().left, 0);
  report(c, State::OperationEnabled, ms(110));
  c.cycle(ms(110), {0.1, 0, ms(0)}, out);
  EXPECT_EQ(c.lastTargets().left, 0) << "110 ms old: the watchdog commands zero";
  EXPECT_EQ(c.counters().staleCommands, 1u);
  CanFrame shortTpdo = canopen::encode(1, canopen::Tpdo1{0x0637, 0});
  shortTpdo.len = 3;
  c.onFrame(shortTpdo, ms(120));
  EXPECT_EQ(c.counters().malformed, 1u);
}

}  // namespace
}  // namespace explorb::can
