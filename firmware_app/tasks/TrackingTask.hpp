#pragma once
// tracking (wq:tracking, one run per camera frame): ORB features, Tracker::track with the wheel
// odometry at the frame's stamp, the keyframe decision; merges finished mapping and loop work
// first; publishes the frame's pose for navigation. Tracking owns the map (see SlamLinks.hpp for how the other SLAM
// tasks reach it).
#include <array>
#include <atomic>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "drivers/sensors/CameraInput.hpp"
#include "firmware_app/slam/map/MapSnapshot.hpp"
#include "firmware_app/slam/tracking/Tracker.hpp"
#include "firmware_app/tasks/MotorControlTask.hpp"
#include "firmware_app/tasks/OdometryHistory.hpp"
#include "firmware_app/tasks/SlamLinks.hpp"
#include "realtime/queues/Mailbox.hpp"
#include "realtime/sched/Task.hpp"

namespace explorb::app {

class TrackingTask final : public rt::Runnable {
 public:
  // Without a vocabulary: no relocalisation and no loops (the loop task then idles). `odometry`:
  // the drives whose wheel odometry tracking uses (options.odometry), null: none.
  TrackingTask(sensors::CameraInput* in, const slam::RgbdCamera& cam, const slam::OrbOptions& orb, int width,
               int height, const TrackingLinks& links, const slam::Vocabulary* vocabulary,
               const slam::TrackerOptions& options = {}, MotorControlTask* odometry = nullptr);
  void run(const rt::TaskContext& ctx) noexcept override;
  [[nodiscard]] const SlamCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const slam::Tracker& tracker() const noexcept { return tracker_; }  // after the workers stopped
  [[nodiscard]] const slam::OrbExtractor& extractor() const noexcept { return orb_; }
  [[nodiscard]] slam::SnapshotChannel& snapshots() noexcept { return snapshots_; }  // for one reader task
  // map_snapshot's run, on tracking's worker: the snapshot a reader or a global BA asked for, O(map).
  void publishSnapshot();
  [[nodiscard]] bool latestPose(PoseEstimate& out) noexcept { return pose_.take(out); }  // for one reader task
  // After the workers stopped: every recorded frame's camera pose in the SLAM's world as the map has it now.
  [[nodiscard]] std::vector<std::pair<double, slam::SE3>> trajectory() const;
  [[nodiscard]] std::uint64_t framesNotRecorded() const noexcept { return notRecorded_; }
  // While running, for one reader (the run folder's checkpoints): each tracked frame's camera pose in
  // the SLAM's world as tracked then (loop corrections come only in trajectory()). A reader that
  // falls behind by kLiveFrames loses the newest, counted.
  [[nodiscard]] bool takeLive(std::pair<double, slam::SE3>& out) noexcept { return live_.try_pop(out); }
  [[nodiscard]] std::uint64_t liveDropped() const noexcept { return liveDropped_.load(std::memory_order_relaxed); }
  static constexpr std::size_t kLiveFrames = 256;  // 8.5 s at 30 Hz; the checkpoint writer takes them every 0.1 s
  // After the workers stopped: the first kMaxLoops loops closed.
  [[nodiscard]] std::span<const ClosedLoop> loops() const noexcept { return {loops_.data(), loopCount_}; }
  static constexpr std::size_t kMaxLoops = 64;
  static constexpr std::size_t kMaxRecordedFrames = 2 * 3600 * 30;  // two hours at 30 Hz, about 10 MB

 private:
  void mergeLoopWork();

  // base_link in the odometry frame at `stamp`, from the drives' recent odometry.
  [[nodiscard]] bool odometryAt(rt::Nanos stamp, slam::SE3& Twb) noexcept;

  sensors::CameraInput* in_;
  MotorControlTask* motor_;
  OdometryHistory odometry_;
  slam::OrbExtractor orb_;
  slam::Tracker tracker_;
  slam::Frame frame_;
  cv::Mat gray_;
  TrackingLinks links_;
  SlamCounters counters_;
  slam::SnapshotChannel snapshots_;
  slam::SnapshotPool snapshotPool_{5};  // written again once graph_extraction (two) and loop_closing let go
  rt::PoolPtr<LoopJob> globalBa_;       // a global BA waiting for map_snapshot's copy of the map
  rt::Mailbox<PoseEstimate> pose_;
  std::vector<TrackedFrame> recorded_;  // capacity reserved at construction
  std::uint64_t notRecorded_{0};
  rt::SpscQueue<std::pair<double, slam::SE3>> live_{kLiveFrames};
  std::atomic<std::uint64_t> liveDropped_{0};
  std::array<ClosedLoop, kMaxLoops> loops_{};
  std::size_t loopCount_{0};
};

}  // namespace explorb::app
