#pragma once
// THE deployment table: every worker thread, task, priority, budget and queue capacity of the
// onboard binary is declared here and nowhere else (F Prime's topology, PX4's work-queue table).
// Scheduler creates exactly these threads at start-up; nothing creates a thread after that.
//
// Later issues add their tasks here (SPEC section 3 lists them with their budgets).
#include <cstddef>
#include <string_view>

#include "realtime/budget/StallWitness.hpp"
#include "realtime/sched/Task.hpp"
#include "realtime/time/Time.hpp"

namespace explorb::app::table {

using rt::kNanosPerMilli;
using rt::Trigger;

// The table's columns are aligned by hand:
// clang-format off
// Workers, highest priority first. Priorities are SCHED_FIFO levels (used when the OS allows); 0 is
// SCHED_OTHER.
inline constexpr rt::WorkerSpec kWorkers[] = {
    // name            prio  cpu  stack
    {"wq:rate_ctrl",     80,   1, 256 * 1024},  // fast periodic control
    {"wq:tracking",      50,   0, 1024 * 1024}, // the camera's frames, one at a time
    {"wq:nav",           40,  -1, 512 * 1024},  // the mission's velocity: route follower (grid, A*, tracker)
    {"wq:dds_io",        30,  -1, 512 * 1024},  // DDS readers: sensor samples into pooled frames
    {"wq:lp_default",    10,  -1, 512 * 1024},  // low-priority housekeeping and pipelines
    {"wq:mapping",        5,  -1, 1024 * 1024}, // long jobs (bundle adjustment), interruptible
    // Loop closing and the global BA: SCHED_OTHER, below everything. Its back-to-back 1.5 s runs on
    // a big map, under SCHED_FIFO beside local mapping, held both cores and starved every normal
    // thread (DDS's receive threads, the simulator) until rt/clock went silent.
    {"wq:loop",           0,  -1, 1024 * 1024},
};

inline constexpr rt::TaskSpec kTasks[] = {
    // name              worker            trigger            period                budget               prio
    {"motor_control",    "wq:rate_ctrl",   Trigger::Periodic, 10 * kNanosPerMilli,  1 * kNanosPerMilli,  90},
    {"tracking",         "wq:tracking",    Trigger::Data,     0,                    33 * kNanosPerMilli, 50},
    // The map's O(map) copy for graph_extraction (2 Hz), after a frame on tracking's own worker.
    {"map_snapshot",     "wq:tracking",    Trigger::Data,     0,                    50 * kNanosPerMilli, 45},
    {"camera_input",     "wq:dds_io",      Trigger::Periodic, 10 * kNanosPerMilli,  5 * kNanosPerMilli,  30},
    {"sensor_input",     "wq:dds_io",      Trigger::Periodic, 10 * kNanosPerMilli,  2 * kNanosPerMilli,  25},
    // 20 Hz, not SPEC's 10: two commands always fall inside motor_control's 100 ms command watchdog.
    {"navigation",       "wq:nav",         Trigger::Periodic, 50 * kNanosPerMilli,  20 * kNanosPerMilli, 40},
    {"local_mapping",    "wq:mapping",     Trigger::Data,     0,                    300 * kNanosPerMilli, 10},
    {"graph_extraction", "wq:mapping",     Trigger::Periodic, 500 * kNanosPerMilli, 100 * kNanosPerMilli, 20},
    {"loop_closing",     "wq:loop",        Trigger::Data,     0,                    2000 * kNanosPerMilli, 5},
    {"health",           "wq:lp_default",  Trigger::Periodic, 100 * kNanosPerMilli, 1 * kNanosPerMilli,  30},
    {"heartbeat",        "wq:lp_default",  Trigger::Periodic, 100 * kNanosPerMilli, 1 * kNanosPerMilli,  20},
    {"telemetry",        "wq:lp_default",  Trigger::Periodic, 200 * kNanosPerMilli, 10 * kNanosPerMilli, 15},
};

// clang-format on

// A task's budget, for what is sized by it (slices, timeouts); 0 for a name the table lacks.
[[nodiscard]] constexpr rt::Nanos budgetOf(std::string_view task) noexcept {
  for (const rt::TaskSpec& t : kTasks) {
    if (t.name == task) return t.budget;
  }
  return 0;
}
static_assert(budgetOf("loop_closing") > 0 && budgetOf("graph_extraction") > 0);

// A periodic task's period; 0 for a data task or a name the table lacks.
[[nodiscard]] constexpr rt::Nanos periodOf(std::string_view task) noexcept {
  for (const rt::TaskSpec& t : kTasks) {
    if (t.name == task) return t.period;
  }
  return 0;
}

// The stall witness's threads (realtime/budget/StallWitness.hpp), one pinned to each CPU, above
// every worker: each wakes every 2 ms; a wake-up over 1 ms late that its own run delay does not
// explain is its CPU standing still, and a deadline miss or budget overrun on that CPU that such
// stalls cover (seen within 200 ms) is counted the machine's.
inline constexpr rt::StallWitnessSpec kStallWitness{99, 2 * kNanosPerMilli, kNanosPerMilli, 200 * kNanosPerMilli};

// Queues and pools joining the tasks: capacity and drop policy.
struct QueueSpec {
  const char* name;
  std::size_t capacity;
  const char* dropPolicy;
};
// Camera frames: CameraInput's pool and latest-wins mailbox (sensors/CameraInput.hpp).
inline constexpr QueueSpec kCameraFrames{"camera_frames", 5, "latest wins, every overwritten frame counted"};
// One keyframe's mapping work out at a time (the tracker waits for it), two in the pool.
inline constexpr QueueSpec kMappingWorkPool{"mapping_work_pool", 2, "never empty: one work out at a time"};
inline constexpr QueueSpec kMappingJobs{"mapping_jobs", 2, "never full: one work out at a time"};
inline constexpr QueueSpec kMappingDone{"mapping_done", 2, "never full: one work out at a time"};
// One loop job out at a time (a loop's verification, then its global BA), two in the pool.
inline constexpr QueueSpec kLoopWorkPool{"loop_work_pool", 2, "never empty: one job out at a time"};
inline constexpr QueueSpec kLoopJobs{"loop_jobs", 2, "never full: one job out at a time"};
inline constexpr QueueSpec kLoopDone{"loop_done", 2, "never full: one job out at a time"};
// Latest wins between the tasks of the closed loop (each a triple buffer, one writer, one reader).
inline constexpr QueueSpec kScans{"scans", 1, "latest wins (sensor_input -> navigation), overwritten scans counted"};
inline constexpr QueueSpec kPoses{"poses", 1, "latest wins (tracking -> navigation)"};
// Each frame's depth obstacles with its stamp (camera_input -> navigation, which keeps the newest
// eight to place each with the pose of its frame); navigation takes them every 50 ms, 30 Hz fill it.
inline constexpr QueueSpec kDepthObstacles{"depth_obstacles", 8, "newest dropped when full, counted"};
inline constexpr QueueSpec kVelocity{"velocity", 1, "latest wins (navigation -> motor_control), stale after 100 ms"};
inline constexpr QueueSpec kMotorStatus{"motor_status", 1, "latest wins (motor_control -> health)"};

}  // namespace explorb::app::table
