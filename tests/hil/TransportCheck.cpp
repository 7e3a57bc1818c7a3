// hil_can_transport: the project's SocketCAN transport on a real vcan0 (inside the hil VM).
//   1. two transports on vcan0: frames one sends arrive at the other intact, in order, standard
//      and extended; a receive filter keeps out what it should;
//   2. with `ip link set down vcan0` run by the script between phases, sending fails and the
//      state becomes Down; after `ip link set up vcan0` frames flow again and it is Active.
//   hil_can_transport PHASE   (PHASE = up | down | again; the script toggles the link in between)
#include <cstdio>
#include <cstring>
#include <string>
#include <variant>

#include "drivers/can/transport/SocketCanTransport.hpp"

using namespace explorb;
using namespace explorb::can;

namespace {

int failures = 0;
void check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

std::unique_ptr<SocketCanTransport> open(const SocketCanConfig& c) {
  auto r = SocketCanTransport::open(c);
  if (auto* e = std::get_if<std::string>(&r)) {
    std::fprintf(stderr, "hil_can_transport: %s\n", e->c_str());
    std::exit(3);
  }
  return std::move(std::get<0>(r));
}

CanFrame frame(std::uint32_t id, std::uint8_t len, std::uint8_t seed) {
  CanFrame f;
  f.id = id;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(seed + i);
  return f;
}

void flowing(SocketCanTransport& tx, SocketCanTransport& rx, SocketCanTransport& filtered) {
  const CanFrame sent[] = {frame(0x080, 0, 0), frame(0x201, 6, 1), frame(0x181, 6, 7),
                           frame(0x1ABCDE0F | kEffFlag, 3, 9), frame(0x701, 1, 5)};
  for (const CanFrame& f : sent) {
    char what[48];
    std::snprintf(what, sizeof what, "send id 0x%X%s", f.canId(), f.extended() ? " (extended)" : "");
    check(tx.send(f), what);
  }
  int inOrder = 0;
  for (const CanFrame& f : sent) {
    CanFrame got;
    inOrder += rx.receive(got, 500 * rt::kNanosPerMilli) && got == f ? 1 : 0;
  }
  check(inOrder == 5, "all 5 frames received intact and in order (" + std::to_string(inOrder) + ")");
  CanFrame got;
  int heartbeats = 0, others = 0;
  while (filtered.receive(got, 100 * rt::kNanosPerMilli))
    (got.canId() >= 0x701 && got.canId() <= 0x77F ? heartbeats : others)++;
  check(heartbeats == 1 && others == 0, "the 0x700 filter passed only the heartbeat (" + std::to_string(heartbeats) +
                                            ", " + std::to_string(others) + " others)");
  check(tx.status().state == BusState::Active && rx.status().state == BusState::Active, "both transports active");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string phase = argc > 1 ? argv[1] : "up";
  auto tx = open({"vcan0", {}, false});
  auto rx = open({"vcan0", {}, false});
  auto filtered = open({"vcan0", {CanFilter{0x700, 0x780}}, false});  // heartbeats 0x700-0x77F
  if (phase == "up" || phase == "again") {
    flowing(*tx, *rx, *filtered);
  } else if (phase == "down") {
    check(tx->status().state == BusState::Down,
          std::string("a transport opened on a down link says ") + toString(tx->status().state));
    const bool sent = tx->send(frame(0x201, 6, 1));
    check(!sent && tx->status().sendDropped == 1, "sending on a down link fails and is counted");
    CanFrame got;
    check(!rx->receive(got, 100 * rt::kNanosPerMilli), "nothing is received on a down link");
  } else {
    std::fprintf(stderr, "hil_can_transport: phase must be up, down or again\n");
    return 2;
  }
  return failures == 0 ? 0 : 1;
}
