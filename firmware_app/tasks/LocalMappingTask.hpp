#pragma once
// local_mapping (wq:mapping, one run per keyframe): triangulation and local BA on its own copy of
// the keyframe's window (slam/mapping/LocalMapping.hpp), interruptible between iterations.
#include <atomic>
#include <cstdint>
#include <utility>
#include <vector>

#include "firmware_app/slam/features/ScalePyramid.hpp"
#include "firmware_app/slam/geometry/RgbdCamera.hpp"
#include "firmware_app/slam/optim/BundleAdjuster.hpp"
#include "firmware_app/tasks/SlamLinks.hpp"
#include "realtime/sched/Task.hpp"

namespace explorb::app {

class LocalMappingTask final : public rt::Runnable {
 public:
  LocalMappingTask(const slam::RgbdCamera& cam, slam::ScalePyramid pyramid, MappingQueue& in, MappingQueue& out,
                   rt::TaskNotifier tracking)
      : cam_(cam), pyramid_(std::move(pyramid)), in_(in), out_(out), tracking_(tracking) {}
  void run(const rt::TaskContext& ctx) noexcept override;
  // Set by tracking (a keyframe is waiting) or at shutdown: the BA stops after its current iteration.
  [[nodiscard]] std::atomic<bool>& interrupt() noexcept { return interrupt_; }
  [[nodiscard]] std::uint64_t interrupted() const noexcept { return interrupted_.load(std::memory_order_relaxed); }
  [[nodiscard]] const slam::ScalePyramid& pyramid() const noexcept { return pyramid_; }

 private:
  slam::RgbdCamera cam_;
  slam::ScalePyramid pyramid_;
  slam::BundleAdjuster adjuster_;
  MappingQueue& in_;
  MappingQueue& out_;
  rt::TaskNotifier tracking_;
  std::atomic<bool> interrupt_{false};
  std::atomic<std::uint64_t> interrupted_{0};
};

}  // namespace explorb::app
