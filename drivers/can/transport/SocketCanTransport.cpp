#include "drivers/can/transport/SocketCanTransport.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "realtime/time/Clock.hpp"

namespace explorb::can {

static_assert(kEffFlag == CAN_EFF_FLAG && kRtrFlag == CAN_RTR_FLAG && kErrFlag == CAN_ERR_FLAG,
              "CanFrame's flag bits are Linux's");

std::variant<std::unique_ptr<SocketCanTransport>, std::string> SocketCanTransport::open(const SocketCanConfig& c) {
  if (c.interface.empty() || c.interface.size() >= IFNAMSIZ)
    return "SocketCAN: bad interface name '" + c.interface + "'";
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int e = errno;
    std::string why = std::string("SocketCAN: socket(PF_CAN, SOCK_RAW, CAN_RAW): ") + std::strerror(e);
    if (e == EAFNOSUPPORT) {
      why += " (this kernel has no SocketCAN: use the UDP transport, or the hil tests' VM, toolchain/vcan-vm.sh)";
    }
    return why;
  }
  std::unique_ptr<SocketCanTransport> t(new SocketCanTransport(fd));
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, c.interface.c_str(), c.interface.size() + 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) != 0) {
    return "SocketCAN: no interface '" + c.interface + "' (" + std::strerror(errno) +
           "; for a virtual one: ip link add dev " + c.interface + " type vcan && ip link set up " + c.interface + ")";
  }
  const can_err_mask_t errors = CAN_ERR_MASK;  // every error class: the state machine below decodes them
  (void)::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors);
  const int own = c.receiveOwn ? 1 : 0;
  (void)::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own);
  if (!c.filters.empty()) {
    std::vector<can_filter> f;
    for (const CanFilter& x : c.filters) f.push_back({x.id, x.mask});
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, f.data(),
                     static_cast<socklen_t>(f.size() * sizeof(can_filter))) != 0) {
      return std::string("SocketCAN: receive filters refused: ") + std::strerror(errno);
    }
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    return "SocketCAN: cannot bind to " + c.interface + ": " + std::strerror(errno);
  }
  if (::ioctl(fd, SIOCGIFFLAGS, &ifr) == 0 && (ifr.ifr_flags & IFF_UP) == 0) t->counters_.state.store(BusState::Down);
  return t;
}

SocketCanTransport::~SocketCanTransport() {
  if (fd_ >= 0) ::close(fd_);
}

bool SocketCanTransport::send(const CanFrame& frame) noexcept {
  if (frame.len > kMaxDataLength || frame.error()) {
    counters_.bump(counters_.sendDropped);
    return false;
  }
  can_frame f{};
  f.can_id = frame.id;
  f.len = frame.len;
  std::memcpy(f.data, frame.data.data(), frame.len);
  if (::send(fd_, &f, sizeof f, MSG_DONTWAIT) != static_cast<ssize_t>(sizeof f)) {
    if (errno == ENETDOWN || errno == ENODEV) counters_.state.store(BusState::Down, std::memory_order_relaxed);
    counters_.bump(counters_.sendDropped);  // ENOBUFS/EAGAIN: the interface queue is full
    return false;
  }
  counters_.bump(counters_.sent);
  return true;
}

void SocketCanTransport::onErrorFrame(const CanFrame& f) noexcept {
  counters_.bump(counters_.errorFrames);
  const std::uint32_t cls = f.id & CAN_ERR_MASK;
  BusState s = counters_.state.load(std::memory_order_relaxed);
  if ((cls & CAN_ERR_BUSOFF) != 0) s = BusState::BusOff;
  if ((cls & CAN_ERR_CRTL) != 0 && f.len > 1) {
    const std::uint8_t ctrl = f.data[1];
    if ((ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0)
      s = BusState::ErrorPassive;
    else if ((ctrl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0)
      s = BusState::ErrorWarning;
    else if (ctrl == CAN_ERR_CRTL_ACTIVE)
      s = BusState::Active;
  }
  if ((cls & CAN_ERR_RESTARTED) != 0) s = BusState::Active;
  counters_.state.store(s, std::memory_order_relaxed);
}

bool SocketCanTransport::receive(CanFrame& out, rt::Nanos timeout) noexcept {
  const rt::Nanos deadline = timeout > 0 ? rt::monotonicNow() + timeout : 0;
  for (;;) {
    can_frame f{};
    const ssize_t n = ::recv(fd_, &f, sizeof f, MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(sizeof f)) {
      CanFrame frame;
      frame.id = f.can_id;
      frame.len = f.len;
      if (f.len > kMaxDataLength) {
        counters_.bump(counters_.malformed);
        continue;
      }
      std::memcpy(frame.data.data(), f.data, f.len);
      if (frame.error()) {
        onErrorFrame(frame);
        continue;
      }
      if (counters_.state.load(std::memory_order_relaxed) == BusState::Down) counters_.state.store(BusState::Active);
      out = frame;
      counters_.bump(counters_.received);
      return true;
    }
    if (n >= 0) {
      counters_.bump(counters_.malformed);  // a CAN FD or short frame on a classic socket
      continue;
    }
    if (errno == ENETDOWN || errno == ENODEV) counters_.state.store(BusState::Down, std::memory_order_relaxed);
    const rt::Nanos left = timeout > 0 ? deadline - rt::monotonicNow() : 0;
    if (left <= 0) return false;
    pollfd p{fd_, POLLIN, 0};
    const timespec ts{static_cast<time_t>(left / rt::kNanosPerSecond), static_cast<long>(left % rt::kNanosPerSecond)};
    if (::ppoll(&p, 1, &ts, nullptr) <= 0) return false;
    if ((p.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
      counters_.state.store(BusState::Down, std::memory_order_relaxed);
      return false;
    }
  }
}

}  // namespace explorb::can
