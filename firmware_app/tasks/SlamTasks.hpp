#pragma once
// The SLAM's tasks (SPEC section 3), thin glue over the slam/ libraries:
//   camera_input   (wq:dds_io)    DDS colour + depth paired into pooled frames, latest wins;
//   tracking       (wq:tracking)  one run per frame: ORB features, Tracker::track with the wheel
//                                 odometry at the frame's stamp, the keyframe decision; merges
//                                 finished mapping work first; the pose it publishes carries the
//                                 frame's depth as a virtual scan (navigation's obstacles);
//   local_mapping  (wq:mapping)   one run per keyframe: triangulation and local BA on its own copy
//                                 of the keyframe's window (slam/mapping/LocalMapping.hpp);
//   loop_closing   (wq:loop)      one run per loop candidate: verification, and once tracking
//                                 has added the essential graph to a verified one, the
//                                 correction (slam/loop/LoopClosing.hpp), then runs of at most 1.5 s
//                                 for the global BA that follows a closed loop (slam/loop/GlobalBa.hpp):
//                                 the first copies it from a map snapshot that map_snapshot took.
// Tracking owns the map. Mapping work leaves and returns through two SPSC queues of pooled
// MappingWork, so neither task ever waits for the other; while a keyframe's work is out the
// tracker makes no new keyframe, and when it needs one it interrupts the local bundle adjustment
// between two iterations (ORB-SLAM2's abort flag) so the work comes back sooner. Loop work goes
// the same way through its own pool and queues, one job out at a time (a loop, then its global
// BA). Counters are atomics, readable from any thread. A reader in another task asks snapshots()
// for a consistent copy of the map, and a global BA needs one; after its next frame tracking hands
// the copy to map_snapshot, a task of its own worker (so the map is never read while tracking
// changes it, and the O(map) copy is not charged to the frame's 33 ms).
#include <array>
#include <atomic>
#include <cstdint>
#include <span>

#include <opencv2/core.hpp>

#include "drivers/sensors/CameraInput.hpp"
#include "firmware_app/mapping/DepthScan.hpp"
#include "firmware_app/slam/map/MapSnapshot.hpp"
#include "firmware_app/slam/tracking/Tracker.hpp"
#include "firmware_app/tasks/MotorControlTask.hpp"
#include "firmware_app/tasks/OdometryHistory.hpp"
#include "realtime/queues/Mailbox.hpp"
#include "realtime/queues/ObjectPool.hpp"
#include "realtime/queues/SpscQueue.hpp"
#include "realtime/sched/Scheduler.hpp"
#include "realtime/sched/Task.hpp"

namespace explorb::app {

using MappingPool = rt::ObjectPool<slam::MappingWork>;
using MappingQueue = rt::SpscQueue<rt::PoolPtr<slam::MappingWork>>;

// A loop's work or, after a closed loop, the global BA's: one pooled message, one out at a time.
struct LoopJob {
  bool globalBa{false};
  slam::LoopWork loop;
  slam::GlobalBaWork ba;
  slam::SnapshotPool::Ptr map;  // a global BA's map, until loop_closing has copied it into `ba`
};
using LoopPool = rt::ObjectPool<LoopJob>;
using LoopQueue = rt::SpscQueue<rt::PoolPtr<LoopJob>>;

// How the tracking task reaches the tasks that work on copies of its map.
struct TrackingLinks {
  MappingPool& mappingPool;
  MappingQueue& toMapping;
  MappingQueue& fromMapping;
  rt::TaskNotifier mapping;
  std::atomic<bool>& interruptMapping;
  LoopPool& loopPool;
  LoopQueue& toLoop;
  LoopQueue& fromLoop;
  rt::TaskNotifier loop;
  rt::TaskNotifier snapshot;  // map_snapshot, on tracking's worker
};

struct SlamCounters {
  std::atomic<std::uint64_t> frames{0}, tracked{0}, lost{0}, waiting{0};  // waiting: before initialisation
  std::atomic<std::uint64_t> coasted{0}, rejected{0};  // tracked on the odometry alone; visual poses refused
  std::atomic<std::uint64_t> bridged{0};  // keyframes made on the odometry's dead reckoning
  std::atomic<std::uint64_t> keyframes{0}, mapped{0}, mapPoints{0};
  std::atomic<std::uint64_t> relocalisations{0}, loopsClosed{0}, loopsRejected{0}, globalBas{0};
  std::atomic<std::uint64_t> refusedByOdometry{0};  // relocalisations and loops the odometry's gate refused
  std::atomic<int> state{0};  // slam::TrackingState
  std::atomic<bool> loopWorkOut{false};  // a loop's verification or its global BA is out (not merged yet)
};

// The newest tracked camera pose, for the one reader that steers by it (navigation).
struct PoseEstimate {
  rt::Nanos stamp{0};  // the frame's stamp (sensor time)
  slam::SE3 Twc{slam::SE3::Identity()};  // camera (optical frame) in the SLAM's world: its first keyframe
  int state{0};        // slam::TrackingState of that frame (LOST with odometry: Twc is its dead reckoning)
  bool haveRecovery{false};  // LOST: the recovery keyframe's camera pose (Tracker::recoveryKeyframe)
  slam::SE3 recoveryTwc{slam::SE3::Identity()};
  mapping::DepthScan obstacles;  // the frame's depth as a virtual scan in base_link (nav/DepthScan)
};

// Each tracked frame relative to its reference keyframe (ORB-SLAM2's SaveTrajectoryTUM), recorded
// into storage reserved at start-up, so the trajectory written at the end follows every loop
// correction the map received. Frames beyond the capacity are counted, not kept.
struct TrackedFrame {
  double stamp{0};
  int keyframe{-1};
  Eigen::Quaternionf qcr{Eigen::Quaternionf::Identity()};
  Eigen::Vector3f tcr{Eigen::Vector3f::Zero()};
};

// A loop the tracker closed: when, between which keyframes, and how far it moved the current one.
struct ClosedLoop {
  double stamp{0};  // the last frame's before the loop was merged (sensor time, s)
  int keyframe{-1}, loopKeyframe{-1};
  double metres{0}, radians{0};
};

class CameraInputTask final : public rt::Runnable {
 public:
  CameraInputTask(sensors::CameraInput* in, rt::TaskNotifier tracking) : in_(in), tracking_(tracking) {}
  void run(const rt::TaskContext&) noexcept override {
    if (in_ != nullptr && in_->poll() > 0) tracking_.notify();
  }

 private:
  sensors::CameraInput* in_;  // null: no camera configured, the task idles
  rt::TaskNotifier tracking_;
};

class TrackingTask final : public rt::Runnable {
 public:
  // Without a vocabulary: no relocalisation and no loops (the loop task then idles). `odometry`:
  // the drives whose wheel odometry tracking uses (options.odometry), null: none.
  TrackingTask(sensors::CameraInput* in, const slam::RgbdCamera& cam, int width, int height, const TrackingLinks& links,
               const slam::Vocabulary* vocabulary, const slam::TrackerOptions& options = {},
               MotorControlTask* odometry = nullptr);
  void run(const rt::TaskContext& ctx) noexcept override;
  [[nodiscard]] const SlamCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const slam::Tracker& tracker() const noexcept { return tracker_; }  // after the workers stopped
  [[nodiscard]] slam::SnapshotChannel& snapshots() noexcept { return snapshots_; }  // for one reader task
  // map_snapshot's run, on tracking's worker: the snapshot a reader or a global BA asked for, O(map).
  void publishSnapshot();
  [[nodiscard]] bool latestPose(PoseEstimate& out) noexcept { return pose_.take(out); }  // for one reader task
  // After the workers stopped: every recorded frame's camera pose in the SLAM's world as the map has it now.
  [[nodiscard]] std::vector<std::pair<double, slam::SE3>> trajectory() const;
  [[nodiscard]] std::uint64_t framesNotRecorded() const noexcept { return notRecorded_; }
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
  mapping::DepthCamera depthCamera_;
  mapping::DepthScan obstacles_;
  slam::Frame frame_;
  cv::Mat gray_;
  TrackingLinks links_;
  SlamCounters counters_;
  slam::SnapshotChannel snapshots_;
  slam::SnapshotPool snapshotPool_{5};  // written again once graph_extraction (two) and loop_closing let go
  rt::PoolPtr<LoopJob> globalBa_;  // a global BA waiting for map_snapshot's copy of the map
  rt::Mailbox<PoseEstimate> pose_;
  std::vector<TrackedFrame> recorded_;  // capacity reserved at construction
  std::uint64_t notRecorded_{0};
  std::array<ClosedLoop, kMaxLoops> loops_{};
  std::size_t loopCount_{0};
};

// map_snapshot (wq:tracking, after a frame when a reader or a global BA asked): the map's copy for them.
class MapSnapshotTask final : public rt::Runnable {
 public:
  explicit MapSnapshotTask(TrackingTask& tracking) : tracking_(tracking) {}
  void run(const rt::TaskContext&) noexcept override { tracking_.publishSnapshot(); }

 private:
  TrackingTask& tracking_;
};

class LocalMappingTask final : public rt::Runnable {
 public:
  LocalMappingTask(const slam::RgbdCamera& cam, std::vector<float> scales, std::vector<float> invSigma2, MappingQueue& in,
                   MappingQueue& out, rt::TaskNotifier tracking)
      : cam_(cam), scales_(std::move(scales)), invSigma2_(std::move(invSigma2)), in_(in), out_(out), tracking_(tracking) {}
  void run(const rt::TaskContext& ctx) noexcept override;
  // Set by tracking (a keyframe is waiting) or at shutdown: the BA stops after its current iteration.
  [[nodiscard]] std::atomic<bool>& interrupt() noexcept { return interrupt_; }
  [[nodiscard]] std::uint64_t interrupted() const noexcept { return interrupted_.load(std::memory_order_relaxed); }

 private:
  slam::RgbdCamera cam_;
  std::vector<float> scales_, invSigma2_;
  slam::BundleAdjuster adjuster_;
  MappingQueue& in_;
  MappingQueue& out_;
  rt::TaskNotifier tracking_;
  std::atomic<bool> interrupt_{false};
  std::atomic<std::uint64_t> interrupted_{0};
};

class LoopClosingTask final : public rt::Runnable {
 public:
  // `self`: this task's own notifier (a global BA's next slice).
  LoopClosingTask(const slam::RgbdCamera& cam, std::vector<float> invSigma2, LoopQueue& in, LoopQueue& out,
                  rt::TaskNotifier tracking, rt::TaskNotifier self)
      : cam_(cam), invSigma2_(std::move(invSigma2)), in_(in), out_(out), tracking_(tracking), self_(self) {}
  void run(const rt::TaskContext& ctx) noexcept override;
  // Set at shutdown: a global BA stops after its current iteration.
  [[nodiscard]] std::atomic<bool>& interrupt() noexcept { return interrupt_; }

 private:
  slam::RgbdCamera cam_;
  std::vector<float> invSigma2_;
  slam::BundleAdjuster adjuster_;
  LoopQueue& in_;
  LoopQueue& out_;
  rt::TaskNotifier tracking_, self_;
  rt::PoolPtr<LoopJob> pending_;  // a global BA between slices
  std::atomic<bool> interrupt_{false};
};

}  // namespace explorb::app
