#pragma once
// The fixed set of worker threads of a deployment, built from its task table.
//
// Start-up: construct from the WorkerSpec/TaskSpec tables (validated: unknown worker, duplicate
// name, bad period, table too large are errors), bind() a Runnable to every task, then start():
// one thread per worker is created here and nowhere else. Each worker applies its start-up steps
// (SCHED_FIFO, affinity, stack prefault; refusals become warnings), then loops: dispatch its work
// queue, sleep to the next absolute deadline or until a data trigger wakes it.
// Running: notifier(task) hands producers a TaskNotifier; stats(task) is readable at any time.
// stop() asks every worker to finish its current run and joins them.
// With enableStallWitness() (before start()), start() also creates the stall witness's threads, one
// pinned to each CPU the process may run on (StallWitness.hpp): they count the deadline misses and
// budget overruns that the CPU standing still caused as the machine's.
#include <pthread.h>

#include <array>
#include <atomic>
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <sys/types.h>
#include <vector>

#include "realtime/budget/StallWitness.hpp"
#include "realtime/budget/TaskStats.hpp"
#include "realtime/sched/Task.hpp"
#include "realtime/sched/WakeEvent.hpp"
#include "realtime/sched/WorkQueue.hpp"
#include "realtime/startup/Startup.hpp"
#include "realtime/time/Clock.hpp"

namespace explorb::rt {

class Scheduler;

// Handed to a producer: marks a data-triggered task ready. Cheap to copy; never blocks or allocates.
class TaskNotifier {
 public:
  TaskNotifier() = default;
  void notify() const noexcept {
    if (queue_ != nullptr) queue_->notify(slot_);
  }
  [[nodiscard]] bool valid() const noexcept { return queue_ != nullptr; }

 private:
  friend class Scheduler;
  TaskNotifier(WorkQueue* q, int slot) : queue_(q), slot_(slot) {}
  WorkQueue* queue_{nullptr};
  int slot_{0};
};

class Scheduler {
 public:
  static constexpr std::size_t kMaxWorkers = 8;
  static constexpr std::size_t kMaxTasks = 32;

  struct WorkerReport {
    std::string_view worker;
    std::vector<StepResult> steps;
  };

  // The tables must outlive the scheduler (they are constexpr tables in the deployment).
  // `trigger` times periodic releases and data triggers; budgets always use the monotonic clock.
  Scheduler(std::span<const WorkerSpec> workers, std::span<const TaskSpec> tasks,
            Clock& trigger = MonotonicClock::instance());
  ~Scheduler();
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  // Empty when the tables are consistent; otherwise what is wrong, one entry per problem.
  [[nodiscard]] const std::vector<std::string>& tableErrors() const noexcept { return errors_; }

  // Start-up only. bind() returns false for an unknown task name.
  [[nodiscard]] bool bind(std::string_view task, Runnable& body);
  void setOverrunHook(OverrunHook hook) noexcept;
  // Start-up only, monotonic trigger clock only (stalls are seen on the monotonic clock).
  [[nodiscard]] bool enableStallWitness(const StallWitnessSpec& spec);
  // Creates the worker threads and waits until each has run its start-up steps. Returns an error
  // text (empty on success): table errors, unbound tasks, or a thread the OS would not create.
  [[nodiscard]] std::string start();
  void stop() noexcept;

  // Running.
  [[nodiscard]] std::optional<std::size_t> taskIndex(std::string_view name) const noexcept;
  [[nodiscard]] TaskNotifier notifier(std::string_view task) noexcept;
  [[nodiscard]] std::size_t taskCount() const noexcept { return tasks_.size(); }
  [[nodiscard]] const TaskSpec& task(std::size_t i) const noexcept { return tasks_[i]; }
  [[nodiscard]] const TaskStats& stats(std::size_t i) const noexcept { return stats_[i]; }
  [[nodiscard]] std::size_t workerCount() const noexcept { return workers_.size(); }
  [[nodiscard]] const WorkerSpec& worker(std::size_t i) const noexcept { return workers_[i]; }
  // Kernel thread id of worker i (0 before start), e.g. for per-thread allocation counting.
  [[nodiscard]] pid_t workerThreadId(std::size_t i) const noexcept;
  // Whether any worker thread is running (between start() and stop()). Main thread.
  [[nodiscard]] bool running() const noexcept {
    for (const Worker& w : workerState_) {
      if (w.running) return true;
    }
    return false;
  }
  // The stall witness (null unless enabled): its counters are readable at any time.
  [[nodiscard]] const StallWitness* stallWitness() const noexcept { return witness_.get(); }
  // Its threads, one per CPU watched (0 unless enabled), and their kernel thread ids.
  [[nodiscard]] std::size_t stallWitnessThreads() const noexcept { return witnessCount_; }
  [[nodiscard]] pid_t stallWitnessThreadId(std::size_t i) const noexcept {
    return witnessState_[i].tid.load(std::memory_order_acquire);
  }
  // Start-up step results of every worker and of the stall witnesses (after start()).
  [[nodiscard]] std::vector<WorkerReport> workerReports() const;

 private:
  struct Worker {
    const WorkerSpec* spec{nullptr};
    WorkQueue* queue{nullptr};
    WakeEvent wake;
    pthread_t thread{};
    bool running{false};
    std::atomic<pid_t> tid{0};
    std::atomic<bool> ready{false};
    std::vector<StepResult> steps;  // written by the worker before `ready`, read after
    std::atomic<bool>* go{nullptr};
    Scheduler* owner{nullptr};  // the stall witnesses' only
  };
  static void* threadMain(void* arg) noexcept;
  static void* witnessMain(void* arg) noexcept;
  std::string startThread(Worker& worker, std::string_view name, void* (*main)(void*) noexcept, void* arg);
  static void joinThread(Worker& worker) noexcept;  // wakes it and joins it, if it runs
  static void wakeAll(void* self) noexcept;

  std::span<const WorkerSpec> workers_;
  std::span<const TaskSpec> tasks_;
  Clock& trigger_;
  std::vector<std::string> errors_;
  std::array<Worker, kMaxWorkers> workerState_{};
  std::unique_ptr<StallWitness> witness_;
  std::array<WorkerSpec, StallWitness::kMaxCpus> witnessWorker_{};
  std::array<Worker, StallWitness::kMaxCpus> witnessState_{};
  std::size_t witnessCount_{0};
  std::atomic<bool> witnessStop_{false};
  std::vector<std::unique_ptr<WorkQueue>> queues_;
  std::unique_ptr<TaskStats[]> stats_;
  std::array<Runnable*, kMaxTasks> bodies_{};
  std::array<int, kMaxTasks> taskWorker_{};
  std::array<int, kMaxTasks> taskSlot_{};
  std::atomic<bool> go_{false};
  bool started_{false};
};

}  // namespace explorb::rt
