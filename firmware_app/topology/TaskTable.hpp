#pragma once
// THE deployment table: every worker thread, task, priority, budget and queue capacity of the
// onboard binary is declared here and nowhere else (F Prime's topology, PX4's work-queue table).
// Scheduler creates exactly these threads at start-up; nothing creates a thread after that.
//
// Later issues add their tasks here (tracking on wq:tracking, ...; SPEC section 3 lists them with
// their budgets).
#include <cstddef>

#include "realtime/sched/Task.hpp"
#include "realtime/time/Time.hpp"

namespace explorb::app::table {

using rt::kNanosPerMilli;
using rt::Trigger;

// Workers, highest priority first. Priorities are SCHED_FIFO levels (used when the OS allows).
inline constexpr rt::WorkerSpec kWorkers[] = {
    // name            prio  cpu  stack
    {"wq:rate_ctrl",     80,   1, 256 * 1024},  // fast periodic control
    {"wq:lp_default",    10,  -1, 512 * 1024},  // low-priority housekeeping and pipelines
};

inline constexpr rt::TaskSpec kTasks[] = {
    // name              worker            trigger            period                budget               prio
    {"motor_control",    "wq:rate_ctrl",   Trigger::Periodic, 10 * kNanosPerMilli,  1 * kNanosPerMilli,  90},
    {"heartbeat",        "wq:lp_default",  Trigger::Periodic, 100 * kNanosPerMilli, 1 * kNanosPerMilli,  20},
    {"demo_producer",    "wq:rate_ctrl",   Trigger::Periodic, 10 * kNanosPerMilli,  1 * kNanosPerMilli,  10},
    {"demo_consumer",    "wq:lp_default",  Trigger::Data,     0,                    5 * kNanosPerMilli,  10},
};

// Queues and pools joining the tasks: capacity and drop policy.
struct QueueSpec {
  const char* name;
  std::size_t capacity;
  const char* dropPolicy;
};
inline constexpr QueueSpec kDemoSamples{"demo_samples", 16, "reject newest when full, counted"};
inline constexpr QueueSpec kDemoPayloadPool{"demo_payload_pool", 24, "drop sample when empty, counted"};

}  // namespace explorb::app::table
