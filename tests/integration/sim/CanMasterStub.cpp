// can_master_stub: a CAN master that goes away, for explorb-sim run --can-udp's robot-loss check.
// Sends a SYNC every 10 ms over the cannelloni UDP link until the drives answer (a heartbeat; at
// most 60 s: the simulator loads its world first), then for SECONDS wall seconds more, then falls
// silent and exits 0 (2 when the drives never answered).
//   can_master_stub --local PORT --remote PORT --seconds S
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "drivers/can/protocol/Cia301.hpp"
#include "drivers/can/transport/UdpTransport.hpp"

int main(int argc, char** argv) {
  using namespace explorb;
  can::UdpConfig link{"127.0.0.1", 0, "127.0.0.1", 0};
  double seconds = 2;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--local") == 0)
      link.localPort = static_cast<std::uint16_t>(std::atoi(argv[i + 1]));
    else if (std::strcmp(argv[i], "--remote") == 0)
      link.remotePort = static_cast<std::uint16_t>(std::atoi(argv[i + 1]));
    else if (std::strcmp(argv[i], "--seconds") == 0)
      seconds = std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "can_master_stub: unknown option %s\n", argv[i]);
      return 2;
    }
  }
  auto opened = can::UdpTransport::open(link);
  if (auto* e = std::get_if<std::string>(&opened)) {
    std::fprintf(stderr, "can_master_stub: %s\n", e->c_str());
    return 2;
  }
  can::UdpTransport& bus = *std::get<0>(opened);
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto end = start + std::chrono::seconds(60);
  bool answered = false;
  std::size_t sent = 0;
  can::CanFrame answer;
  for (auto next = start; next < end; next += std::chrono::milliseconds(10)) {
    std::this_thread::sleep_until(next);
    sent += bus.send(can::canopen::syncFrame()) ? 1 : 0;
    while (bus.receive(answer, 0)) {
      if (!answered)
        end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
      answered = true;
    }
  }
  if (!answered) {
    std::fprintf(stderr, "can_master_stub: no frame from the drives within 60 s\n");
    return 2;
  }
  std::printf("can_master_stub: %zu SYNCs sent in %.1f s, now silent\n", sent,
              std::chrono::duration<double>(Clock::now() - start).count());
  std::fflush(stdout);
  return 0;
}
