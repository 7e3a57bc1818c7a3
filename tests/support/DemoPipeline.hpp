#pragma once
// A two-task pipeline that exercises the real-time core the way sensor pipelines do (a test of
// realtime/, tests/unit/RtPipelineTest.cpp; it was in the robot's task table before issue 21): a periodic
// producer fills large payloads taken from a preallocated pool and hands them over an SPSC queue to
// a data-triggered consumer, which verifies and returns them. Nothing is allocated per sample.
//
// Each payload carries its sequence number and a checksum of its pattern, so the consumer can
// prove that every sample arrived intact and in order, with gaps only where drops were counted.
#include <atomic>
#include <cstdint>
#include <vector>

#include "realtime/queues/ObjectPool.hpp"
#include "realtime/queues/SpscQueue.hpp"
#include "realtime/sched/Scheduler.hpp"
#include "realtime/sched/Task.hpp"

namespace explorb::test {

struct DemoPayload {
  explicit DemoPayload(std::size_t bytes) : data(bytes) {}
  std::uint64_t sequence{0};
  std::uint64_t checksum{0};
  std::vector<std::uint8_t> data;  // sized once at start-up
};

using DemoPool = rt::ObjectPool<DemoPayload>;
using DemoQueue = rt::SpscQueue<rt::PoolPtr<DemoPayload>>;

// Fills `p` with the pattern of `sequence` and stores its checksum.
void fillPayload(DemoPayload& p, std::uint64_t sequence) noexcept;
// True when `p`'s data matches its checksum.
[[nodiscard]] bool payloadIntact(const DemoPayload& p) noexcept;

class DemoProducerTask final : public rt::Runnable {
 public:
  DemoProducerTask(DemoPool& pool, DemoQueue& out, rt::TaskNotifier consumer)
      : pool_(pool), out_(out), consumer_(consumer) {}
  void run(const rt::TaskContext& ctx) noexcept override;

  [[nodiscard]] std::uint64_t produced() const noexcept { return produced_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  DemoPool& pool_;
  DemoQueue& out_;
  rt::TaskNotifier consumer_;
  std::uint64_t next_{0};
  std::atomic<std::uint64_t> produced_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

class DemoConsumerTask final : public rt::Runnable {
 public:
  explicit DemoConsumerTask(DemoQueue& in) : in_(in) {}
  void run(const rt::TaskContext& ctx) noexcept override;

  [[nodiscard]] std::uint64_t consumed() const noexcept { return consumed_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t corrupt() const noexcept { return corrupt_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t outOfOrder() const noexcept { return outOfOrder_.load(std::memory_order_relaxed); }

 private:
  DemoQueue& in_;
  std::uint64_t expectedNext_{0};
  std::atomic<std::uint64_t> consumed_{0};
  std::atomic<std::uint64_t> corrupt_{0};
  std::atomic<std::uint64_t> outOfOrder_{0};
};

}  // namespace explorb::test
