#pragma once
// What a deployment declares (workers and tasks) and what a task implements (Runnable).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "realtime/time/Time.hpp"

namespace explorb::rt {

enum class Trigger : std::uint8_t {
  Periodic,  // released at start + i * period (absolute deadlines)
  Data,      // released when a producer notifies it (an item arrived on its input queue)
};

// One worker thread serving one work queue (PX4: wq:rate_ctrl, wq:lp_default, ...).
struct WorkerSpec {
  std::string_view name;
  int priority{0};  // SCHED_FIFO priority 1..99 when the OS allows it; 0 = SCHED_OTHER
  int cpu{-1};      // CPU to pin to, -1 = no affinity
  std::size_t stackBytes{256 * 1024};
};

struct TaskSpec {
  std::string_view name;
  std::string_view worker;  // WorkerSpec::name of the work queue that runs it
  Trigger trigger{Trigger::Periodic};
  Nanos period{0};  // periodic tasks: release period; data tasks: 0
  Nanos budget{0};  // execution-time budget (wall time on the monotonic clock); 0 = none
  int priority{0};  // order within its work queue: higher runs first when both are ready
};

// Passed to every run.
struct TaskContext {
  Nanos now;      // trigger-clock time when the run started
  Nanos release;  // periodic: the release this run serves; data: when the first pending notify came
};

// A task's body. Runs on its worker thread; must not throw and must not block.
class Runnable {
 public:
  virtual ~Runnable() = default;
  virtual void run(const TaskContext& ctx) noexcept = 0;
};

}  // namespace explorb::rt
