#pragma once
// camera_input (wq:dds_io, 100 Hz): DDS colour + depth paired into pooled frames, latest wins
// (drivers/sensors/CameraInput.hpp); tracking is woken when a new frame is there. Each frame's
// depth also becomes a virtual scan (mapping/DepthScan) for navigation's obstacles, queued with
// the frame's stamp so that navigation places it with the pose tracking finds for that frame.
#include <atomic>
#include <cstdint>

#include "drivers/sensors/CameraInput.hpp"
#include "firmware_app/mapping/DepthScan.hpp"
#include "realtime/queues/SpscQueue.hpp"
#include "realtime/sched/Scheduler.hpp"
#include "realtime/sched/Task.hpp"

namespace explorb::app {

// One frame's depth obstacles (camera_input -> navigation, table::kDepthObstacles).
struct DepthObstacles {
  rt::Nanos stamp{0};  // the frame's stamp: tracking's pose of the same frame carries it
  mapping::DepthScan scan;
};
using DepthObstacleQueue = rt::SpscQueue<DepthObstacles>;

class CameraInputTask final : public rt::Runnable, private sensors::FrameObserver {
 public:
  // `obstacles` null: no depth obstacles are made (no navigation to use them).
  CameraInputTask(sensors::CameraInput* in, rt::TaskNotifier tracking, DepthObstacleQueue* obstacles = nullptr,
                  const mapping::DepthCamera& camera = {})
      : in_(in), tracking_(tracking), obstacles_(obstacles), camera_(camera) {}
  void run(const rt::TaskContext&) noexcept override {
    if (in_ != nullptr && in_->poll(this) > 0) tracking_.notify();
  }
  // Frames whose obstacles found the queue full (navigation fell behind): they are not placed.
  [[nodiscard]] std::uint64_t obstaclesDropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  void seen(const sensors::RgbdFrame& f) noexcept override {
    if (obstacles_ == nullptr) return;
    made_.stamp = f.stamp;
    (void)mapping::depthScan(f.depth.data(), static_cast<int>(f.width), static_cast<int>(f.height), camera_,
                             mapping::DepthScanOptions{}, made_.scan);
    if (!obstacles_->try_push(made_)) dropped_.fetch_add(1, std::memory_order_relaxed);
  }

  sensors::CameraInput* in_;  // null: no camera configured, the task idles
  rt::TaskNotifier tracking_;
  DepthObstacleQueue* obstacles_;
  mapping::DepthCamera camera_;
  DepthObstacles made_;
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace explorb::app
