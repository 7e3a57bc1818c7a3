#include "drivers/can/transport/UdpTransport.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "realtime/time/Clock.hpp"

namespace explorb::can {
namespace {

bool toAddress(const std::string& host, std::uint16_t port, sockaddr_in& out) {
  std::memset(&out, 0, sizeof out);
  out.sin_family = AF_INET;
  out.sin_port = htons(port);
  return inet_pton(AF_INET, host.c_str(), &out.sin_addr) == 1;
}

std::string where(const std::string& host, std::uint16_t port) { return host + ":" + std::to_string(port); }

}  // namespace

std::variant<std::unique_ptr<UdpTransport>, std::string> UdpTransport::open(const UdpConfig& c) {
  sockaddr_in local{}, remote{};
  if (!toAddress(c.localAddress, c.localPort, local))
    return "CAN over UDP: bad local address '" + c.localAddress + "' (expected IPv4 dotted quad)";
  if (!toAddress(c.remoteAddress, c.remotePort, remote))
    return "CAN over UDP: bad remote address '" + c.remoteAddress + "' (expected IPv4 dotted quad)";
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return std::string("CAN over UDP: socket: ") + std::strerror(errno);
  std::unique_ptr<UdpTransport> t(new UdpTransport(fd));
  // No SO_REUSEADDR: with it a second socket could bind the same port and take the drives' frames.
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    return "CAN over UDP: cannot bind " + where(c.localAddress, c.localPort) + ": " + std::strerror(errno);
  }
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&remote), sizeof remote) != 0) {
    return "CAN over UDP: cannot address the peer " + where(c.remoteAddress, c.remotePort) + ": " +
           std::strerror(errno);
  }
  return t;
}

UdpTransport::~UdpTransport() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpTransport::send(const CanFrame& frame) noexcept {
  std::array<std::uint8_t, cannelloni::kHeaderSize + cannelloni::kMaxFrameSize> buf;
  const std::size_t n = cannelloni::encode(std::span<const CanFrame>(&frame, 1), txSequence_, buf);
  if (n == 0) {
    counters_.bump(counters_.sendDropped);
    return false;
  }
  if (::send(fd_, buf.data(), n, MSG_DONTWAIT) != static_cast<ssize_t>(n)) {
    if (errno == ECONNREFUSED) counters_.state.store(BusState::Down, std::memory_order_relaxed);
    counters_.bump(counters_.sendDropped);
    return false;
  }
  ++txSequence_;
  counters_.bump(counters_.sent);
  return true;
}

bool UdpTransport::readDatagram(rt::Nanos timeout) noexcept {
  pollfd p{fd_, POLLIN, 0};
  const timespec ts{static_cast<time_t>(timeout / rt::kNanosPerSecond),
                    static_cast<long>(timeout % rt::kNanosPerSecond)};
  if (timeout > 0 && ::ppoll(&p, 1, &ts, nullptr) <= 0) return false;
  std::array<std::uint8_t, 2048> buf;
  const ssize_t n = ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT);
  if (n < 0) {
    if (errno == ECONNREFUSED) counters_.state.store(BusState::Down, std::memory_order_relaxed);
    return false;
  }
  pendingBegin_ = pendingEnd_ = 0;
  const auto r = cannelloni::decode(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)),
                                    [&](const CanFrame& f) {
                                      if (pendingEnd_ < pending_.size())
                                        pending_[pendingEnd_++] = f;
                                      else
                                        counters_.bump(counters_.lost);
                                    });
  if (r.malformed) counters_.bump(counters_.malformed);
  if (r.frames > 0 || !r.malformed) {
    if (rxSeen_ && r.sequence != rxExpected_)
      counters_.bump(counters_.lost, static_cast<std::uint8_t>(r.sequence - rxExpected_));
    rxSeen_ = true;
    rxExpected_ = static_cast<std::uint8_t>(r.sequence + 1);
    counters_.state.store(BusState::Active, std::memory_order_relaxed);  // the peer is there
  }
  return pendingEnd_ > 0;
}

bool UdpTransport::receive(CanFrame& out, rt::Nanos timeout) noexcept {
  const rt::Nanos deadline = timeout > 0 ? rt::monotonicNow() + timeout : 0;
  while (pendingBegin_ == pendingEnd_) {
    const rt::Nanos left = timeout > 0 ? deadline - rt::monotonicNow() : 0;
    const bool got = readDatagram(left > 0 ? left : 0);
    if (!got && (timeout <= 0 || left <= 0)) return false;
  }
  out = pending_[pendingBegin_++];
  counters_.bump(counters_.received);
  return true;
}

}  // namespace explorb::can
