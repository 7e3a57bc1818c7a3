#include "realtime/sched/Scheduler.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <thread>

namespace explorb::rt {

Scheduler::Scheduler(std::span<const WorkerSpec> workers, std::span<const TaskSpec> tasks, Clock& trigger)
    : workers_(workers), tasks_(tasks), trigger_(trigger) {
  if (workers.empty()) errors_.push_back("the task table declares no workers");
  if (workers.size() > kMaxWorkers) {
    errors_.push_back("the task table declares " + std::to_string(workers.size()) + " workers; at most " +
                      std::to_string(kMaxWorkers) + " are supported");
  }
  if (tasks.size() > kMaxTasks) {
    errors_.push_back("the task table declares " + std::to_string(tasks.size()) + " tasks; at most " +
                      std::to_string(kMaxTasks) + " are supported");
  }
  if (!errors_.empty()) return;

  for (std::size_t w = 0; w < workers.size(); ++w) {
    for (std::size_t v = 0; v < w; ++v) {
      if (workers[v].name == workers[w].name) {
        errors_.push_back("worker '" + std::string(workers[w].name) + "' is declared twice");
      }
    }
    if (workers[w].priority < 0 || workers[w].priority > 99) {
      errors_.push_back("worker '" + std::string(workers[w].name) + "': priority " +
                        std::to_string(workers[w].priority) + " is outside 0..99");
    }
    queues_.push_back(std::make_unique<WorkQueue>(trigger, MonotonicClock::instance()));
    workerState_[w].spec = &workers[w];
    workerState_[w].queue = queues_.back().get();
    workerState_[w].go = &go_;
    queues_.back()->setWakeEvent(&workerState_[w].wake);
  }

  stats_ = std::make_unique<TaskStats[]>(tasks.size());
  std::array<int, kMaxWorkers> perWorker{};
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const TaskSpec& spec = tasks[t];
    const std::string name(spec.name);
    for (std::size_t u = 0; u < t; ++u) {
      if (tasks[u].name == spec.name) errors_.push_back("task '" + name + "' is declared twice");
    }
    taskWorker_[t] = -1;
    for (std::size_t w = 0; w < workers.size(); ++w) {
      if (workers[w].name == spec.worker) taskWorker_[t] = static_cast<int>(w);
    }
    if (taskWorker_[t] < 0) {
      errors_.push_back("task '" + name + "' runs on worker '" + std::string(spec.worker) +
                        "', which the table does not declare");
      continue;
    }
    // Slots are assigned in table order, exactly as start() adds the tasks to their queues.
    const int slot = perWorker[static_cast<std::size_t>(taskWorker_[t])]++;
    if (slot >= static_cast<int>(WorkQueue::kMaxTasks)) {
      errors_.push_back("worker '" + std::string(spec.worker) + "' has more than " +
                        std::to_string(WorkQueue::kMaxTasks) + " tasks");
    }
    taskSlot_[t] = slot;
    if (spec.trigger == Trigger::Periodic && spec.period <= 0) {
      errors_.push_back("periodic task '" + name + "' needs a period > 0");
    }
    if (spec.trigger == Trigger::Data && spec.period != 0) {
      errors_.push_back("data-triggered task '" + name + "' must have period 0");
    }
    if (spec.budget < 0) errors_.push_back("task '" + name + "' has a negative budget");
  }
}

Scheduler::~Scheduler() { stop(); }

std::optional<std::size_t> Scheduler::taskIndex(std::string_view name) const noexcept {
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    if (tasks_[t].name == name) return t;
  }
  return std::nullopt;
}

bool Scheduler::bind(std::string_view task, Runnable& body) {
  const auto t = taskIndex(task);
  if (!t || started_) return false;
  bodies_[*t] = &body;
  return true;
}

void Scheduler::setOverrunHook(OverrunHook hook) noexcept {
  for (auto& q : queues_) q->setOverrunHook(hook);
}

TaskNotifier Scheduler::notifier(std::string_view task) noexcept {
  const auto t = taskIndex(task);
  if (!t || !errors_.empty() || tasks_[*t].trigger != Trigger::Data) return {};
  return TaskNotifier(queues_[static_cast<std::size_t>(taskWorker_[*t])].get(), taskSlot_[*t]);
}

pid_t Scheduler::workerThreadId(std::size_t i) const noexcept {
  return workerState_[i].tid.load(std::memory_order_acquire);
}

std::vector<Scheduler::WorkerReport> Scheduler::workerReports() const {
  std::vector<WorkerReport> out;
  for (std::size_t w = 0; w < workers_.size(); ++w) {
    const Worker& worker = workerState_[w];
    if (worker.ready.load(std::memory_order_acquire)) out.push_back({worker.spec->name, worker.steps});
  }
  for (std::size_t i = 0; i < witnessCount_; ++i) {
    const Worker& w = witnessState_[i];
    if (w.ready.load(std::memory_order_acquire)) out.push_back({w.spec->name, w.steps});
  }
  return out;
}

void Scheduler::wakeAll(void* self) noexcept {
  auto* s = static_cast<Scheduler*>(self);
  for (std::size_t w = 0; w < s->workers_.size(); ++w) s->workerState_[w].wake.notify();
}

std::string Scheduler::start() {
  if (started_) return "the scheduler is already started";
  if (!errors_.empty()) return "task table: " + errors_.front();
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    if (bodies_[t] == nullptr) return "task '" + std::string(tasks_[t].name) + "' has no body bound";
  }
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    queues_[static_cast<std::size_t>(taskWorker_[t])]->add(tasks_[t], *bodies_[t], stats_[t]);
  }
  // A simulation clock wakes every worker when it advances (ROS use_sim_time).
  if (!trigger_.addWakeHook(&Scheduler::wakeAll, this)) return "the trigger clock's wake-hook table is full";

  for (std::size_t w = 0; w < workers_.size(); ++w) {
    Worker& worker = workerState_[w];
    if (std::string e = startThread(worker, worker.spec->name, &Scheduler::threadMain, &worker); !e.empty()) {
      stop();
      return e;
    }
  }
  for (std::size_t i = 0; i < witnessCount_; ++i) {
    Worker& w = witnessState_[i];
    if (std::string e = startThread(w, w.spec->name, &Scheduler::witnessMain, &w); !e.empty()) {
      stop();
      return e;
    }
  }
  for (std::size_t w = 0; w < workers_.size(); ++w) {
    while (!workerState_[w].ready.load(std::memory_order_acquire)) std::this_thread::yield();
  }
  for (std::size_t i = 0; i < witnessCount_; ++i) {
    while (!witnessState_[i].ready.load(std::memory_order_acquire)) std::this_thread::yield();
  }
  // Every worker is ready: release the first periods together, a millisecond from now.
  const Nanos t0 = trigger_.now() + kNanosPerMilli;
  for (auto& q : queues_) q->start(t0);
  go_.store(true, std::memory_order_release);
  for (std::size_t w = 0; w < workers_.size(); ++w) workerState_[w].wake.notify();
  started_ = true;
  return {};
}

std::string Scheduler::startThread(Worker& worker, std::string_view name, void* (*main)(void*) noexcept, void* arg) {
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  int err = pthread_attr_setstacksize(&attr, worker.spec->stackBytes);
  if (err == 0) err = pthread_create(&worker.thread, &attr, main, arg);
  pthread_attr_destroy(&attr);
  if (err != 0) return "could not create thread '" + std::string(name) + "': " + std::strerror(err);
  worker.running = true;
  // Thread names are limited to 15 characters.
  const std::string shortName(name.substr(0, 15));
  pthread_setname_np(worker.thread, shortName.c_str());
  return {};
}

bool Scheduler::enableStallWitness(const StallWitnessSpec& spec) {
  if (started_ || witness_ != nullptr || !errors_.empty() || !trigger_.isMonotonic() || spec.period <= 0) return false;
  // One witness per CPU this process may run on (thread names are at most 15 characters).
  static constexpr std::string_view kNames[StallWitness::kMaxCpus] = {
      "stall_witness:0", "stall_witness:1", "stall_witness:2", "stall_witness:3",
      "stall_witness:4", "stall_witness:5", "stall_witness:6", "stall_witness:7"};
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return false;
  for (int cpu = 0; cpu < StallWitness::kMaxCpus; ++cpu) {
    if (!CPU_ISSET(static_cast<unsigned>(cpu), &allowed)) continue;
    witnessWorker_[witnessCount_] = {kNames[cpu], spec.priority, cpu, 64 * 1024};
    witnessState_[witnessCount_].spec = &witnessWorker_[witnessCount_];
    witnessState_[witnessCount_].owner = this;
    ++witnessCount_;
  }
  if (witnessCount_ == 0) return false;
  witness_ = std::make_unique<StallWitness>(std::span<TaskStats>(stats_.get(), tasks_.size()), spec);
  return true;
}

void Scheduler::stop() noexcept {
  witnessStop_.store(true, std::memory_order_release);
  for (std::size_t i = 0; i < witnessCount_; ++i) joinThread(witnessState_[i]);
  for (auto& q : queues_) q->requestStop();
  go_.store(true, std::memory_order_release);  // a worker still waiting to go sees the stop
  for (std::size_t w = 0; w < workers_.size() && w < kMaxWorkers; ++w) joinThread(workerState_[w]);
}

void Scheduler::joinThread(Worker& worker) noexcept {
  if (!worker.running) return;
  worker.wake.notify();
  pthread_join(worker.thread, nullptr);
  worker.running = false;
}

namespace {

// The calling thread's run delay (ns it waited runnable) from /proc/thread-self/schedstat
// ("<run ns> <run delay ns> <timeslices>").
Nanos runDelay(int fd) noexcept {
  if (fd < 0) return 0;
  char text[96];
  const ssize_t n = pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return 0;
  text[n] = '\0';
  char* rest = nullptr;
  std::strtoll(text, &rest, 10);
  return static_cast<Nanos>(std::strtoll(rest, nullptr, 10));
}

}  // namespace

void* Scheduler::witnessMain(void* arg) noexcept {
  Worker& self = *static_cast<Worker*>(arg);
  Scheduler& s = *self.owner;
  const int cpu = self.spec->cpu;
  const bool sweeper = &self == &s.witnessState_[0];  // TaskStats' late runs have one reader
  self.tid.store(static_cast<pid_t>(syscall(SYS_gettid)), std::memory_order_release);
  const int fd = open("/proc/thread-self/schedstat", O_RDONLY | O_CLOEXEC);
  bool pinned = false;
  try {
    self.steps.push_back(setRealtimePriority(self.spec->priority));
    self.steps.push_back(setCpuAffinity(cpu));
    pinned = self.steps.back().ok;
    if (!pinned) self.steps.back().message += ": this CPU's stalls are not watched";
    self.steps.push_back(fd >= 0 ? StepResult{"run delay", true,
                                              "read from /proc/thread-self/schedstat: the guest's own "
                                              "scheduling delays are not taken for stalls"}
                                 : StepResult{"run delay", false,
                                              "no /proc/thread-self/schedstat: the witness stays off "
                                              "(it could not tell the guest's delays from stalls)"});
  } catch (...) {
  }
  self.ready.store(true, std::memory_order_release);
  StallWitness& witness = *s.witness_;
  const Nanos period = witness.spec().period;
  Nanos delay = runDelay(fd);
  Nanos due = monotonicNow() + period;
  const bool idle = fd < 0 || (!pinned && !sweeper);
  while (idle && !s.witnessStop_.load(std::memory_order_acquire)) self.wake.waitUntil(kNever);
  while (!s.witnessStop_.load(std::memory_order_acquire)) {
    self.wake.waitUntil(due);
    const Nanos woke = monotonicNow();
    const Nanos nowDelay = runDelay(fd);
    if (pinned) witness.observe(cpu, due, woke, nowDelay - delay);
    if (sweeper) witness.sweep(woke);
    delay = nowDelay;
    due = std::max(due + period, woke + period / 2);
  }
  if (fd >= 0) close(fd);
  return nullptr;
}

void* Scheduler::threadMain(void* arg) noexcept {
  auto& worker = *static_cast<Worker*>(arg);
  worker.tid.store(static_cast<pid_t>(syscall(SYS_gettid)), std::memory_order_release);
  try {
    worker.steps.push_back(setRealtimePriority(worker.spec->priority));
    worker.steps.push_back(setCpuAffinity(worker.spec->cpu));
    // Touch most of the stack now so that no run page-faults on it; leave room for this frame.
    worker.steps.push_back(prefaultStack(worker.spec->stackBytes / 2));
  } catch (...) {
    // Reports are start-up conveniences; running on without them beats dying.
  }
  worker.ready.store(true, std::memory_order_release);
  while (!worker.go->load(std::memory_order_acquire)) worker.wake.waitUntil(kNever);

  WorkQueue& queue = *worker.queue;
  const bool monotonic = queue.triggerClock().isMonotonic();
  while (!queue.stopRequested()) {
    const Nanos next = queue.dispatch();
    if (queue.stopRequested()) break;
    // On the monotonic clock, sleep to the absolute deadline. On a simulation clock the deadline
    // is in sim time: the clock's wake hook wakes us on every advance; the timeout is a safety net.
    worker.wake.waitUntil(monotonic ? next : monotonicNow() + 50 * kNanosPerMilli);
  }
  return nullptr;
}

}  // namespace explorb::rt
