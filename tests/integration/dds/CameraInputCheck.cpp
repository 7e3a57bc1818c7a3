// camera_input_check: the real camera path end to end. Another process streams 640x480 rgb8 +
// 16UC1 at 30 Hz over DDS (dds_probe stream); here CameraInput runs as the `camera_input` task on a
// non-real-time worker and a real-time `tracking_stub` task takes the newest frame at 30 Hz.
// Passes when frames arrive paired and intact at >= 60 % of the stream rate, every loss is
// accounted for, and the real-time worker allocates nothing after start-up.
//   camera_input_check --domain D --seconds S
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "drivers/sensors/CameraInput.hpp"
#include "realtime/sched/Scheduler.hpp"
#include "tests/support/AllocCounter.hpp"

using namespace explorb;

namespace {

class CameraTask final : public rt::Runnable {
 public:
  explicit CameraTask(sensors::CameraInput& in) : in_(in) {}
  void run(const rt::TaskContext&) noexcept override { in_.poll(); }

 private:
  sensors::CameraInput& in_;
};

// Stands in for tracking: checks each frame's content (dds_probe writes the frame number into
// the first 8 bytes of both images and fills the rest with 90 / 7).
class TrackingStub final : public rt::Runnable {
 public:
  explicit TrackingStub(sensors::CameraInput& in) : in_(in) {}
  void run(const rt::TaskContext&) noexcept override {
    sensors::CameraInput::FramePtr f;
    if (!in_.latest(f)) return;
    std::uint64_t colorSeq = 0, depthSeq = 0;
    std::memcpy(&colorSeq, f->color.data(), sizeof colorSeq);
    std::memcpy(&depthSeq, f->depth.data(), sizeof depthSeq);
    const bool intact = f->width == 640 && f->height == 480 && f->color[640 * 480 * 3 - 1] == 90 &&
                        f->depth[640 * 480 - 1] == (7 << 8 | 7);
    if (colorSeq != depthSeq || !intact || colorSeq < last_) bad_.fetch_add(1);
    last_ = colorSeq;
    taken_.fetch_add(1);
  }
  std::atomic<std::uint64_t> taken_{0}, bad_{0};

 private:
  sensors::CameraInput& in_;
  std::uint64_t last_{0};
};

}  // namespace

int main(int argc, char** argv) {
  std::uint32_t domain = 0;
  double seconds = 4;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--domain") == 0) domain = static_cast<std::uint32_t>(std::atoi(argv[i + 1]));
    if (std::strcmp(argv[i], "--seconds") == 0) seconds = std::atof(argv[i + 1]);
  }
  auto participant = dds::Participant::create({domain, {}});
  if (auto* s = std::get_if<dds::Status>(&participant)) {
    std::fprintf(stderr, "%s\n", s->message().c_str());
    return 2;
  }
  auto created = sensors::CameraInput::create(std::get<dds::Participant>(participant), {});
  if (auto* s = std::get_if<dds::Status>(&created)) {
    std::fprintf(stderr, "%s\n", s->message().c_str());
    return 2;
  }
  sensors::CameraInput& input = *std::get<0>(created);

  constexpr rt::WorkerSpec workers[] = {{"wq:dds_io", 0, -1, 512 * 1024}, {"wq:tracking", 0, -1, 512 * 1024}};
  constexpr rt::TaskSpec tasks[] = {
      {"camera_input", "wq:dds_io", rt::Trigger::Periodic, 5 * rt::kNanosPerMilli, 5 * rt::kNanosPerMilli, 0},
      {"tracking_stub", "wq:tracking", rt::Trigger::Periodic, 33 * rt::kNanosPerMilli, rt::kNanosPerMilli, 0},
  };
  rt::Scheduler scheduler(workers, tasks);
  CameraTask camera(input);
  TrackingStub tracking(input);
  if (!scheduler.bind("camera_input", camera) || !scheduler.bind("tracking_stub", tracking) ||
      !scheduler.start().empty()) {
    std::fprintf(stderr, "scheduler start failed\n");
    return 2;
  }
  // Measured from tracking's first frame on (discovery done, the stream flowing; at most 10 s).
  for (int i = 0; i < 1000 && tracking.taken_.load() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const std::uint64_t allocBefore = test::allocationsOfThread(scheduler.workerThreadId(1));
  const std::uint64_t takenBefore = tracking.taken_.load();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const std::uint64_t allocAfter = test::allocationsOfThread(scheduler.workerThreadId(1));
  const std::uint64_t taken = tracking.taken_.load() - takenBefore;
  scheduler.stop();

  const sensors::CameraInputCounters c = input.counters();
  sensors::CameraInput::FramePtr left;
  const std::uint64_t stillThere = input.latest(left) ? 1 : 0;
  // Every published frame was taken by tracking, overwritten (latest wins), or is still there.
  const bool accounted = c.published == tracking.taken_.load() + c.overwritten + stillThere;
  std::printf(
      "tracking took %llu frames in %.1f s (%llu bad); camera input: published %llu, overwritten %llu, "
      "pool empty %llu, unpaired %llu, wrong format %llu, rejected %llu; real-time worker allocations %llu\n",
      static_cast<unsigned long long>(taken), seconds, static_cast<unsigned long long>(tracking.bad_.load()),
      static_cast<unsigned long long>(c.published), static_cast<unsigned long long>(c.overwritten),
      static_cast<unsigned long long>(c.poolEmpty), static_cast<unsigned long long>(c.unpaired),
      static_cast<unsigned long long>(c.wrongFormat), static_cast<unsigned long long>(c.rejected),
      static_cast<unsigned long long>(allocAfter - allocBefore));
  if (!accounted) std::printf("published frames are not all accounted for\n");
  const bool ok = accounted && tracking.bad_.load() == 0 && static_cast<double>(taken) >= 0.6 * 30 * seconds &&
                  allocAfter == allocBefore && c.poolEmpty == 0 && c.wrongFormat == 0 && c.rejected == 0;
  return ok ? 0 : 1;
}
