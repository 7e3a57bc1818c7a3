#pragma once
// What the SLAM's tasks (SPEC section 3) share: the pools and queues between them, their counters
// and what tracking hands on. The tasks, each in its own file, are thin glue over slam/:
//   camera_input   (wq:dds_io)    DDS colour + depth paired into pooled frames, latest wins;
//   tracking       (wq:tracking)  one run per frame: ORB features, Tracker::track with the wheel
//                                 odometry at the frame's stamp, the keyframe decision; merges
//                                 finished mapping work first; publishes the frame's pose;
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
#include <atomic>
#include <cstdint>

#include <Eigen/Geometry>

#include "firmware_app/slam/loop/GlobalBa.hpp"
#include "firmware_app/slam/loop/LoopClosing.hpp"
#include "firmware_app/slam/map/MapSnapshot.hpp"
#include "firmware_app/slam/mapping/LocalMapping.hpp"
#include "realtime/queues/ObjectPool.hpp"
#include "realtime/queues/SpscQueue.hpp"
#include "realtime/sched/Scheduler.hpp"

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
  std::atomic<std::uint64_t> bridged{0};               // keyframes made on the odometry's dead reckoning
  std::atomic<std::uint64_t> keyframes{0}, mapped{0}, mapPoints{0};
  std::atomic<std::uint64_t> relocalisations{0}, loopsClosed{0}, loopsRejected{0}, globalBas{0};
  std::atomic<std::uint64_t> refusedByOdometry{0};  // relocalisations and loops the odometry's gate refused
  std::atomic<int> state{0};                        // slam::TrackingState
  std::atomic<bool> loopWorkOut{false};             // a loop's verification or its global BA is out (not merged yet)
};

// The newest tracked camera pose, for the one reader that steers by it (navigation).
struct PoseEstimate {
  rt::Nanos stamp{0};                    // the frame's stamp (sensor time)
  slam::SE3 Twc{slam::SE3::Identity()};  // camera (optical frame) in the SLAM's world: its first keyframe
  int state{0};              // slam::TrackingState of that frame (LOST with odometry: Twc is its dead reckoning)
  bool haveRecovery{false};  // LOST: the recovery keyframe's camera pose (Tracker::recoveryKeyframe)
  slam::SE3 recoveryTwc{slam::SE3::Identity()};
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

}  // namespace explorb::app
