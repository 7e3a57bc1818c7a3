// hil_can_smoke: the smallest proof that real SocketCAN works on an interface (default vcan0).
// Opens a raw CAN socket, enables error frames, local loopback and receive-own-messages, sends
// a standard and an extended frame, and checks that both come back byte for byte, flagged as
// our own (MSG_CONFIRM). Runs inside the vcan VM (toolchain/vcan-vm.sh, tests/hil/smoke.sh).
//
//   hil_can_smoke [INTERFACE]
//
// Exit: 0 both frames came back intact; 1 something went wrong on the way; 2 usage error;
// 3 this machine cannot run the test (kernel without AF_CAN, as on the development hosts, or no
// such interface).
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <string>
#include <string_view>

namespace {

constexpr int kExitPass = 0;
constexpr int kExitFail = 1;
constexpr int kExitUsage = 2;
constexpr int kExitCannotRun = 3;
constexpr int kReceiveTimeoutMs = 2000;

class Socket {
 public:
  explicit Socket(int fd) : fd_(fd) {}
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  ~Socket() {
    if (fd_ >= 0) ::close(fd_);
  }
  [[nodiscard]] int fd() const { return fd_; }

 private:
  int fd_;
};

int failErrno(const char* what) {
  std::fprintf(stderr, "hil_can_smoke: %s: %s\n", what, std::strerror(errno));
  return kExitFail;
}

template <typename T>
bool setOption(const Socket& s, int option, const T& value, const char* name) {
  if (::setsockopt(s.fd(), SOL_CAN_RAW, option, &value, sizeof value) == 0) return true;
  failErrno(name);
  return false;
}

// "123#DEADBEEF" / "1ABCDE0F#A1B2C3", like cansend writes it.
std::string describe(const can_frame& f) {
  std::array<char, 64> buf{};
  const bool extended = (f.can_id & CAN_EFF_FLAG) != 0;
  const canid_t id = f.can_id & (extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  int n = std::snprintf(buf.data(), buf.size(), extended ? "%08X#" : "%03X#", id);
  for (unsigned i = 0; i < f.len && i < CAN_MAX_DLEN && n > 0; ++i) {
    n += std::snprintf(buf.data() + n, buf.size() - static_cast<size_t>(n), "%02X", f.data[i]);
  }
  return std::string(buf.data());
}

can_frame makeFrame(canid_t id, std::initializer_list<std::uint8_t> bytes) {
  can_frame f{};
  f.can_id = id;
  f.len = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (std::uint8_t b : bytes) f.data[i++] = b;
  return f;
}

// Receives the next data frame; prints and skips error frames. Returns 0 or an exit code.
int receiveFrame(const Socket& s, can_frame& out, bool& own) {
  for (;;) {
    pollfd p{s.fd(), POLLIN, 0};
    const int ready = ::poll(&p, 1, kReceiveTimeoutMs);
    if (ready < 0) return failErrno("poll");
    if (ready == 0) {
      std::fprintf(stderr, "hil_can_smoke: no frame came back within %d ms\n", kReceiveTimeoutMs);
      return kExitFail;
    }
    iovec iov{&out, sizeof out};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    const ssize_t n = ::recvmsg(s.fd(), &msg, 0);
    if (n < 0) return failErrno("recvmsg");
    if (static_cast<std::size_t>(n) != CAN_MTU) {
      std::fprintf(stderr, "hil_can_smoke: received %zd bytes, expected a classic CAN frame (%zu)\n", n,
                   static_cast<std::size_t>(CAN_MTU));
      return kExitFail;
    }
    if ((out.can_id & CAN_ERR_FLAG) != 0) {
      std::printf("hil_can_smoke: error frame class 0x%08X (skipped)\n", out.can_id & CAN_ERR_MASK);
      continue;
    }
    own = (msg.msg_flags & MSG_CONFIRM) != 0;
    return kExitPass;
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string ifname = "vcan0";
  if (argc > 2) {
    std::fprintf(stderr, "usage: hil_can_smoke [INTERFACE]   (default vcan0)\n");
    return kExitUsage;
  }
  if (argc == 2) {
    const std::string_view arg = argv[1];
    if (arg == "-h" || arg == "--help") {
      std::printf("usage: hil_can_smoke [INTERFACE]   (default vcan0)\n");
      return kExitPass;
    }
    ifname = arg;
  }
  if (ifname.empty() || ifname.size() >= IFNAMSIZ) {
    std::fprintf(stderr, "hil_can_smoke: '%s' is not an interface name\n", ifname.c_str());
    return kExitUsage;
  }

  Socket s(::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW));
  if (s.fd() < 0) {
    if (errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT) {
      std::fprintf(stderr,
                   "hil_can_smoke: this kernel has no SocketCAN: socket(PF_CAN, SOCK_RAW, CAN_RAW): %s "
                   "(run it in the vcan VM: toolchain/vcan-vm.sh -- tests/hil/smoke.sh build/bin/hil_can_smoke)\n",
                   std::strerror(errno));
      return kExitCannotRun;
    }
    return failErrno("socket(PF_CAN, SOCK_RAW, CAN_RAW)");
  }
  std::printf("hil_can_smoke: opened socket(PF_CAN, SOCK_RAW, CAN_RAW)\n");

  const can_err_mask_t errors = CAN_ERR_MASK;
  const int on = 1;
  if (!setOption(s, CAN_RAW_ERR_FILTER, errors, "setsockopt(CAN_RAW_ERR_FILTER)") ||
      !setOption(s, CAN_RAW_LOOPBACK, on, "setsockopt(CAN_RAW_LOOPBACK)") ||
      !setOption(s, CAN_RAW_RECV_OWN_MSGS, on, "setsockopt(CAN_RAW_RECV_OWN_MSGS)")) {
    return kExitFail;
  }
  std::printf("hil_can_smoke: enabled error frames (mask 0x%08X), loopback, receive-own-messages\n", errors);

  const unsigned ifindex = ::if_nametoindex(ifname.c_str());
  if (ifindex == 0) {
    std::fprintf(stderr, "hil_can_smoke: no interface '%s': %s\n", ifname.c_str(), std::strerror(errno));
    return kExitCannotRun;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(ifindex);
  if (::bind(s.fd(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) return failErrno("bind");
  std::printf("hil_can_smoke: bound to %s (ifindex %u)\n", ifname.c_str(), ifindex);

  const std::array<can_frame, 2> sent = {
      makeFrame(0x123, {0xDE, 0xAD, 0xBE, 0xEF, 0x01, 0x23, 0x45, 0x67}),
      makeFrame(0x1ABCDE0F | CAN_EFF_FLAG, {0xA1, 0xB2, 0xC3}),
  };
  for (const can_frame& f : sent) {
    const ssize_t n = ::write(s.fd(), &f, sizeof f);
    if (n < 0) return failErrno("write");
    if (static_cast<std::size_t>(n) != sizeof f) {
      std::fprintf(stderr, "hil_can_smoke: short write (%zd of %zu bytes)\n", n, sizeof f);
      return kExitFail;
    }
    std::printf("hil_can_smoke: sent     %s\n", describe(f).c_str());
  }

  for (const can_frame& want : sent) {
    can_frame got{};
    bool own = false;
    if (const int rc = receiveFrame(s, got, own); rc != kExitPass) return rc;
    std::printf("hil_can_smoke: received %s%s\n", describe(got).c_str(), own ? " (own message, MSG_CONFIRM)" : "");
    if (got.can_id != want.can_id || got.len != want.len || std::memcmp(got.data, want.data, want.len) != 0) {
      std::fprintf(stderr, "hil_can_smoke: received %s, expected %s\n", describe(got).c_str(), describe(want).c_str());
      return kExitFail;
    }
    if (!own) {
      std::fprintf(stderr, "hil_can_smoke: the frame came back without MSG_CONFIRM (not our own?)\n");
      return kExitFail;
    }
  }
  std::printf("hil_can_smoke: PASS: %zu frames came back on %s, bytes match\n", sent.size(), ifname.c_str());
  return kExitPass;
}
