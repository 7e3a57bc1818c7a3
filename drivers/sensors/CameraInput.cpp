#include "drivers/sensors/CameraInput.hpp"

#include <cstring>

#include "drivers/dds/Topics.hpp"

namespace explorb::sensors {
namespace {

rt::Nanos stampOf(const dds::Image& m) noexcept {
  return rt::Nanos{m.header.stamp.sec} * rt::kNanosPerSecond + m.header.stamp.nanosec;
}

}  // namespace

std::variant<std::unique_ptr<CameraInput>, dds::Status> CameraInput::create(const dds::Participant& p,
                                                                            const Options& o) {
  constexpr std::string_view kColor = "rt/camera/color/image_raw";
  constexpr std::string_view kDepth = "rt/camera/depth/image_raw";
  auto color = dds::Reader<dds::Image>::create(p, kColor, dds::qosOf(kColor));
  if (auto* s = std::get_if<dds::Status>(&color)) return *s;
  auto depth = dds::Reader<dds::Image>::create(p, kDepth, dds::qosOf(kDepth));
  if (auto* s = std::get_if<dds::Status>(&depth)) return *s;
  return std::unique_ptr<CameraInput>(new CameraInput(std::move(std::get<0>(color)), std::move(std::get<0>(depth)), o));
}

CameraInput::CameraInput(dds::Reader<dds::Image> color, dds::Reader<dds::Image> depth, const Options& o)
    : options_(o),
      colorReader_(std::move(color)),
      depthReader_(std::move(depth)),
      pool_(o.poolFrames, o.width, o.height) {}

bool CameraInput::fits(const dds::Image& m, const char* encoding, std::uint32_t bpp) const noexcept {
  return std::strcmp(m.encoding, encoding) == 0 && m.width == options_.width && m.height == options_.height &&
         m.step == m.width * bpp && m.is_bigendian == 0;
}

void CameraInput::accept(const dds::Image& m, bool isColor, FrameObserver* observer) {
  if (!fits(m, isColor ? "rgb8" : "16UC1", isColor ? 3 : 2)) {
    wrongFormat_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const rt::Nanos stamp = stampOf(m);
  if (stamp <= lastPublished_) {  // a frame as new was published: this one is late (or repeated)
    outOfOrder_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (pending_ && (pending_->stamp != stamp || pending_->width != m.width || pending_->height != m.height)) {
    if (stamp < pending_->stamp) {  // older than what waits: its partner is long gone
      unpaired_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    unpaired_.fetch_add(1, std::memory_order_relaxed);  // the waiting image's partner never came
    pendingHasColor_ = pendingHasDepth_ = false;
  }
  if (!pending_) {
    pending_ = pool_.acquire();
    if (!pending_) {
      poolEmpty_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    pendingHasColor_ = pendingHasDepth_ = false;
  }
  RgbdFrame& f = *pending_;
  f.stamp = stamp;
  f.width = m.width;
  f.height = m.height;
  if (isColor) {
    std::memcpy(f.color.data(), m.data._buffer, m.data._length);
    pendingHasColor_ = true;
  } else {
    std::memcpy(f.depth.data(), m.data._buffer, m.data._length);
    pendingHasDepth_ = true;
  }
  if (pendingHasColor_ && pendingHasDepth_) {
    if (observer != nullptr) observer->seen(f);
    lastPublished_ = stamp;
    mailbox_.publish(std::move(pending_));  // an overwritten frame returns to the pool
    pending_.reset();
    pendingHasColor_ = pendingHasDepth_ = false;
    published_.fetch_add(1, std::memory_order_relaxed);
  }
}

std::size_t CameraInput::poll(FrameObserver* observer) {
  const std::uint64_t before = published_.load(std::memory_order_relaxed);
  // Colour first, then depth, then colour again: a pair whose colour came after its depth in the
  // first pass is completed in the same poll.
  colorReader_.take([this, observer](const dds::Image& m, const dds_sample_info_t&) { accept(m, true, observer); });
  depthReader_.take([this, observer](const dds::Image& m, const dds_sample_info_t&) { accept(m, false, observer); });
  colorReader_.take([this, observer](const dds::Image& m, const dds_sample_info_t&) { accept(m, true, observer); });
  return static_cast<std::size_t>(published_.load(std::memory_order_relaxed) - before);
}

CameraInputCounters CameraInput::counters() const noexcept {
  CameraInputCounters c;
  c.published = published_.load(std::memory_order_relaxed);
  c.overwritten = mailbox_.drops();
  c.poolEmpty = poolEmpty_.load(std::memory_order_relaxed);
  c.unpaired = unpaired_.load(std::memory_order_relaxed);
  c.wrongFormat = wrongFormat_.load(std::memory_order_relaxed);
  c.outOfOrder = outOfOrder_.load(std::memory_order_relaxed);
  c.rejected = colorReader_.counters().rejected + depthReader_.counters().rejected;
  return c;
}

}  // namespace explorb::sensors
