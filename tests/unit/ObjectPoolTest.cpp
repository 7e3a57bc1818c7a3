#include "realtime/queues/ObjectPool.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "realtime/queues/SpscQueue.hpp"
#include "tests/support/AllocCounter.hpp"
#include "tests/unit/Counted.hpp"

namespace explorb::rt {
namespace {

using test::Counted;

TEST(ObjectPool, ConstructsEverythingUpFrontAndReusesIt) {
  Counted::reset();
  {
    ObjectPool<Counted> pool(4, std::uint64_t{7});
    EXPECT_EQ(Counted::constructed, 4);
    {
      std::vector<PoolPtr<Counted>> held;
      for (int i = 0; i < 4; ++i) {
        held.push_back(pool.acquire());
        ASSERT_TRUE(held.back());
        EXPECT_EQ(held.back()->value, 7u);
      }
      EXPECT_EQ(pool.available(), 0u);
      PoolPtr<Counted> none = pool.acquire();
      EXPECT_FALSE(none) << "an exhausted pool hands out an empty handle";
      EXPECT_EQ(pool.exhausted(), 1u);
    }
    EXPECT_EQ(pool.available(), 4u) << "destroying handles returns the objects";
    EXPECT_EQ(Counted::constructed, 4) << "acquire never constructs";
  }
  EXPECT_EQ(Counted::live, 0);
}

TEST(ObjectPool, HandlesMoveThroughQueues) {
  ObjectPool<std::vector<int>> pool(2, std::size_t{1000});
  SpscQueue<PoolPtr<std::vector<int>>> q(2);
  {
    PoolPtr<std::vector<int>> p = pool.acquire();
    (*p)[0] = 42;
    ASSERT_TRUE(q.try_push(std::move(p)));
    EXPECT_FALSE(p);
  }
  EXPECT_EQ(pool.available(), 1u) << "the queued handle still owns its object";
  PoolPtr<std::vector<int>> out;
  ASSERT_TRUE(q.try_pop(out));
  EXPECT_EQ((*out)[0], 42);
  out.reset();
  EXPECT_EQ(pool.available(), 2u);
}

TEST(ObjectPool, NoAllocationOnAcquireAndRelease) {
  ObjectPool<std::vector<std::uint8_t>> pool(8, std::size_t{1 << 16});
  test::AllocationScope scope;
  for (int i = 0; i < 10000; ++i) {
    PoolPtr<std::vector<std::uint8_t>> p = pool.acquire();
    ASSERT_TRUE(p);
    (*p)[static_cast<std::size_t>(i)] = 1;
  }
  EXPECT_EQ(scope.count(), 0u);
}

TEST(ObjectPool, ConcurrentAcquireReleaseNeverSharesAnObject) {
  constexpr int kThreads = 4;
  ObjectPool<std::atomic<int>> pool(6, 0);
  std::atomic<bool> shared{false};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 20000; ++i) {
        PoolPtr<std::atomic<int>> p = pool.acquire();
        if (!p) continue;
        if (p->fetch_add(1) != 0) shared = true;  // someone else holds it too
        p->fetch_sub(1);
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_FALSE(shared);
  EXPECT_EQ(pool.available(), 6u);
}

}  // namespace
}  // namespace explorb::rt
