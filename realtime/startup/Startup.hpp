#pragma once
// Start-up steps that separate start-up from running (ros2 realtime_support / rttest): lock memory,
// keep freed memory in the process, prefault heap and stack, real-time priority and CPU affinity.
// Each step returns ok or a warning with the OS's reason; most machines (CI's included) refuse some
// of them, and the program goes on degraded rather than failing.
#include <cstddef>
#include <string>
#include <vector>

namespace explorb::rt {

struct StepResult {
  std::string step;  // e.g. "mlockall", "SCHED_FIFO 80 on wq:rate_ctrl"
  bool ok{false};
  std::string message;  // what happened, or why the OS refused and what that means
};

struct ProcessSetup {
  bool lockMemory{true};
  std::size_t prefaultHeapBytes{64u << 20};
  bool holdCpuLatency{true};  // PM QoS: keep CPUs out of deep idle states while the process runs
};

// Process-wide steps, run once on the main thread before the workers start.
std::vector<StepResult> setupProcess(const ProcessSetup& setup);

// Per-thread steps, run by each worker on itself before its loop.
StepResult setRealtimePriority(int priority);  // priority 0 = leave SCHED_OTHER
StepResult setCpuAffinity(int cpu);            // cpu -1 = leave unpinned
StepResult prefaultStack(std::size_t bytes);

}  // namespace explorb::rt
