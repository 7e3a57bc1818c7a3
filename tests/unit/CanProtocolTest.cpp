// CANopen protocol pieces (no I/O, clock injected): the frames of NMT, SYNC and heartbeat, EMCY
// parsing, the drives' PDO mappings byte for byte with their length checks, the SYNC grid that
// skips instead of bursting, and the heartbeat consumer's loss and recovery.
#include <gtest/gtest.h>

#include "drivers/can/protocol/Cia402.hpp"
#include "drivers/can/protocol/HeartbeatConsumer.hpp"
#include "drivers/can/protocol/Pdo.hpp"
#include "drivers/can/protocol/PeriodicFrame.hpp"
#include "drivers/can/protocol/SdoClient.hpp"

namespace explorb::can::canopen {
namespace {

constexpr rt::Nanos ms(std::int64_t v) { return v * rt::kNanosPerMilli; }

TEST(Cia301, NmtSyncHeartbeatFrames) {
  const CanFrame start = nmtCommand(NmtCommand::Start, 2);
  EXPECT_EQ(start.id, 0x000u);
  EXPECT_EQ(start.len, 2);
  EXPECT_EQ(start.data[0], 0x01);
  EXPECT_EQ(start.data[1], 2);
  EXPECT_EQ(syncFrame().id, 0x080u);
  EXPECT_EQ(syncFrame().len, 0);
  const CanFrame hb = heartbeatFrame(1, NmtState::Operational);
  EXPECT_EQ(hb.id, 0x701u);
  const auto parsed = parseHeartbeat(hb);
  ASSERT_TRUE(parsed);
  EXPECT_EQ(parsed->node, 1);
  EXPECT_EQ(parsed->state, NmtState::Operational);
  CanFrame bad = hb;
  bad.data[0] = 0x33;
  EXPECT_FALSE(parseHeartbeat(bad)) << "not a heartbeat state";
  bad = hb;
  bad.len = 2;
  EXPECT_FALSE(parseHeartbeat(bad)) << "wrong length";
  bad.id = 0x700;
  bad.len = 1;
  EXPECT_FALSE(parseHeartbeat(bad)) << "node 0";
}

TEST(Cia301, EmergencyIsNotSync) {
  CanFrame e;
  e.id = 0x082;
  e.len = 8;
  e.data = {0x10, 0x23, 0x01, 1, 2, 3, 4, 5};
  const auto emcy = parseEmergency(e);
  ASSERT_TRUE(emcy);
  EXPECT_EQ(emcy->node, 2);
  EXPECT_EQ(emcy->errorCode, 0x2310) << "little-endian: 0x2310 = continuous over-current";
  EXPECT_EQ(emcy->errorRegister, 0x01);
  EXPECT_FALSE(parseEmergency(syncFrame()));
}

TEST(Pdo, MappingsByteForByteAndLengthChecked) {
  const CanFrame r = encode(1, Rpdo1{0x000F, -1000});
  EXPECT_EQ(r.id, 0x201u);
  ASSERT_EQ(r.len, 6);
  const std::array<std::uint8_t, 6> bytes = {0x0F, 0x00, 0x18, 0xFC, 0xFF, 0xFF};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(r.data[i], bytes[i]) << i;
  const auto back = decodeRpdo1(r, 1);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->targetVelocity, -1000);
  EXPECT_FALSE(decodeRpdo1(r, 2)) << "another node's";

  const auto t1 = decodeTpdo1(encode(2, Tpdo1{0x0637, 123456}), 2);
  ASSERT_TRUE(t1);
  EXPECT_EQ(t1->statusword, 0x0637);
  EXPECT_EQ(t1->velocityActual, 123456);
  CanFrame shortTpdo = encode(2, Tpdo1{0x0637, 1});
  shortTpdo.len = 5;
  EXPECT_FALSE(decodeTpdo1(shortTpdo, 2)) << "a short PDO is malformed, not data";

  const auto t2 = decodeTpdo2(encode(1, Tpdo2{INT32_MIN}), 1);
  ASSERT_TRUE(t2);
  EXPECT_EQ(t2->positionActual, INT32_MIN);
  EXPECT_EQ(encode(1, Tpdo2{}).id, 0x281u);
}

TEST(SyncProducer, FixedGridAndSkipsWhenLate) {
  PeriodicFrame sync(syncFrame(), ms(10), ms(0));
  EXPECT_TRUE(sync.poll(ms(0)));
  EXPECT_FALSE(sync.poll(ms(5)));
  EXPECT_EQ(sync.nextDue(), ms(10));
  EXPECT_TRUE(sync.poll(ms(12)));
  EXPECT_EQ(sync.nextDue(), ms(20)) << "the grid, not 12 + 10";
  EXPECT_TRUE(sync.poll(ms(55)));  // 20, 30, 40, 50 were due: one frame, three skipped
  EXPECT_FALSE(sync.poll(ms(55)));
  EXPECT_EQ(sync.skipped(), 3u);
  EXPECT_EQ(sync.nextDue(), ms(60));
  EXPECT_EQ(sync.sent(), 3u);
}

TEST(HeartbeatConsumer, LossAfterTheTimeoutAndRecovery) {
  const NodeId nodes[] = {1, 2};
  HeartbeatConsumer hb(nodes, ms(250));
  EXPECT_FALSE(hb.allAlive()) << "nothing heard yet";
  EXPECT_TRUE(hb.onFrame(heartbeatFrame(1, NmtState::BootUp), ms(0)));
  EXPECT_TRUE(hb.onFrame(heartbeatFrame(2, NmtState::Operational), ms(0)));
  EXPECT_FALSE(hb.onFrame(heartbeatFrame(3, NmtState::Operational), ms(0))) << "not watched";
  EXPECT_TRUE(hb.allAlive());
  EXPECT_EQ(hb.poll(ms(100)), ms(250) + 1);
  EXPECT_TRUE(hb.onFrame(heartbeatFrame(1, NmtState::Operational), ms(100)));
  EXPECT_EQ(hb.poll(ms(250)), ms(250) + 1) << "node 2 is at its limit";
  (void)hb.poll(ms(251));
  EXPECT_FALSE(hb.health(2)->alive);
  EXPECT_TRUE(hb.health(1)->alive);
  EXPECT_EQ(hb.health(2)->losses, 1u);
  EXPECT_EQ(hb.health(1)->bootUps, 1u);
  EXPECT_FALSE(hb.allAlive());
  EXPECT_TRUE(hb.onFrame(heartbeatFrame(2, NmtState::Operational), ms(300)));
  EXPECT_TRUE(hb.allAlive()) << "back";
  EXPECT_FALSE(hb.health(9));
}

TEST(Sdo, ExpeditedFramesByteForByte) {
  // Write 0x6060:00 = 3 (one byte) to node 1: 2F 60 60 00 03 00 00 00 on 0x601.
  const CanFrame w = encodeRequest(1, {SdoRequest::Kind::Download, {0x6060, 0}, 3, 1});
  EXPECT_EQ(w.id, 0x601u);
  EXPECT_EQ(w.data, (std::array<std::uint8_t, 8>{0x2F, 0x60, 0x60, 0x00, 0x03, 0, 0, 0}));
  // Read 0x1000:00: 40 00 10 00 ...
  const CanFrame r = encodeRequest(2, {SdoRequest::Kind::Upload, {0x1000, 0}, 0, 4});
  EXPECT_EQ(r.id, 0x602u);
  EXPECT_EQ(r.data[0], 0x40);
  // The server side decodes both, and answers: 4-byte upload 43 00 10 00 92 01 02 00.
  std::optional<SdoResponse> abort;
  const auto req = decodeRequest(w, 1, abort);
  ASSERT_TRUE(req);
  EXPECT_EQ(req->size, 1);
  EXPECT_EQ(req->value, 3u);
  EXPECT_FALSE(abort);
  const CanFrame up = encodeResponse(2, {SdoResponse::Kind::Uploaded, {0x1000, 0}, 0x00020192, 4});
  EXPECT_EQ(up.id, 0x582u);
  EXPECT_EQ(up.data, (std::array<std::uint8_t, 8>{0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00}));
  const auto resp = decodeResponse(up, 2);
  ASSERT_TRUE(resp);
  EXPECT_EQ(resp->value, 0x00020192u);
  // A segmented download request is answered with an abort, not served.
  CanFrame seg = w;
  seg.data[0] = 0x21;
  EXPECT_FALSE(decodeRequest(seg, 1, abort));
  ASSERT_TRUE(abort);
  EXPECT_EQ(abort->value, static_cast<std::uint32_t>(SdoAbort::UnknownCommand));
  // An abort frame: 80 idx sub code.
  const CanFrame ab =
      encodeResponse(1, {SdoResponse::Kind::Aborted, {0x6060, 0}, static_cast<std::uint32_t>(SdoAbort::ValueRange), 4});
  EXPECT_EQ(ab.data[0], 0x80);
  EXPECT_EQ(getU32(&ab.data[4]), 0x06090030u);
  EXPECT_STREQ(describe(SdoAbort::ValueRange), "invalid value for parameter");
}

TEST(SdoClient, DoneAbortedTimedOutAndStrayAnswers) {
  SdoClient c(1, ms(100));
  const auto f = c.start({SdoRequest::Kind::Upload, {0x1000, 0}, 0, 4}, ms(0));
  ASSERT_TRUE(f);
  EXPECT_FALSE(c.start({}, ms(1))) << "one transfer at a time";
  EXPECT_FALSE(c.onFrame(encodeResponse(1, {SdoResponse::Kind::Uploaded, {0x1017, 0}, 100, 2}))) << "another object";
  EXPECT_FALSE(c.onFrame(encodeResponse(2, {SdoResponse::Kind::Uploaded, {0x1000, 0}, 1, 4}))) << "another node";
  EXPECT_TRUE(c.onFrame(encodeResponse(1, {SdoResponse::Kind::Uploaded, {0x1000, 0}, 0x00020192, 4})));
  EXPECT_EQ(c.status(), SdoClient::Status::Done);
  EXPECT_EQ(c.response().value, 0x00020192u);

  ASSERT_TRUE(c.start({SdoRequest::Kind::Download, {0x6060, 0}, 9, 1}, ms(200)));
  EXPECT_TRUE(c.onFrame(encodeResponse(
      1, {SdoResponse::Kind::Aborted, {0x6060, 0}, static_cast<std::uint32_t>(SdoAbort::ValueRange), 4})));
  EXPECT_EQ(c.status(), SdoClient::Status::Aborted);

  ASSERT_TRUE(c.start({SdoRequest::Kind::Download, {0x1017, 0}, 100, 2}, ms(400)));
  c.poll(ms(500));
  EXPECT_EQ(c.status(), SdoClient::Status::Pending) << "at the deadline, not past it";
  c.poll(ms(501));
  EXPECT_EQ(c.status(), SdoClient::Status::TimedOut);
  EXPECT_EQ(c.response().value, static_cast<std::uint32_t>(SdoAbort::Timeout));
}

TEST(Cia402, StatuswordsAndStates) {
  using cia402::State;
  for (State s : {State::NotReadyToSwitchOn, State::SwitchOnDisabled, State::ReadyToSwitchOn, State::SwitchedOn,
                  State::OperationEnabled, State::QuickStopActive, State::FaultReactionActive, State::Fault}) {
    EXPECT_EQ(cia402::stateOf(cia402::statuswordOf(s)), s) << cia402::toString(s);
    EXPECT_EQ(cia402::stateOf(cia402::statuswordOf(s) | cia402::kRemote | cia402::kWarning), s) << "extra bits ignored";
  }
  EXPECT_EQ(cia402::stateOf(0x0637), State::OperationEnabled) << "a typical drive's statusword";
  EXPECT_EQ(cia402::stateOf(0x0218), State::Fault);
}

}  // namespace
}  // namespace explorb::can::canopen
