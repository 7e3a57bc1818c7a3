#include "realtime/queues/MpmcQueue.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "tests/support/AllocCounter.hpp"
#include "tests/unit/Counted.hpp"

namespace explorb::rt {
namespace {

using test::Counted;

TEST(MpmcQueue, CapacityRoundsUpToPowerOfTwo) {
  EXPECT_EQ(MpmcQueue<int>(5).capacity(), 8u);
  EXPECT_EQ(MpmcQueue<int>(8).capacity(), 8u);
  EXPECT_EQ(MpmcQueue<int>(1).capacity(), 2u);
}

TEST(MpmcQueue, FifoFullAndEmpty) {
  MpmcQueue<int> q(4);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(q.try_push(i));
  EXPECT_FALSE(q.try_push(99));
  EXPECT_EQ(q.size_approx(), 4u);
  for (int i = 0; i < 4; ++i) {
    int out = -1;
    ASSERT_TRUE(q.try_pop(out));
    EXPECT_EQ(out, i);
  }
  int out = -1;
  EXPECT_FALSE(q.try_pop(out));
}

TEST(MpmcQueue, ConstructionsAndDestructionsBalance) {
  Counted::reset();
  {
    MpmcQueue<Counted> q(8);
    EXPECT_EQ(Counted::live, 0) << "cells hold raw storage, not default-constructed elements";
    for (std::uint64_t i = 0; i < 6; ++i) ASSERT_TRUE(q.try_emplace(i));
    Counted out;
    ASSERT_TRUE(q.try_pop(out));
    EXPECT_EQ(out.value, 0u);
    EXPECT_EQ(Counted::live, 6);  // five inside + out
  }
  EXPECT_EQ(Counted::live, 0);
}

TEST(MpmcQueue, NoAllocationAfterConstruction) {
  MpmcQueue<std::uint64_t> q(64);
  test::AllocationScope scope;
  for (std::uint64_t i = 0; i < 10000; ++i) {
    ASSERT_TRUE(q.try_push(i));
    std::uint64_t out = 0;
    ASSERT_TRUE(q.try_pop(out));
  }
  EXPECT_EQ(scope.count(), 0u);
}

// Every item is received exactly once, and each consumer sees each producer's items in order.
TEST(MpmcQueue, ManyProducersManyConsumers) {
  constexpr int kProducers = 3;
  constexpr int kConsumers = 3;
  constexpr std::uint64_t kPerProducer = 50000;
  MpmcQueue<std::uint64_t> q(64);
  std::vector<std::atomic<int>> seen(kProducers * kPerProducer);
  std::atomic<std::uint64_t> received{0};
  std::atomic<bool> orderBroken{false};

  std::vector<std::thread> threads;
  for (int p = 0; p < kProducers; ++p) {
    threads.emplace_back([&, p] {
      for (std::uint64_t i = 0; i < kPerProducer;) {
        if (q.try_push(static_cast<std::uint64_t>(p) * kPerProducer + i)) ++i;
      }
    });
  }
  for (int c = 0; c < kConsumers; ++c) {
    threads.emplace_back([&] {
      std::vector<std::int64_t> last(kProducers, -1);
      while (received.load() < kProducers * kPerProducer) {
        std::uint64_t v = 0;
        if (!q.try_pop(v)) continue;
        const auto producer = static_cast<std::size_t>(v / kPerProducer);
        const auto index = static_cast<std::int64_t>(v % kPerProducer);
        if (index <= last[producer]) orderBroken = true;
        last[producer] = index;
        seen[v].fetch_add(1);
        received.fetch_add(1);
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_FALSE(orderBroken);
  for (std::size_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i].load(), 1) << "item " << i;
}

}  // namespace
}  // namespace explorb::rt
