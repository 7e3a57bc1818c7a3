// explorb-bench-queues: explorb::rt::SpscQueue / MpmcQueue against their moodycamel peers
// (ReaderWriterQueue / ConcurrentQueue), same element type and capacity (kCapacity = 1024),
// registered in pairs so that ours and the peer sort side by side:
//
//   BM_SpscThroughput_{u64,64B}/{explorb,moodycamel}   1 producer -> 1 consumer, items/s
//   BM_SpscRoundTrip/{explorb,moodycamel}              ping-pong through two queues, ns_per_rt
//   BM_MpmcThroughput_{1P1C,2P2C}/{explorb,moodycamel} items/s (2P2C oversubscribes 2 cores)
//   BM_MpmcRoundTrip/{explorb,moodycamel}              ping-pong through two queues, ns_per_rt
//
// Every iteration builds fresh queues and pinned threads outside the timed region; time is manual,
// from the first worker leaving the start latch to the last one finishing. Workers spin with a
// pause while the queue is full/empty and yield after kSpinsBeforeYield pauses (so 2P2C
// progresses). Consumers check counts, sums and per-producer order; a mismatch (or a wait of more
// than kStall) skips the benchmark with an error and makes the program exit with status 1.
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <latch>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "realtime/queues/MpmcQueue.hpp"
#include "realtime/queues/SpscQueue.hpp"

// Third-party headers are not held to the project's warning set.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wcast-align"
#pragma GCC diagnostic ignored "-Wnull-dereference"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <concurrentqueue/concurrentqueue.h>
#include <readerwriterqueue/readerwriterqueue.h>
#pragma GCC diagnostic pop

namespace {

constexpr std::size_t kCapacity = 1024;
constexpr std::uint64_t kItems = 1u << 20;       // per throughput iteration (split over producers)
constexpr std::uint64_t kRoundTrips = 1u << 16;  // per latency iteration
constexpr unsigned kMaxProducers = 4;
constexpr unsigned kProducerShift = 40;  // item value = producer << kProducerShift | sequence
constexpr unsigned kSpinsBeforeYield = 64;
constexpr std::chrono::seconds kStall{1};
constexpr std::uint64_t kFlushEvery = 256;  // consumers publish their count this often
constexpr std::size_t kLine = 128;          // harness padding: a line pair (adjacent-line prefetch)

using Clock = std::chrono::steady_clock;
std::atomic<bool> g_failed{false};

struct Payload64 {  // a 64-byte message: the sequence number plus 56 bytes of payload
  std::uint64_t seq{0};
  std::uint64_t pad[7]{};
};
static_assert(sizeof(Payload64) == 64);

std::uint64_t seq_of(std::uint64_t v) { return v; }
std::uint64_t seq_of(const Payload64& v) { return v.seq; }

// Shared harness state lives on lines of its own: the harness must add no false sharing.
template <typename T>
struct alignas(kLine) Padded {
  std::atomic<T> v{};
};

// Uniform adapters: constructed with the number of producers that will use the queue; allocated
// on the heap with line alignment, away from the harness's own variables.
template <typename Queue, typename T>
struct alignas(kLine) Explorb {
  explicit Explorb(unsigned /*producers*/) : q(kCapacity) {}
  bool push(const T& v) { return q.try_push(v); }
  bool pop(T& v) { return q.try_pop(v); }
  Queue q;
};
template <typename T>
using ExplorbSpsc = Explorb<explorb::rt::SpscQueue<T>, T>;
template <typename T>
using ExplorbMpmc = Explorb<explorb::rt::MpmcQueue<T>, T>;

// ReaderWriterQueue(n) guarantees room for at least n elements without allocating; with the
// default 512-element blocks, n = 1024 preallocates 4 blocks (up to 2044 elements fit).
template <typename T>
struct alignas(kLine) MoodycamelSpsc {
  explicit MoodycamelSpsc(unsigned /*producers*/) : q(kCapacity) {}
  bool push(const T& v) { return q.try_enqueue(v); }
  bool pop(T& v) { return q.try_dequeue(v); }
  moodycamel::ReaderWriterQueue<T> q;
};

// ConcurrentQueue is used without tokens (like ours: any thread, no registration), so each
// producing thread gets an implicit producer. Plain ConcurrentQueue(1024) preallocates 1024/32
// blocks, but a partly filled block stays with its producer, so fewer than 1024 may fit. We use
// (minCapacity 1024, 0 explicit, P implicit producers): per the header, enough blocks (31 + 2P) for
// 1024 elements to be enqueueable at any time -- MpmcQueue(1024)'s guarantee. try_enqueue then
// never allocates (except the one-time implicit-producer record on a thread's first enqueue).
template <typename T>
struct alignas(kLine) MoodycamelMpmc {
  explicit MoodycamelMpmc(unsigned producers) : q(kCapacity, 0, producers) {}
  bool push(const T& v) { return q.try_enqueue(v); }
  bool pop(T& v) { return q.try_dequeue(v); }
  moodycamel::ConcurrentQueue<T> q;
};

// Backoff while the queue is full/empty: pause, then yield. Gives up (returns false) after kStall
// without progress, so that a queue which loses items fails the benchmark instead of hanging it.
class Waiter {
 public:
  [[gnu::noinline]] bool wait() {  // the slow path; push_spin/pop_spin are inlined for all queues
    if (++spins_ < kSpinsBeforeYield) {
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#elif defined(__aarch64__)
      asm volatile("yield");
#endif
      return true;
    }
    std::this_thread::yield();
    if (spins_ == kSpinsBeforeYield) since_ = Clock::now();
    return spins_ % 1024 != 0 || Clock::now() - since_ < kStall;
  }
  void reset() { spins_ = 0; }

 private:
  unsigned spins_ = 0;
  Clock::time_point since_{};
};
template <typename Q, typename T>
[[gnu::always_inline]] inline bool push_spin(Q& q, const T& v) {
  for (Waiter w; !q.push(v);)
    if (!w.wait()) return false;
  return true;
}
template <typename Q, typename T>
[[gnu::always_inline]] inline bool pop_spin(Q& q, T& v) {
  for (Waiter w; !q.pop(v);)
    if (!w.wait()) return false;
  return true;
}

// Worker i runs on the i-th allowed CPU (round robin), so producer and consumer sit on different
// cores in the 1P1C cases.
void pin_to_cpu(unsigned index) {
  static const std::vector<int> cpus = [] {
    std::vector<int> v;
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0)
      for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &set)) v.push_back(c);
    return v;
  }();
  if (cpus.empty()) return;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(cpus[index % cpus.size()], &one);
  pthread_setaffinity_np(pthread_self(), sizeof one, &one);
}

// Runs work(0..workers-1) on fresh threads; returns the seconds from the first worker leaving the
// start latch to the last worker finishing (thread creation and joining are not timed).
template <typename Work>
double run_workers(unsigned workers, Work&& work) {
  std::latch start(workers);
  std::vector<Clock::time_point> begin(workers), end(workers);
  {
    std::vector<std::jthread> threads;
    threads.reserve(workers);
    for (unsigned i = 0; i < workers; ++i)
      threads.emplace_back([&, i] {
        pin_to_cpu(i);
        start.arrive_and_wait();
        begin[i] = Clock::now();
        work(i);
        end[i] = Clock::now();
      });
  }  // joined here
  return std::chrono::duration<double>(*std::max_element(end.begin(), end.end()) -
                                       *std::min_element(begin.begin(), begin.end()))
      .count();
}

void fail(benchmark::State& state, const char* why) {
  g_failed = true;
  state.SkipWithError(why);
}

// kItems through one queue, split evenly over `producers`; `consumers` drain it.
template <template <typename> class Queue, typename T>
void BM_Throughput(benchmark::State& state, unsigned producers, unsigned consumers) {
  const std::uint64_t per_producer = kItems / producers;
  const std::uint64_t total = per_producer * producers;
  std::uint64_t expected_sum = 0;
  for (std::uint64_t p = 0; p < producers; ++p)
    expected_sum += per_producer * (p << kProducerShift) + per_producer * (per_producer - 1) / 2;

  for (auto _ : state) {
    auto q = std::make_unique<Queue<T>>(producers);
    Padded<std::uint64_t> consumed, sum;
    Padded<bool> out_of_order;  // per consumer and producer, sequence numbers must increase
    const double seconds = run_workers(producers + consumers, [&, per_producer, total, producers](unsigned id) {
      if (id < producers) {
        const std::uint64_t tag = std::uint64_t{id} << kProducerShift;
        for (std::uint64_t i = 0; i < per_producer; ++i)
          if (!push_spin(*q, T{tag | i})) return;  // stuck: the count check below fails
        return;
      }
      std::array<std::uint64_t, kMaxProducers> next{};  // per producer: lowest sequence allowed
      std::uint64_t local_sum = 0, unflushed = 0;
      bool ordered = true;
      T v{};
      for (Waiter w;;) {
        if (q->pop(v)) {
          const std::uint64_t s = seq_of(v), p = s >> kProducerShift,
                              i = s & ((std::uint64_t{1} << kProducerShift) - 1);
          ordered = ordered && p < producers && i < per_producer && i >= next[p];
          if (p < kMaxProducers) next[p] = i + 1;
          local_sum += s;
          if (++unflushed == kFlushEvery) consumed.v.fetch_add(std::exchange(unflushed, 0));
          w.reset();
          continue;
        }
        if (unflushed != 0) consumed.v.fetch_add(std::exchange(unflushed, 0));
        if (consumed.v.load() >= total || !w.wait()) break;
      }
      sum.v.fetch_add(local_sum);
      if (!ordered) out_of_order.v = true;
    });
    if (out_of_order.v || consumed.v != total || sum.v != expected_sum) {
      fail(state, out_of_order.v ? "items out of order" : "item count or sum mismatch");
      break;
    }
    state.SetIterationTime(seconds);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * total));
}

// One item bounces between two threads through two queues; reports ns per round trip.
template <template <typename> class Queue, typename T>
void BM_RoundTrip(benchmark::State& state) {
  double total_seconds = 0;
  for (auto _ : state) {
    auto ping = std::make_unique<Queue<T>>(1), pong = std::make_unique<Queue<T>>(1);
    Padded<bool> wrong;
    const double seconds = run_workers(2, [&](unsigned id) {
      T v{};
      for (std::uint64_t i = 0; i < kRoundTrips; ++i) {
        const bool ok = id == 0 ? push_spin(*ping, T{i}) && pop_spin(*pong, v) && seq_of(v) == i + 1
                                : pop_spin(*ping, v) && push_spin(*pong, T{seq_of(v) + 1});
        if (!ok) {
          wrong.v = true;
          return;
        }
      }
    });
    if (wrong.v) {
      fail(state, "ping-pong reply wrong or missing");
      break;
    }
    state.SetIterationTime(seconds);
    total_seconds += seconds;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kRoundTrips));
  if (state.iterations() > 0)
    state.counters["ns_per_rt"] = total_seconds * 1e9 / static_cast<double>(state.iterations() * kRoundTrips);
}

// Registers ours and the peer as <name>/explorb and <name>/moodycamel, next to each other.
template <typename... Args>
void register_pair(const std::string& name, void (*ours)(benchmark::State&, Args...),
                   void (*peer)(benchmark::State&, Args...), Args... args) {
  for (auto [impl, fn] : {std::pair{"/explorb", ours}, std::pair{"/moodycamel", peer}})
    benchmark::RegisterBenchmark((name + impl).c_str(), fn, args...)->UseManualTime()->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
  using U64 = std::uint64_t;
  register_pair("BM_SpscThroughput_u64", &BM_Throughput<ExplorbSpsc, U64>, &BM_Throughput<MoodycamelSpsc, U64>, 1u, 1u);
  register_pair("BM_SpscThroughput_64B", &BM_Throughput<ExplorbSpsc, Payload64>,
                &BM_Throughput<MoodycamelSpsc, Payload64>, 1u, 1u);
  register_pair("BM_SpscRoundTrip", &BM_RoundTrip<ExplorbSpsc, U64>, &BM_RoundTrip<MoodycamelSpsc, U64>);
  register_pair("BM_MpmcThroughput_1P1C", &BM_Throughput<ExplorbMpmc, U64>, &BM_Throughput<MoodycamelMpmc, U64>, 1u,
                1u);
  register_pair("BM_MpmcThroughput_2P2C", &BM_Throughput<ExplorbMpmc, U64>, &BM_Throughput<MoodycamelMpmc, U64>, 2u,
                2u);
  register_pair("BM_MpmcRoundTrip", &BM_RoundTrip<ExplorbMpmc, U64>, &BM_RoundTrip<MoodycamelMpmc, U64>);

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return g_failed ? 1 : 0;
}
