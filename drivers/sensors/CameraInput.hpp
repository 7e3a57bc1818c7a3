#pragma once
// The RGB-D camera's way into the real-time core: DDS on one side, a latest-wins mailbox of
// preallocated frames on the other. poll() runs as a task on a non-real-time worker (the task
// table's wq:dds_io): it takes colour and depth images from DDS (validated by the DDS layer),
// pairs them by stamp, copies each pair into a frame from a pool sized at start-up and publishes
// it; the tracking task (real-time) only ever calls latest(), which never touches DDS, never
// blocks and never allocates. Every loss is counted: frames overwritten before tracking took
// them, pool exhaustion, images that found no partner, samples rejected by validation.
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <variant>
#include <vector>

#include "drivers/dds/Endpoint.hpp"
#include "realtime/queues/Mailbox.hpp"
#include "realtime/queues/ObjectPool.hpp"
#include "realtime/time/Time.hpp"

namespace explorb::sensors {

struct RgbdFrame {
  RgbdFrame(std::uint32_t w, std::uint32_t h) : color(std::size_t{w} * h * 3), depth(std::size_t{w} * h) {}
  rt::Nanos stamp{0};  // header stamp of both images (sensor time)
  std::uint32_t width{0};
  std::uint32_t height{0};
  std::vector<std::uint8_t> color;   // rgb8, width * height * 3 used
  std::vector<std::uint16_t> depth;  // millimetres, 0 = invalid, width * height used
};

// Sees each complete frame on poll()'s thread, just before it is published (what the robot derives
// from every frame besides tracking: navigation's depth obstacles). Must not keep the reference.
class FrameObserver {
 public:
  virtual void seen(const RgbdFrame& frame) noexcept = 0;

 protected:
  ~FrameObserver() = default;
};

struct CameraInputCounters {
  std::uint64_t published{0};    // frames handed to the mailbox
  std::uint64_t overwritten{0};  // published but replaced before tracking took them (latest wins)
  std::uint64_t poolEmpty{0};    // pairs dropped because every frame was still in use
  std::uint64_t unpaired{0};     // images whose partner never came (or came with another stamp)
  std::uint64_t wrongFormat{0};  // valid images the camera path does not take (encoding, size, step)
  std::uint64_t rejected{0};     // samples the DDS layer's validation refused
  std::uint64_t outOfOrder{0};   // images stamped no later than the newest published frame (late, repeated)
};

class CameraInput {
 public:
  struct Options {
    // The configured camera's image size: images of any other size are not this camera's (counted
    // wrongFormat, never handed on: tracking's extractor is sized for this one).
    std::uint32_t width{640};
    std::uint32_t height{480};
    std::uint32_t poolFrames{5};  // tracking 1, mailbox up to 2 (newest + one overwritten), 1 being filled, 1 spare
  };
  using FramePtr = rt::PoolPtr<RgbdFrame>;

  static std::variant<std::unique_ptr<CameraInput>, dds::Status> create(const dds::Participant& p, const Options& o);

  // DDS side (wq:dds_io): takes what DDS has, publishes complete pairs, each shown to `observer`
  // (if any) first. Returns frames published.
  std::size_t poll(FrameObserver* observer = nullptr);
  // Real-time side (tracking): the newest frame since the last call, if any.
  [[nodiscard]] bool latest(FramePtr& out) noexcept { return mailbox_.take(out); }

  [[nodiscard]] CameraInputCounters counters() const noexcept;

 private:
  CameraInput(dds::Reader<dds::Image> color, dds::Reader<dds::Image> depth, const Options& o);
  bool fits(const dds::Image& m, const char* encoding, std::uint32_t bpp) const noexcept;
  void accept(const dds::Image& m, bool isColor, FrameObserver* observer);

  Options options_;
  dds::Reader<dds::Image> colorReader_;
  dds::Reader<dds::Image> depthReader_;
  rt::ObjectPool<RgbdFrame> pool_;
  rt::Mailbox<FramePtr> mailbox_;
  FramePtr pending_;  // a frame with one of its two images, waiting for the other
  bool pendingHasColor_{false};
  bool pendingHasDepth_{false};
  std::atomic<std::uint64_t> published_{0}, poolEmpty_{0}, unpaired_{0}, wrongFormat_{0}, outOfOrder_{0};
  rt::Nanos lastPublished_{std::numeric_limits<rt::Nanos>::min()};  // the newest published frame's stamp
};

}  // namespace explorb::sensors
