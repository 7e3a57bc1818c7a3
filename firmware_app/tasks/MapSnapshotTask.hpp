#pragma once
#include "firmware_app/tasks/TrackingTask.hpp"
#include "realtime/sched/Task.hpp"

namespace explorb::app {

// map_snapshot (wq:tracking, after a frame when a reader or a global BA asked): the map's copy for them.
class MapSnapshotTask final : public rt::Runnable {
 public:
  explicit MapSnapshotTask(TrackingTask& tracking) : tracking_(tracking) {}
  void run(const rt::TaskContext&) noexcept override { tracking_.publishSnapshot(); }

 private:
  TrackingTask& tracking_;
};

}  // namespace explorb::app
