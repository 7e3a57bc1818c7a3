#pragma once
// Benchmarks measure "on one core": this pins the calling process to the CPU it runs on (or the
// first one it may use). Returns that CPU, or -1 when the OS refused.
#include <sched.h>

namespace explorb::test {

inline int pinToOneCore() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return -1;
  int cpu = sched_getcpu();
  if (cpu < 0 || !CPU_ISSET(cpu, &allowed)) {
    cpu = -1;
    for (int c = 0; c < CPU_SETSIZE && cpu < 0; ++c) cpu = CPU_ISSET(c, &allowed) ? c : -1;
  }
  if (cpu < 0) return -1;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(cpu, &one);
  return sched_setaffinity(0, sizeof one, &one) == 0 ? cpu : -1;
}

}  // namespace explorb::test
