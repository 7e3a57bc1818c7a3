// Fuzzes the CANopen frame decoders of drivers/can/protocol that the master runs on every received
// frame: heartbeat, EMCY, the three PDOs (with the CiA 402 state of a statusword) and the heartbeat
// consumer, over a sequence of frames (CanFrameInput.hpp). A decoded value must be one the frame
// can carry; anything else traps. Seeds: frames the project's own encoders make (SeedWriter.cpp).
#include <cstddef>
#include <cstdint>

#include "drivers/can/protocol/Cia301.hpp"
#include "drivers/can/protocol/Cia402.hpp"
#include "drivers/can/protocol/HeartbeatConsumer.hpp"
#include "drivers/can/protocol/Pdo.hpp"
#include "tests/fuzz/CanFrameInput.hpp"

using namespace explorb::can;
using namespace explorb::can::canopen;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const NodeId watched[] = {1, 2, 127};
  HeartbeatConsumer consumer(watched, 250'000'000);
  explorb::rt::Nanos now = 0;
  explorb::fuzz::forEachFrame(data, size, [&](const CanFrame& f) {
    now += 10'000'000;
    if (const auto hb = parseHeartbeat(f)) {
      if (!validNode(hb->node) || f.len != 1) __builtin_trap();
    }
    if (const auto e = parseEmergency(f)) {
      if (!validNode(e->node) || f.len != 8) __builtin_trap();
    }
    for (NodeId node : {NodeId{1}, NodeId{2}, NodeId{127}}) {
      if (const auto p = decodeTpdo1(f, node)) (void)cia402::toString(cia402::stateOf(p->statusword));
      if (const auto p = decodeTpdo2(f, node)) (void)p->positionActual;
      if (const auto p = decodeRpdo1(f, node)) (void)cia402::toString(cia402::stateOf(p->controlword));
    }
    for (std::uint32_t code : {kEmcy, kTpdo1, kTpdo2, kRpdo1, kSdoTx, kHeartbeat}) {
      if (const auto node = nodeOf(f, code); node && !validNode(*node)) __builtin_trap();
    }
    const bool taken = consumer.onFrame(f, now);
    if (taken && !consumer.health(static_cast<NodeId>(f.canId() - kHeartbeat))) __builtin_trap();
    (void)consumer.poll(now);
  });
  (void)consumer.allAlive();
  return 0;
}
