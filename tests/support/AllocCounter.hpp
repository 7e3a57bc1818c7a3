#pragma once
// Counts heap allocations per thread, for tests that prove a real-time path allocates nothing
// after start-up. Linking explorb_test_alloc_counter replaces the global operator new/delete
// (every form) with counting versions that forward to malloc/free; counts are kept per kernel
// thread id in a fixed table, so one thread can read another's count (e.g. a worker's).
// Covers every C++ allocation (containers, std::function, shared_ptr, strings); direct calls to
// malloc from C code are not counted.
#include <sys/types.h>

#include <cstdint>

namespace explorb::test {

// Allocations made so far by the calling thread / by the thread with kernel id `tid`
// (0 if that thread never allocated).
std::uint64_t allocationsOfThisThread() noexcept;
std::uint64_t allocationsOfThread(pid_t tid) noexcept;

// Counts the calling thread's allocations between construction and count().
class AllocationScope {
 public:
  AllocationScope() noexcept : start_(allocationsOfThisThread()) {}
  [[nodiscard]] std::uint64_t count() const noexcept { return allocationsOfThisThread() - start_; }

 private:
  std::uint64_t start_;
};

}  // namespace explorb::test
