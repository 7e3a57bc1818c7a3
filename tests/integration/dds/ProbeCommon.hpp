#pragma once
// Shared by the dds_probe modes.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <variant>

#include "drivers/formats/AtomicFile.hpp"
#include "realtime/time/Clock.hpp"
#include "drivers/dds/Topics.hpp"
#include "tests/integration/dds/SampleFactory.hpp"

namespace explorb::probe {

using namespace explorb::dds;
using explorb::test::Samples;

struct Args {
  std::string mode;
  std::uint32_t domain{0};
  double seconds{5};
  double rate{30};
  double minFraction{0.95};
  bool latchedOnly{false};
  std::string ready;  // --ready FILE: written once this probe's endpoints are up (and, sending, its first samples out)
};

[[noreturn]] inline void die(const std::string& why) {
  std::fprintf(stderr, "dds_probe: %s\n", why.c_str());
  std::exit(2);
}

template <typename T>
T value(std::variant<T, Status>&& v) {
  if (auto* s = std::get_if<Status>(&v)) die(s->message());
  return std::move(std::get<T>(v));
}

// Like dds::qosOf, but a topic missing from the table is a test error.
inline QosProfile tableQos(std::string_view topic) {
  const TopicSpec* t = findTopic(topic);
  if (t == nullptr) die("topic " + std::string(topic) + " is not in the topic table");
  return t->qos;
}

// Writes --ready's file, once: the script waiting for it starts the other process then.
inline void markReady(const Args& a) {
  static bool marked = false;
  if (marked || a.ready.empty()) return;
  marked = true;
  if (const std::string e = formats::writeFileAtomically(a.ready, "ready\n"); !e.empty()) die("--ready: " + e);
}

inline void sleepFor(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }
inline double elapsed(rt::Nanos since) { return rt::toSeconds(rt::monotonicNow() - since); }

int sendMalformed(const Participant& p, const Args& a);
int expectMalformed(const Participant& p, const Args& a);
int stream(const Participant& p, const Args& a);
int receiveStream(const Participant& p, const Args& a);

}  // namespace explorb::probe
