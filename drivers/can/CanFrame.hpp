#pragma once
// A classic CAN frame as every layer of drivers/can sees it. The identifier carries Linux's flag
// bits (linux/can.h: EFF, RTR, ERR), so the SocketCAN and cannelloni encodings map one to one.
#include <array>
#include <cstdint>

namespace explorb::can {

inline constexpr std::uint32_t kEffFlag = 0x80000000U;  // 29-bit identifier
inline constexpr std::uint32_t kRtrFlag = 0x40000000U;  // remote transmission request
inline constexpr std::uint32_t kErrFlag = 0x20000000U;  // error frame (SocketCAN's error reports)
inline constexpr std::uint32_t kSffMask = 0x000007FFU;
inline constexpr std::uint32_t kEffMask = 0x1FFFFFFFU;
inline constexpr std::uint8_t kMaxDataLength = 8;

struct CanFrame {
  std::uint32_t id{0};
  std::uint8_t len{0};  // 0..8
  std::array<std::uint8_t, kMaxDataLength> data{};

  [[nodiscard]] constexpr bool extended() const noexcept { return (id & kEffFlag) != 0; }
  [[nodiscard]] constexpr bool error() const noexcept { return (id & kErrFlag) != 0; }
  // The 11- or 29-bit identifier without the flags.
  [[nodiscard]] constexpr std::uint32_t canId() const noexcept { return id & (extended() ? kEffMask : kSffMask); }
  friend constexpr bool operator==(const CanFrame&, const CanFrame&) = default;
};

}  // namespace explorb::can
