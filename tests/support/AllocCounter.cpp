#include "tests/support/AllocCounter.hpp"

#include <sys/syscall.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace explorb::test {
namespace {

struct Slot {
  std::atomic<pid_t> tid{0};
  std::atomic<std::uint64_t> allocations{0};
};
constexpr std::size_t kSlots = 1024;
std::array<Slot, kSlots> g_slots;
thread_local Slot* t_slot = nullptr;  // trivially destructible: no allocation to set up

Slot* slotOf(pid_t tid, bool claim) noexcept {
  for (auto& s : g_slots) {
    pid_t current = s.tid.load(std::memory_order_acquire);
    if (current == tid) return &s;
    if (current == 0) {
      if (!claim) return nullptr;
      if (s.tid.compare_exchange_strong(current, tid, std::memory_order_acq_rel) || current == tid) return &s;
    }
  }
  return nullptr;  // table full: stop counting rather than crash
}

void countOne() noexcept {
  if (t_slot == nullptr) {
    // Kernel thread ids are reused after a thread exits; a reused slot keeps counting upward,
    // which only matters to tests that compare two readings of the same live thread.
    t_slot = slotOf(static_cast<pid_t>(syscall(SYS_gettid)), true);
    if (t_slot == nullptr) return;
  }
  t_slot->allocations.fetch_add(1, std::memory_order_relaxed);
}

void* allocate(std::size_t n, std::size_t align, bool nothrow) {
  countOne();
  if (n == 0) n = 1;
  void* p =
      align <= alignof(std::max_align_t) ? std::malloc(n) : std::aligned_alloc(align, (n + align - 1) / align * align);
  if (p == nullptr && !nothrow) throw std::bad_alloc();
  return p;
}

}  // namespace

std::uint64_t allocationsOfThisThread() noexcept {
  return allocationsOfThread(static_cast<pid_t>(syscall(SYS_gettid)));
}

std::uint64_t allocationsOfThread(pid_t tid) noexcept {
  const Slot* s = slotOf(tid, false);
  return s == nullptr ? 0 : s->allocations.load(std::memory_order_relaxed);
}

}  // namespace explorb::test

using explorb::test::allocate;

void* operator new(std::size_t n) { return allocate(n, 0, false); }
void* operator new[](std::size_t n) { return allocate(n, 0, false); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return allocate(n, 0, true); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return allocate(n, 0, true); }
void* operator new(std::size_t n, std::align_val_t a) { return allocate(n, static_cast<std::size_t>(a), false); }
void* operator new[](std::size_t n, std::align_val_t a) { return allocate(n, static_cast<std::size_t>(a), false); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, static_cast<std::size_t>(a), true);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, static_cast<std::size_t>(a), true);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
