// CANopen protocol pieces (no I/O, clock injected): the frames of NMT, SYNC and heartbeat, EMCY
// parsing, the drives' PDO mappings byte for byte with their length checks, the SYNC grid that
// skips instead of bursting, and the heartbeat consumer's loss and recovery.
#include <gtest/gtest.h>

#include "drivers/can/protocol/HeartbeatConsumer.hpp"
#include "drivers/can/protocol/Pdo.hpp"
#include "drivers/can/protocol/PeriodicFrame.hpp"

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

}  // namespace
}  // namespace explorb::can::canopen
