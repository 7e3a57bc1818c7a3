#pragma once
// loop_closing (wq:loop, one run per loop candidate): verification, and once tracking has added
// the essential graph to a verified one, the correction (slam/loop/LoopClosing.hpp); then runs of
// at most one slice each for the global BA that follows a closed loop (slam/loop/GlobalBa.hpp):
// the first copies it from a map snapshot that map_snapshot took.
#include <atomic>
#include <utility>
#include <vector>

#include "firmware_app/slam/geometry/RgbdCamera.hpp"
#include "firmware_app/slam/loop/GlobalBa.hpp"
#include "firmware_app/slam/optim/BundleAdjuster.hpp"
#include "firmware_app/tasks/SlamLinks.hpp"
#include "realtime/sched/Task.hpp"

namespace explorb::app {

class LoopClosingTask final : public rt::Runnable {
 public:
  // `self`: this task's own notifier (a global BA's next slice). `budget`: the task table's; a
  // global BA runs in slices of slam::globalBaSliceMillis(budget).
  LoopClosingTask(const slam::RgbdCamera& cam, std::vector<float> invSigma2, LoopQueue& in, LoopQueue& out,
                  rt::TaskNotifier tracking, rt::TaskNotifier self, rt::Nanos budget)
      : cam_(cam),
        invSigma2_(std::move(invSigma2)),
        sliceMillis_(slam::globalBaSliceMillis(rt::toMillis(budget))),
        in_(in),
        out_(out),
        tracking_(tracking),
        self_(self) {}
  void run(const rt::TaskContext& ctx) noexcept override;
  // Set at shutdown: a global BA stops after its current iteration.
  [[nodiscard]] std::atomic<bool>& interrupt() noexcept { return interrupt_; }
  [[nodiscard]] const std::vector<float>& invSigma2() const noexcept { return invSigma2_; }
  [[nodiscard]] double sliceMillis() const noexcept { return sliceMillis_; }

 private:
  slam::RgbdCamera cam_;
  std::vector<float> invSigma2_;
  double sliceMillis_;
  slam::BundleAdjuster adjuster_;
  LoopQueue& in_;
  LoopQueue& out_;
  rt::TaskNotifier tracking_, self_;
  rt::PoolPtr<LoopJob> pending_;  // a global BA between slices
  std::atomic<bool> interrupt_{false};
};

}  // namespace explorb::app
