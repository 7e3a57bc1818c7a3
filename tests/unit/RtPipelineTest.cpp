// The real-time core carrying a sensor-like pipeline end to end (the demo pipeline, which was in the
// robot's task table until issue 21 and is now a test of realtime/): a periodic producer fills pooled
// 16 KiB payloads and hands them over an SPSC queue to a data-triggered consumer on another worker.
// Every sample arrives intact and in order, with gaps only where drops were counted; every payload
// goes back to the pool; the workers allocate nothing after start-up.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "realtime/sched/Scheduler.hpp"
#include "tests/support/AllocCounter.hpp"
#include "tests/support/DemoPipeline.hpp"

namespace explorb::test {
namespace {

using rt::kNanosPerMilli;
using rt::Trigger;

constexpr rt::WorkerSpec kWorkers[] = {{"wq:produce", 0, -1, 256 * 1024}, {"wq:consume", 0, -1, 256 * 1024}};
constexpr rt::TaskSpec kTasks[] = {
    {"demo_producer", "wq:produce", Trigger::Periodic, 10 * kNanosPerMilli, 1 * kNanosPerMilli, 10},
    {"demo_consumer", "wq:consume", Trigger::Data, 0, 5 * kNanosPerMilli, 10},
};

TEST(RtPipeline, EverySampleArrivesIntactAndInOrderAndWorkersDoNotAllocate) {
  rt::Scheduler s(kWorkers, kTasks);
  ASSERT_TRUE(s.tableErrors().empty());
  DemoPool pool(24, 16 * 1024);
  DemoQueue samples(16);
  DemoProducerTask producer(pool, samples, s.notifier("demo_consumer"));
  DemoConsumerTask consumer(samples);
  ASSERT_TRUE(s.bind("demo_producer", producer));
  ASSERT_TRUE(s.bind("demo_consumer", consumer));
  ASSERT_EQ(s.start(), "");
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // past start-up
  std::uint64_t before[2];
  for (std::size_t w = 0; w < 2; ++w) before[w] = allocationsOfThread(s.workerThreadId(w));
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  for (std::size_t w = 0; w < 2; ++w) {
    EXPECT_EQ(allocationsOfThread(s.workerThreadId(w)), before[w]) << "worker " << s.worker(w).name;
  }
  s.stop();
  EXPECT_GT(consumer.consumed(), 20u);
  EXPECT_EQ(producer.produced(), consumer.consumed() + producer.dropped());
  EXPECT_EQ(consumer.corrupt(), 0u);
  EXPECT_EQ(consumer.outOfOrder(), 0u);
  EXPECT_EQ(pool.available(), pool.size()) << "every payload back in the pool";
}

TEST(RtPipeline, PayloadsAreVerified) {
  DemoPayload p(1024);
  fillPayload(p, 42);
  EXPECT_TRUE(payloadIntact(p));
  p.data[17] ^= 1;
  EXPECT_FALSE(payloadIntact(p)) << "a flipped bit must be caught";
}

}  // namespace
}  // namespace explorb::test
