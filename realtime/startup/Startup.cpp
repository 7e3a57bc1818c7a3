#include "realtime/startup/Startup.hpp"

#include <fcntl.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <alloca.h>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace explorb::rt {
namespace {

std::string errnoText(int err) { return std::string(std::strerror(err)); }

StepResult lockMemory() {
  StepResult r{"mlockall(MCL_CURRENT|MCL_FUTURE)", false, {}};
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.ok = true;
    r.message = "all current and future pages locked in RAM";
  } else {
    const int err = errno;
    rlimit lim{};
    getrlimit(RLIMIT_MEMLOCK, &lim);
    r.message = "refused (" + errnoText(err) + ", RLIMIT_MEMLOCK " +
                (lim.rlim_cur == RLIM_INFINITY ? std::string("unlimited") : std::to_string(lim.rlim_cur) + " B") +
                "): pages may be swapped out; grant CAP_IPC_LOCK or raise memlock";
  }
  return r;
}

StepResult keepFreedMemory() {
  StepResult r{"mallopt(no trim, no mmap)", false, {}};
  // Freed memory stays in the heap (no trim) and large blocks come from the prefaulted heap
  // (no mmap), so a free() on one path never makes a later malloc() page-fault.
  const bool trim = mallopt(M_TRIM_THRESHOLD, -1) == 1;
  const bool mmapOff = mallopt(M_MMAP_MAX, 0) == 1;
  r.ok = trim && mmapOff;
  r.message = r.ok ? "malloc trimming and mmap-backed allocations off" : "mallopt refused";
  return r;
}

StepResult prefaultHeap(std::size_t bytes) {
  StepResult r{"prefault heap " + std::to_string(bytes >> 20) + " MiB", false, {}};
  if (bytes == 0) {
    r.ok = true;
    r.message = "skipped (0 bytes configured)";
    return r;
  }
  auto* block = static_cast<volatile char*>(std::malloc(bytes));
  if (block == nullptr) {
    r.message = "malloc of the prefault block failed";
    return r;
  }
  const long page = sysconf(_SC_PAGESIZE);
  for (std::size_t i = 0; i < bytes; i += static_cast<std::size_t>(page)) block[i] = 0;
  std::free(const_cast<char*>(block));
  r.ok = true;
  r.message = "touched and returned to the (untrimmed) heap";
  return r;
}

// cyclictest's trick: while /dev/cpu_dma_latency is held open with 0 written to it, the kernel
// keeps every CPU out of idle states with an exit latency, so a timer wake-up does not first wait
// for a core (or, in a VM, a halted vCPU) to come back. Released when the process exits.
StepResult holdCpuLatency() {
  StepResult r{"PM QoS cpu_dma_latency 0 us", false, {}};
  static int fd = -1;
  if (fd < 0) fd = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    r.message = "refused (" + errnoText(errno) + "): CPUs may sleep in deep idle states; wake-ups are later";
    return r;
  }
  const std::int32_t zero = 0;
  if (write(fd, &zero, sizeof zero) != static_cast<ssize_t>(sizeof zero)) {
    r.message = "write refused (" + errnoText(errno) + "): CPUs may sleep in deep idle states";
    return r;
  }
  r.ok = true;
  r.message = "CPUs kept out of deep idle states while explorb runs";
  return r;
}

}  // namespace

std::vector<StepResult> setupProcess(const ProcessSetup& setup) {
  std::vector<StepResult> out;
  out.push_back(keepFreedMemory());
  if (setup.lockMemory) {
    out.push_back(lockMemory());
  } else {
    out.push_back({"mlockall", true, "skipped (realtime.lock_memory: false)"});
  }
  out.push_back(prefaultHeap(setup.prefaultHeapBytes));
  if (setup.holdCpuLatency) out.push_back(holdCpuLatency());
  return out;
}

StepResult setRealtimePriority(int priority) {
  StepResult r{"SCHED_FIFO " + std::to_string(priority), false, {}};
  if (priority <= 0) {
    r.step = "SCHED_OTHER";
    r.ok = true;
    r.message = "normal time-sharing (priority 0 in the task table)";
    return r;
  }
  sched_param param{};
  param.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (err == 0) {
    r.ok = true;
    r.message = "real-time FIFO scheduling";
  } else {
    r.message = "refused (" + errnoText(err) +
                "): runs SCHED_OTHER; grant CAP_SYS_NICE or an rtprio limit for real-time guarantees";
  }
  return r;
}

StepResult setCpuAffinity(int cpu) {
  StepResult r{"affinity cpu " + std::to_string(cpu), false, {}};
  if (cpu < 0) {
    r.step = "affinity";
    r.ok = true;
    r.message = "unpinned (cpu -1 in the task table)";
    return r;
  }
  const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  if (cpu >= cpus) {
    r.message = "refused: the machine has " + std::to_string(cpus) + " CPUs; runs unpinned";
    return r;
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<unsigned>(cpu), &set);
  const int err = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
  if (err == 0) {
    r.ok = true;
    r.message = "pinned";
  } else {
    r.message = "refused (" + errnoText(err) + "): runs unpinned";
  }
  return r;
}

StepResult prefaultStack(std::size_t bytes) {
  StepResult r{"prefault stack " + std::to_string(bytes >> 10) + " KiB", true, "touched"};
  // Never touch past the end of this thread's stack: glibc carves static TLS out of the same
  // mapping (large under sanitizers), so the usable part is smaller than the requested size.
  pthread_attr_t attr;
  void* low = nullptr;
  std::size_t size = 0;
  if (pthread_getattr_np(pthread_self(), &attr) == 0) {
    pthread_attr_getstack(&attr, &low, &size);
    pthread_attr_destroy(&attr);
    const char marker = 0;
    const auto used =
        static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(&marker) - reinterpret_cast<std::uintptr_t>(low));
    constexpr std::size_t kMargin = 32 * 1024;  // this frame, the callees, signal delivery
    const std::size_t usable = used > kMargin ? used - kMargin : 0;
    if (bytes > usable) {
      bytes = usable;
      r.step = "prefault stack " + std::to_string(bytes >> 10) + " KiB";
      r.message = "touched all the stack left below this frame";
    }
  }
  auto* stack = static_cast<volatile char*>(alloca(bytes));
  const long page = sysconf(_SC_PAGESIZE);
  for (std::size_t i = 0; i < bytes; i += static_cast<std::size_t>(page)) stack[i] = 0;
  return r;
}

}  // namespace explorb::rt
