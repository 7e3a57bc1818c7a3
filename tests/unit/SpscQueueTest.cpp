#include "realtime/queues/SpscQueue.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <thread>

#include "tests/support/AllocCounter.hpp"
#include "tests/unit/Counted.hpp"

namespace explorb::rt {
namespace {

using test::Counted;

TEST(SpscQueue, FifoAndCapacity) {
  SpscQueue<int> q(3);
  EXPECT_EQ(q.capacity(), 3u);
  EXPECT_EQ(q.front(), nullptr);
  EXPECT_TRUE(q.try_push(1));
  EXPECT_TRUE(q.try_push(2));
  EXPECT_TRUE(q.try_push(3));
  EXPECT_FALSE(q.try_push(4)) << "a full queue must refuse, not overwrite";
  EXPECT_EQ(q.size(), 3u);
  for (int expected = 1; expected <= 3; ++expected) {
    ASSERT_NE(q.front(), nullptr);
    EXPECT_EQ(*q.front(), expected);
    q.pop();
  }
  EXPECT_TRUE(q.empty());
  int out = 0;
  EXPECT_FALSE(q.try_pop(out));
}

TEST(SpscQueue, WrapsAroundManyTimes) {
  SpscQueue<int> q(2);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_TRUE(q.try_push(i));
    int out = -1;
    ASSERT_TRUE(q.try_pop(out));
    ASSERT_EQ(out, i);
  }
}

TEST(SpscQueue, MoveOnlyElements) {
  SpscQueue<std::unique_ptr<int>> q(2);
  ASSERT_TRUE(q.try_push(std::make_unique<int>(7)));
  auto p = std::make_unique<int>(8);
  ASSERT_TRUE(q.try_push(std::move(p)));
  EXPECT_EQ(p, nullptr);
  std::unique_ptr<int> out;
  ASSERT_TRUE(q.try_pop(out));
  EXPECT_EQ(*out, 7);
}

TEST(SpscQueue, ConstructionsAndDestructionsBalance) {
  Counted::reset();
  {
    SpscQueue<Counted> q(8);
    EXPECT_EQ(Counted::live, 0) << "no element may exist before a push";
    for (std::uint64_t i = 0; i < 5; ++i) ASSERT_TRUE(q.try_emplace(i));
    ASSERT_NE(q.front(), nullptr);
    q.pop();
    EXPECT_EQ(Counted::live, 4);
  }  // four left inside: the destructor must destroy them
  EXPECT_EQ(Counted::live, 0);
  EXPECT_EQ(Counted::constructed, 5);
}

TEST(SpscQueue, NoAllocationAfterConstruction) {
  SpscQueue<std::uint64_t> q(64);
  test::AllocationScope scope;
  for (std::uint64_t i = 0; i < 10000; ++i) {
    ASSERT_TRUE(q.try_push(i));
    ASSERT_NE(q.front(), nullptr);
    q.pop();
  }
  EXPECT_EQ(scope.count(), 0u);
}

TEST(SpscQueue, TwoThreadStressKeepsOrder) {
  constexpr std::uint64_t kItems = 200000;
  SpscQueue<std::uint64_t> q(128);
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems;) {
      if (q.try_push(i)) ++i;
    }
  });
  std::uint64_t expected = 0;
  while (expected < kItems) {
    if (std::uint64_t* v = q.front()) {
      ASSERT_EQ(*v, expected);
      q.pop();
      ++expected;
    }
  }
  producer.join();
  EXPECT_TRUE(q.empty());
}

}  // namespace
}  // namespace explorb::rt
