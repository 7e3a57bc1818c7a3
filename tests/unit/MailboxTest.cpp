#include "realtime/queues/Mailbox.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "tests/support/AllocCounter.hpp"
#include "tests/unit/Counted.hpp"

namespace explorb::rt {
namespace {

using test::Counted;

TEST(Mailbox, EmptyUntilPublished) {
  Mailbox<int> m;
  int out = -1;
  EXPECT_FALSE(m.take(out));
  m.publish(5);
  ASSERT_TRUE(m.take(out));
  EXPECT_EQ(out, 5);
  EXPECT_FALSE(m.take(out)) << "a sample is delivered once";
  EXPECT_EQ(m.drops(), 0u);
}

TEST(Mailbox, LatestWinsAndDropsAreCounted) {
  Mailbox<int> m;
  m.publish(1);
  m.publish(2);
  m.publish(3);
  int out = -1;
  ASSERT_TRUE(m.take(out));
  EXPECT_EQ(out, 3);
  EXPECT_EQ(m.drops(), 2u);
  EXPECT_EQ(m.published(), 3u);
  m.publish(4);
  ASSERT_TRUE(m.take(out));
  EXPECT_EQ(out, 4);
  EXPECT_EQ(m.drops(), 2u);
}

TEST(Mailbox, HoldsExactlyThreeSlots) {
  Counted::reset();
  {
    Mailbox<Counted> m;
    EXPECT_EQ(Counted::live, 3);
    for (std::uint64_t i = 0; i < 10; ++i) m.publish(Counted(i));
    EXPECT_EQ(Counted::live, 3) << "publishing moves into a slot; nothing else stays alive";
    Counted out;
    ASSERT_TRUE(m.take(out));
    EXPECT_EQ(out.value, 9u);
  }
  EXPECT_EQ(Counted::live, 0);
}

TEST(Mailbox, NoAllocationWhenPublishingAndTaking) {
  Mailbox<std::uint64_t> m;
  test::AllocationScope scope;
  std::uint64_t out = 0;
  for (std::uint64_t i = 0; i < 10000; ++i) {
    m.publish(std::uint64_t{i});
    if (i % 3 == 0) {
      ASSERT_TRUE(m.take(out));
    }
  }
  EXPECT_EQ(scope.count(), 0u);
}

// The consumer sees strictly newer samples, never a torn or repeated one, and every published
// sample is either taken or counted as dropped.
TEST(Mailbox, TwoThreadStress) {
  struct Frame {
    std::uint64_t seq{0};
    std::uint64_t check{0};  // seq * 3: a torn frame would not match
  };
  constexpr std::uint64_t kFrames = 200000;
  Mailbox<Frame> m;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kFrames; ++i) m.publish(Frame{i, i * 3});
    done = true;
  });
  std::uint64_t last = 0;
  std::uint64_t taken = 0;
  Frame f;
  for (;;) {
    const bool finished = done.load();
    while (m.take(f)) {
      ASSERT_GT(f.seq, last);
      ASSERT_EQ(f.check, f.seq * 3);
      last = f.seq;
      ++taken;
    }
    if (finished) break;
  }
  producer.join();
  EXPECT_EQ(last, kFrames) << "the newest sample is never lost";
  EXPECT_EQ(taken + m.drops(), kFrames);
}

}  // namespace
}  // namespace explorb::rt
