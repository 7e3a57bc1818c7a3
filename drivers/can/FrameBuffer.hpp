#pragma once
// Frames a protocol step produced, in a fixed array: the protocol and device layers never
// allocate and never touch a transport; the task that owns the transport sends these.
#include <array>
#include <cstddef>

#include "drivers/can/CanFrame.hpp"

namespace explorb::can {

template <std::size_t N>
class FrameBufferN {
 public:
  // False (and the frame dropped, counted) when full.
  bool push(const CanFrame& f) noexcept {
    if (size_ == N) {
      ++overflows_;
      return false;
    }
    frames_[size_++] = f;
    return true;
  }
  void clear() noexcept { size_ = 0; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] std::size_t overflows() const noexcept { return overflows_; }
  [[nodiscard]] const CanFrame& operator[](std::size_t i) const noexcept { return frames_[i]; }
  [[nodiscard]] const CanFrame* begin() const noexcept { return frames_.data(); }
  [[nodiscard]] const CanFrame* end() const noexcept { return frames_.data() + size_; }

 private:
  std::array<CanFrame, N> frames_{};
  std::size_t size_{0};
  std::size_t overflows_{0};
};

using FrameBuffer = FrameBufferN<32>;

}  // namespace explorb::can
