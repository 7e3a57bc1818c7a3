#include "tests/support/DemoPipeline.hpp"

namespace explorb::test {
namespace {

// FNV-1a over the bytes: cheap, and any corruption of a byte changes it.
std::uint64_t fnv1a(const std::vector<std::uint8_t>& bytes) noexcept {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::uint8_t b : bytes) h = (h ^ b) * 1099511628211ULL;
  return h;
}

}  // namespace

void fillPayload(DemoPayload& p, std::uint64_t sequence) noexcept {
  p.sequence = sequence;
  auto x = static_cast<std::uint8_t>(sequence * 31U + 7U);
  for (auto& b : p.data) b = x += 13U;
  p.checksum = fnv1a(p.data);
}

bool payloadIntact(const DemoPayload& p) noexcept { return fnv1a(p.data) == p.checksum; }

void DemoProducerTask::run(const rt::TaskContext&) noexcept {
  const std::uint64_t sequence = next_++;
  produced_.fetch_add(1, std::memory_order_relaxed);
  rt::PoolPtr<DemoPayload> payload = pool_.acquire();
  if (!payload) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  fillPayload(*payload, sequence);
  if (!out_.try_push(std::move(payload))) {
    dropped_.fetch_add(1, std::memory_order_relaxed);  // payload returns to the pool here
    return;
  }
  consumer_.notify();
}

void DemoConsumerTask::run(const rt::TaskContext&) noexcept {
  while (rt::PoolPtr<DemoPayload>* front = in_.front()) {
    const DemoPayload& p = **front;
    if (!payloadIntact(p)) corrupt_.fetch_add(1, std::memory_order_relaxed);
    if (p.sequence < expectedNext_) outOfOrder_.fetch_add(1, std::memory_order_relaxed);
    expectedNext_ = p.sequence + 1;
    consumed_.fetch_add(1, std::memory_order_relaxed);
    in_.pop();  // destroys the handle: the payload goes back to the pool
  }
}

}  // namespace explorb::test
