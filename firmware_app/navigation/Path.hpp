#pragma once
// A planned path as a fixed-capacity polyline, so that planning and tracking never allocate.
// 2048 points at the planner's ~0.2 m spacing is ~400 m: far more than a 40 m grid needs.
#include <array>
#include <cassert>
#include <cmath>

#include "firmware_app/mapping/Types.hpp"

namespace explorb::navigation {

// The 2-D vocabulary (map frame) is mapping's.
using mapping::Point;
using mapping::Pose2;
using mapping::Scan;
using mapping::Velocity;

class Path {
 public:
  static constexpr int kCapacity = 2048;

  void clear() noexcept { size_ = 0; }
  // False (and nothing added) when full.
  [[nodiscard]] bool push(Point p) noexcept {
    if (size_ >= kCapacity) return false;
    points_[static_cast<std::size_t>(size_++)] = p;
    return true;
  }
  [[nodiscard]] int size() const noexcept { return size_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] const Point& operator[](int i) const noexcept {
    assert(i >= 0 && i < size_);
    return points_[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] const Point& front() const noexcept { return (*this)[0]; }
  [[nodiscard]] const Point& back() const noexcept { return (*this)[size_ - 1]; }
  [[nodiscard]] const Point* begin() const noexcept { return points_.data(); }
  [[nodiscard]] const Point* end() const noexcept { return points_.data() + size_; }
  // Polyline length, m.
  [[nodiscard]] double length() const noexcept {
    double len = 0;
    for (int i = 1; i < size_; ++i) len += std::hypot((*this)[i].x - (*this)[i - 1].x, (*this)[i].y - (*this)[i - 1].y);
    return len;
  }

 private:
  std::array<Point, kCapacity> points_{};
  int size_{0};
};

}  // namespace explorb::navigation
