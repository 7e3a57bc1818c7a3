#include "firmware_app/tasks/LocalMappingTask.hpp"

#include "firmware_app/slam/tracking/Tracker.hpp"

namespace explorb::app {

void LocalMappingTask::run(const rt::TaskContext&) noexcept {
  rt::PoolPtr<slam::MappingWork> work;
  while (in_.try_pop(work)) {
    interrupt_.store(false, std::memory_order_relaxed);
    slam::runMapping(*work, cam_, pyramid_.scales, pyramid_.invSigma2, adjuster_, slam::TrackerOptions{}.mapping,
                     &interrupt_);
    if (work->report.ba.interrupted) interrupted_.fetch_add(1, std::memory_order_relaxed);
    if (out_.try_push(std::move(work))) tracking_.notify();
  }
}

}  // namespace explorb::app
