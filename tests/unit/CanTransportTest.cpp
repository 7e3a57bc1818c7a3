// drivers/can transports: the cannelloni wire format byte for byte and its malformed cases; the
// virtual bus's delivery, drops and bus states without allocation; CAN over UDP between two real
// sockets on loopback (both directions, malformed datagrams, sequence gaps, an absent peer); and
// SocketCAN's refusal on a kernel without AF_CAN (the real SocketCAN path runs in the hil VM).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <vector>

#include "drivers/can/transport/Cannelloni.hpp"
#include "drivers/can/transport/SocketCanTransport.hpp"
#include "drivers/can/transport/UdpTransport.hpp"
#include "drivers/can/transport/VirtualBus.hpp"
#include "realtime/time/Clock.hpp"
#include "tests/support/AllocCounter.hpp"

namespace explorb::can {
namespace {

CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  for (std::uint8_t b : bytes) f.data[f.len++] = b;
  return f;
}

std::vector<CanFrame> decodeAll(const std::vector<std::uint8_t>& bytes, cannelloni::DecodeResult* result = nullptr) {
  std::vector<CanFrame> out;
  const auto r = cannelloni::decode(bytes, [&](const CanFrame& f) { out.push_back(f); });
  if (result != nullptr) *result = r;
  return out;
}

TEST(Cannelloni, EncodesTheWireFormatByteForByte) {
  const CanFrame frames[] = {frame(0x181, {0x27, 0x00, 0x10, 0x27, 0x00, 0x00}), frame(0x12345678 | kEffFlag, {})};
  std::array<std::uint8_t, 64> buf{};
  const std::size_t n = cannelloni::encode(frames, 7, buf);
  const std::vector<std::uint8_t> expected = {2,    0,    7,    0x00, 0x02,  // version, DATA, sequence, count
                                              0x00, 0x00, 0x01, 0x81, 6,    0x27,
                                              0x00, 0x10, 0x27, 0x00, 0x00,  // id big-endian, len, data
                                              0x92, 0x34, 0x56, 0x78, 0};    // EFF flag kept in the id
  ASSERT_EQ(n, expected.size());
  EXPECT_EQ(std::vector<std::uint8_t>(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)), expected);
  cannelloni::DecodeResult r;
  const auto back = decodeAll(expected, &r);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0], frames[0]);
  EXPECT_EQ(back[1], frames[1]);
  EXPECT_TRUE(back[1].extended());
  EXPECT_EQ(back[1].canId(), 0x12345678u);
  EXPECT_EQ(r.sequence, 7);
  EXPECT_FALSE(r.malformed);
}

TEST(Cannelloni, RefusesWhatItCannotEncode) {
  std::array<std::uint8_t, 8> small{};
  const CanFrame f = frame(0x200, {1, 2, 3, 4});
  EXPECT_EQ(cannelloni::encode(std::span<const CanFrame>(&f, 1), 0, small), 0u) << "5 + 9 bytes do not fit in 8";
  CanFrame tooLong = f;
  tooLong.len = 9;
  std::array<std::uint8_t, 64> buf{};
  EXPECT_EQ(cannelloni::encode(std::span<const CanFrame>(&tooLong, 1), 0, buf), 0u);
  EXPECT_EQ(cannelloni::encode({}, 0, buf), 0u);
}

TEST(Cannelloni, MalformedDatagramsAreDroppedAndMarked) {
  cannelloni::DecodeResult r;
  EXPECT_TRUE(decodeAll({3, 0, 0, 0, 1, 0, 0, 1, 0x81, 0}, &r).empty());
  EXPECT_TRUE(r.malformed) << "version 3";
  EXPECT_TRUE(decodeAll({2, 1, 0, 0, 1, 0, 0, 1, 0x81, 0}, &r).empty());
  EXPECT_TRUE(r.malformed) << "op code ACK";
  EXPECT_TRUE(decodeAll({2, 0, 0, 0, 0}, &r).empty());
  EXPECT_TRUE(r.malformed) << "zero frames";
  EXPECT_TRUE(decodeAll({2, 0}, &r).empty());
  EXPECT_TRUE(r.malformed) << "short header";
  // Two frames announced, the second truncated: the first is delivered, the datagram marked.
  const auto partial = decodeAll({2, 0, 0, 0, 2, 0, 0, 1, 0x81, 1, 0xAA, 0, 0, 1, 0x82, 4, 1, 2}, &r);
  ASSERT_EQ(partial.size(), 1u);
  EXPECT_EQ(partial[0].data[0], 0xAA);
  EXPECT_TRUE(r.malformed);
  EXPECT_TRUE(decodeAll({2, 0, 0, 0, 1, 0, 0, 1, 0x81, 9, 1, 2, 3, 4, 5, 6, 7, 8, 9}, &r).empty());
  EXPECT_TRUE(r.malformed) << "len 9 on a classic frame";
  // A CAN FD frame (len | 0x80, a flags byte) is well-formed but not for this classic-CAN system.
  const auto fd = decodeAll({2, 0, 0, 0, 2, 0, 0, 1, 0x81, 0x82, 0x01, 5, 6, 0, 0, 2, 0, 1, 9}, &r);
  ASSERT_EQ(fd.size(), 1u);
  EXPECT_EQ(fd[0].id, 0x200u);
  EXPECT_EQ(r.skipped, 1u);
  EXPECT_FALSE(r.malformed);
}

TEST(VirtualBus, DeliversToEveryOtherEndpointInOrderWithoutAllocating) {
  VirtualBus bus;
  auto& a = bus.connect();
  auto& b = bus.connect();
  auto& c = bus.connect(4);
  CanFrame got;
  {
    const test::AllocationScope scope;
    for (std::uint8_t i = 0; i < 6; ++i) ASSERT_TRUE(a.send(frame(0x100 + i, {i})));
    for (std::uint8_t i = 0; i < 6; ++i) {
      ASSERT_TRUE(b.receive(got, 0));
      EXPECT_EQ(got.id, 0x100u + i);
    }
    EXPECT_FALSE(b.receive(got, 0));
    EXPECT_FALSE(a.receive(got, 0)) << "a sender does not hear itself";
    EXPECT_EQ(scope.count(), 0u);
  }
  EXPECT_EQ(c.status().lost, 2u) << "c's queue holds 4 of the 6";
  EXPECT_EQ(a.status().sent, 6u);
  EXPECT_EQ(b.status().received, 6u);
  a.setState(BusState::BusOff);
  EXPECT_FALSE(a.send(frame(0x1, {})));
  EXPECT_EQ(a.status().sendDropped, 1u);
}

TEST(VirtualBus, ReceiveWaitsAtMostItsTimeout) {
  VirtualBus bus;
  auto& a = bus.connect();
  CanFrame got;
  const rt::Nanos t0 = rt::monotonicNow();
  EXPECT_FALSE(a.receive(got, 20 * rt::kNanosPerMilli));
  const rt::Nanos waited = rt::monotonicNow() - t0;
  EXPECT_GE(waited, 20 * rt::kNanosPerMilli);
  EXPECT_LT(waited, 2 * rt::kNanosPerSecond) << "a generous bound: the VMs here stall";
}

// Eight ports of this process (30000..61999): no two test processes running at once share one.
std::uint16_t basePort() { return static_cast<std::uint16_t>(30000 + (::getpid() % 4000) * 8); }

std::unique_ptr<UdpTransport> openUdp(std::uint16_t local, std::uint16_t remote) {
  auto r = UdpTransport::open({"127.0.0.1", local, "127.0.0.1", remote});
  if (auto* e = std::get_if<std::string>(&r)) ADD_FAILURE() << *e;
  return std::holds_alternative<std::string>(r) ? nullptr : std::move(std::get<0>(r));
}

TEST(UdpTransport, FramesBothWaysBetweenTwoSockets) {
  const std::uint16_t p = basePort();
  auto a = openUdp(p, p + 1);
  auto b = openUdp(p + 1, p);
  ASSERT_TRUE(a && b);
  CanFrame got;
  {
    const test::AllocationScope scope;
    ASSERT_TRUE(a->send(frame(0x601, {0x40, 0x00, 0x10, 0x00})));
    ASSERT_TRUE(b->receive(got, rt::kNanosPerSecond));
    EXPECT_EQ(got, frame(0x601, {0x40, 0x00, 0x10, 0x00}));
    ASSERT_TRUE(b->send(frame(0x581, {0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00})));
    ASSERT_TRUE(a->receive(got, rt::kNanosPerSecond));
    EXPECT_EQ(got.id, 0x581u);
    EXPECT_EQ(got.len, 8);
    EXPECT_EQ(scope.count(), 0u) << "send and receive allocate nothing";
  }
  EXPECT_FALSE(a->receive(got, 0));
  EXPECT_EQ(a->status().state, BusState::Active);
  EXPECT_EQ(b->status().lost, 0u);
}

TEST(UdpTransport, MalformedDatagramsAndSequenceGapsAreCounted) {
  const std::uint16_t p = basePort() + 2;
  auto a = openUdp(p, p + 1);
  ASSERT_TRUE(a);
  // A raw socket on the peer's port plays a misbehaving bridge.
  const int raw = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in self{}, peer{};
  self.sin_family = peer.sin_family = AF_INET;
  self.sin_addr.s_addr = peer.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  self.sin_port = htons(p + 1);
  peer.sin_port = htons(p);
  ASSERT_EQ(::bind(raw, reinterpret_cast<sockaddr*>(&self), sizeof self), 0);
  auto sendRaw = [&](std::vector<std::uint8_t> d) {
    ASSERT_EQ(::sendto(raw, d.data(), d.size(), 0, reinterpret_cast<sockaddr*>(&peer), sizeof peer),
              static_cast<ssize_t>(d.size()));
  };
  sendRaw({9, 9, 9});                                             // garbage
  sendRaw({2, 0, 10, 0, 1, 0, 0, 1, 0x81, 1, 0x55});              // sequence 10
  sendRaw({2, 0, 13, 0, 2, 0, 0, 1, 0x82, 0, 0, 0, 1, 0x83, 0});  // 13: two datagrams lost, two frames
  CanFrame got;
  std::vector<std::uint32_t> ids;
  while (a->receive(got, 200 * rt::kNanosPerMilli)) ids.push_back(got.id);
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{0x181, 0x182, 0x183}));
  EXPECT_EQ(a->status().malformed, 1u);
  EXPECT_EQ(a->status().lost, 2u);
  ::close(raw);
}

// SPEC section 8, network exposure: the drives' port is this transport's alone. A second socket
// on it (SO_REUSEADDR included, as the transport itself once set) would take the drives' frames.
TEST(UdpTransport, ItsPortIsNotShared) {
  const std::uint16_t p = basePort() + 6;
  auto a = openUdp(p, p + 1);
  ASSERT_TRUE(a);
  auto again = UdpTransport::open({"127.0.0.1", p, "127.0.0.1", static_cast<std::uint16_t>(p + 1)});
  ASSERT_TRUE(std::holds_alternative<std::string>(again)) << "a second transport bound the same port";
  EXPECT_EQ(std::get<std::string>(again),
            "CAN over UDP: cannot bind 127.0.0.1:" + std::to_string(p) + ": Address already in use");
  const int raw = ::socket(AF_INET, SOCK_DGRAM, 0);
  const int one = 1;
  ASSERT_EQ(::setsockopt(raw, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one), 0);
  sockaddr_in any{};
  any.sin_family = AF_INET;
  any.sin_addr.s_addr = htonl(INADDR_ANY);
  any.sin_port = htons(p);
  EXPECT_NE(::bind(raw, reinterpret_cast<sockaddr*>(&any), sizeof any), 0) << "0.0.0.0 with SO_REUSEADDR";
  ::close(raw);
}

TEST(UdpTransport, AnAbsentPeerShowsAsDown) {
  const std::uint16_t p = basePort() + 4;  // nothing listens on p + 5... unless another test run does
  auto a = openUdp(p, p + 5);
  ASSERT_TRUE(a);
  CanFrame got;
  (void)a->send(frame(0x80, {}));
  (void)a->receive(got, 100 * rt::kNanosPerMilli);  // the ICMP port-unreachable arrives as ECONNREFUSED
  (void)a->send(frame(0x80, {}));
  EXPECT_EQ(a->status().state, BusState::Down);
}

TEST(SocketCan, ExplainsAKernelWithoutSocketCan) {
  const int probe = ::socket(PF_CAN, SOCK_RAW, 1 /* CAN_RAW */);
  if (probe >= 0) {
    ::close(probe);
    GTEST_SKIP() << "this kernel has SocketCAN: the hil tests cover it";
  }
  auto r = SocketCanTransport::open({"vcan0", {}, false});
  ASSERT_TRUE(std::holds_alternative<std::string>(r));
  EXPECT_NE(std::get<std::string>(r).find("this kernel has no SocketCAN: use the UDP transport"), std::string::npos)
      << std::get<std::string>(r);
}

}  // namespace
}  // namespace explorb::can
