#include "firmware_app/tasks/LoopClosingTask.hpp"

namespace explorb::app {

// A global BA's slice that did not finish stays here and goes on in the next run (the task
// notifies itself), so tracking merges the whole BA once.
void LoopClosingTask::run(const rt::TaskContext&) noexcept {
  rt::PoolPtr<LoopJob> job = std::move(pending_);
  while (job || in_.try_pop(job)) {
    if (job->globalBa && job->map) {  // the copy is a run of its own (0.6 s on a big map)
      slam::prepareGlobalBa(*job->map, cam_, invSigma2_, job->ba);
      job->map.reset();
      pending_ = std::move(job);
      self_.notify();
      return;
    }
    if (job->globalBa) {
      if (!slam::runGlobalBa(job->ba, cam_, adjuster_, sliceMillis_, &interrupt_)) {
        pending_ = std::move(job);
        self_.notify();
        return;
      }
    } else {
      slam::runLoop(job->loop, cam_, invSigma2_);
    }
    if (out_.try_push(std::move(job))) tracking_.notify();
    job.reset();
  }
}

}  // namespace explorb::app
