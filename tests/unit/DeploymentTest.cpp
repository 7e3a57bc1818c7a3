// The onboard deployment (task table + demo pipeline) runs intact, and its real-time tasks
// allocate nothing on the worker threads after start-up.
#include "firmware_app/topology/Deployment.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "firmware_app/app/Report.hpp"
#include "tests/support/AllocCounter.hpp"

namespace explorb::app {
namespace {

// Threads of this process, from /proc/self/task; with a name prefix, only those so named.
std::size_t threadCount(const std::string& prefix = "") {
  std::size_t n = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream comm(entry.path() / "comm");
    std::string name;
    std::getline(comm, name);
    if (name.rfind(prefix, 0) == 0) ++n;
  }
  return n;
}

Options quietOptions() {
  Options o;
  o.realtime.lockMemory = false;  // keep the test process light
  o.realtime.prefaultHeapMiB = 0;
  o.realtime.cpuLatencyQos = false;
  o.demo.payloadKiB = 16;
  return o;
}

TEST(Deployment, TaskTableIsConsistent) {
  Deployment d(quietOptions());
  EXPECT_TRUE(d.scheduler().tableErrors().empty());
}

TEST(Deployment, PipelineIsIntactAndWorkersDoNotAllocate) {
  Deployment d(quietOptions());
  ASSERT_EQ(d.start(), "");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const rt::Scheduler& s = d.scheduler();
  const std::size_t threadsRunning = threadCount();
  EXPECT_EQ(threadCount("wq:"), s.workerCount()) << "exactly the table's workers";
  std::vector<std::uint64_t> before;
  for (std::size_t w = 0; w < s.workerCount(); ++w) before.push_back(test::allocationsOfThread(s.workerThreadId(w)));
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  for (std::size_t w = 0; w < s.workerCount(); ++w) {
    EXPECT_EQ(test::allocationsOfThread(s.workerThreadId(w)), before[w]) << "worker " << s.worker(w).name;
  }
  EXPECT_EQ(threadCount(), threadsRunning) << "no thread is created after start-up";
  d.stop();
  EXPECT_GT(d.consumer().consumed(), 20u);
  for (const Check& c : selfChecks(d, 0.5)) {
    if (c.what.find("released") != std::string::npos) continue;  // release counts: see the timing tests
    EXPECT_TRUE(c.ok) << c.what;
  }
}

TEST(Deployment, PayloadsAreVerified) {
  DemoPayload p(1024);
  fillPayload(p, 42);
  EXPECT_TRUE(payloadIntact(p));
  p.data[17] ^= 1;
  EXPECT_FALSE(payloadIntact(p)) << "a flipped bit must be caught";
}

}  // namespace
}  // namespace explorb::app
