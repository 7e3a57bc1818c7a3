#pragma once
// The simulator's side of the camera for the task tests: rgb8 colour and 16UC1 depth (mm) on
// rt/camera/{color,depth}/image_raw, written by this process on its loopback participant.
#include <cstdint>
#include <string_view>
#include <variant>
#include <vector>

#include "drivers/dds/Endpoint.hpp"
#include "drivers/dds/Topics.hpp"

namespace explorb::app::tasktest {

class CameraFeed {
 public:
  static constexpr std::string_view kColor = "rt/camera/color/image_raw";
  static constexpr std::string_view kDepth = "rt/camera/depth/image_raw";

  explicit CameraFeed(const dds::Participant& p)
      : color_(dds::Writer<dds::Image>::create(p, kColor, dds::qosOf(kColor))),
        depth_(dds::Writer<dds::Image>::create(p, kDepth, dds::qosOf(kDepth))) {}
  [[nodiscard]] bool ok() const noexcept {
    return std::holds_alternative<dds::Writer<dds::Image>>(color_) &&
           std::holds_alternative<dds::Writer<dds::Image>>(depth_);
  }
  // One image; `bytesPerPixel` 3 (rgb8) or 2 (16UC1). The sample borrows `data`.
  bool writeColor(const std::uint8_t* rgb, std::uint32_t w, std::uint32_t h, rt::Nanos stamp) {
    return write(color_, "rgb8", 3, rgb, w, h, stamp);
  }
  bool writeDepth(const std::uint16_t* mm, std::uint32_t w, std::uint32_t h, rt::Nanos stamp) {
    return write(depth_, "16UC1", 2, mm, w, h, stamp);
  }

 private:
  static bool write(const std::variant<dds::Writer<dds::Image>, dds::Status>& writer, const char* encoding,
                    std::uint32_t bpp, const void* data, std::uint32_t w, std::uint32_t h, rt::Nanos stamp) {
    const auto* wr = std::get_if<dds::Writer<dds::Image>>(&writer);
    if (wr == nullptr) return false;
    dds::Image m{};
    m.header.stamp.sec = static_cast<std::int32_t>(stamp / rt::kNanosPerSecond);
    m.header.stamp.nanosec = static_cast<std::uint32_t>(stamp % rt::kNanosPerSecond);
    m.header.frame_id = const_cast<char*>("camera_link");  // Cyclone's C types are not const-correct
    m.width = w;
    m.height = h;
    m.encoding = const_cast<char*>(encoding);
    m.step = w * bpp;
    dds::borrow(m.data, static_cast<std::uint8_t*>(const_cast<void*>(data)), w * h * bpp);
    return wr->write(m).ok();
  }
  std::variant<dds::Writer<dds::Image>, dds::Status> color_, depth_;
};

}  // namespace explorb::app::tasktest
