// dds_probe: one side of a two-process DDS test on loopback (tests/integration/dds/run_pair.sh
// starts both). Every mode uses the project's DDS layer and the topic table's QoS.
//
//   dds_probe send     --domain D [--latched-only] --seconds S   publish every topic type
//   dds_probe expect   --domain D [--latched-only] --timeout S   receive one matching sample of each
//   dds_probe send-malformed   --domain D --seconds S            bad images, scans and poses among good ones
//   dds_probe expect-malformed --domain D --timeout S            all bad ones rejected and counted
//   dds_probe stream   --domain D --seconds S [--rate HZ]        640x480 rgb8 + 16UC1 depth
//   dds_probe receive-stream --domain D --seconds S --min-fraction F   frames, loss, latency
// Every mode takes --ready FILE: written once its endpoints are up (a sender's after its first
// samples), so run_pair.sh and gs_tests.sh start the other side then, not after a guessed delay.
// Exit 0 on success, 1 on a failed expectation, 2 on bad usage or a DDS error.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "realtime/time/Clock.hpp"
#include "tests/integration/dds/ProbeCommon.hpp"

using namespace explorb::probe;

namespace {

// One publisher per topic of the table; latched topics get sample k = 7, once.
struct Publisher {
  std::function<void(std::int32_t)> publish;
  bool latched;
};

template <typename T, typename Make>
Publisher publisher(const Participant& p, std::string_view topic, Samples& s, Make make) {
  auto w = std::make_shared<Writer<T>>(value(Writer<T>::create(p, topic, tableQos(topic))));
  return {[w, &s, make](std::int32_t k) {
            const T sample = make(s, k);
            if (const Status st = w->write(sample); !st.ok()) die(st.message());
          },
          tableQos(topic) == QosProfile::Latched};
}

std::vector<Publisher> allPublishers(const Participant& p, Samples& s) {
  return {
      publisher<Image>(p, "rt/camera/color/image_raw", s, [](Samples& x, int k) { return x.color(k); }),
      publisher<CameraInfo>(p, "rt/camera/camera_info", s, [](Samples& x, int k) { return x.cameraInfo(k); }),
      publisher<LaserScan>(p, "rt/scan", s, [](Samples& x, int k) { return x.scan(k); }),
      publisher<Clock>(p, "rt/clock", s, [](Samples& x, int k) { return x.clock(k); }),
      publisher<PoseStamped>(p, "rt/sim/ground_truth", s, [](Samples& x, int k) { return x.groundTruth(k); }),
      publisher<Twist>(p, "rt/cmd_vel", s, [](Samples& x, int k) { return x.twist(k); }),
      publisher<State>(p, "rt/explorb/state", s, [](Samples& x, int k) { return x.state(k); }),
      publisher<OccupancyGrid>(p, "rt/map", s, [](Samples& x, int k) { return x.map(k); }),
      publisher<PoseGraph>(p, "rt/explorb/pose_graph", s, [](Samples& x, int k) { return x.poseGraph(k); }),
      publisher<Frontiers>(p, "rt/explorb/frontiers", s, [](Samples& x, int k) { return x.frontiers(k); }),
      publisher<Timing>(p, "rt/explorb/timing", s, [](Samples& x, int k) { return x.timing(k); }),
      publisher<Health>(p, "rt/explorb/health", s, [](Samples& x, int k) { return x.health(k); }),
      publisher<Command>(p, "rt/explorb/command", s, [](Samples& x, int k) { return x.command(k); }),
  };
}

// One expectation per topic: polls its reader, true once a matching sample arrived.
struct Expectation {
  std::string topic;
  bool latched;
  std::function<void()> poll;
  std::shared_ptr<bool> met;
};

template <typename T>
Expectation expectation(const Participant& p, std::string_view topic) {
  auto r = std::make_shared<Reader<T>>(value(Reader<T>::create(p, topic, tableQos(topic))));
  auto met = std::make_shared<bool>(false);
  const bool latched = tableQos(topic) == QosProfile::Latched;
  std::string name(topic);
  return {name, latched,
          [r, met, latched, name] {
            r->take([&](const T& m, const dds_sample_info_t&) {
              const std::int32_t k = latched ? 7 : -1;
              bool ok = false;
              if (latched) {
                ok = Samples::matches(m, k);
              } else {
                for (std::int32_t j = 1; j < 10000 && !ok; ++j) ok = Samples::matches(m, j);
              }
              if (!ok) std::fprintf(stderr, "%s: received a sample whose fields do not match\n", name.c_str());
              *met = *met || ok;
            });
          },
          met};
}

std::vector<Expectation> allExpectations(const Participant& p) {
  return {expectation<Image>(p, "rt/camera/color/image_raw"),
          expectation<CameraInfo>(p, "rt/camera/camera_info"),
          expectation<LaserScan>(p, "rt/scan"),
          expectation<Clock>(p, "rt/clock"),
          expectation<PoseStamped>(p, "rt/sim/ground_truth"),
          expectation<Twist>(p, "rt/cmd_vel"),
          expectation<State>(p, "rt/explorb/state"),
          expectation<OccupancyGrid>(p, "rt/map"),
          expectation<PoseGraph>(p, "rt/explorb/pose_graph"),
          expectation<Frontiers>(p, "rt/explorb/frontiers"),
          expectation<Timing>(p, "rt/explorb/timing"),
          expectation<Health>(p, "rt/explorb/health"),
          expectation<Command>(p, "rt/explorb/command")};
}

int send(const Participant& p, const Args& a) {
  Samples s;
  auto pubs = allPublishers(p, s);
  for (auto& pub : pubs) {
    if (pub.latched) pub.publish(7);
  }
  const explorb::rt::Nanos start = explorb::rt::monotonicNow();
  for (std::int32_t k = 1; elapsed(start) < a.seconds; ++k) {
    if (!a.latchedOnly) {
      for (auto& pub : pubs) {
        if (!pub.latched) pub.publish(k % 9000 + 1);
      }
    }
    markReady(a);
    sleepFor(0.05);
  }
  return 0;
}

int expect(const Participant& p, const Args& a) {
  auto exps = allExpectations(p);
  markReady(a);
  const explorb::rt::Nanos start = explorb::rt::monotonicNow();
  for (;;) {
    std::size_t pending = 0;
    for (auto& e : exps) {
      if (a.latchedOnly && !e.latched) continue;
      if (!*e.met) e.poll();
      if (!*e.met) ++pending;
    }
    if (pending == 0) break;
    if (elapsed(start) > a.seconds) {
      for (auto& e : exps) {
        if (!*e.met && (!a.latchedOnly || e.latched)) std::printf("missing: %s\n", e.topic.c_str());
      }
      return 1;
    }
    sleepFor(0.01);
  }
  std::printf("received a matching sample on every %s topic\n", a.latchedOnly ? "latched" : "");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (argc < 2) die("usage: dds_probe MODE --domain D [...] (see the source's header)");
  a.mode = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string k = argv[i];
    auto next = [&]() -> double {
      if (i + 1 >= argc) die(k + " needs a value");
      return std::atof(argv[++i]);
    };
    if (k == "--domain")
      a.domain = static_cast<std::uint32_t>(next());
    else if (k == "--seconds" || k == "--timeout")
      a.seconds = next();
    else if (k == "--rate")
      a.rate = next();
    else if (k == "--min-fraction")
      a.minFraction = next();
    else if (k == "--latched-only")
      a.latchedOnly = true;
    else if (k == "--ready" && i + 1 < argc)
      a.ready = argv[++i];
    else
      die("unknown argument " + k);
  }
  const Participant p = value(Participant::create({a.domain, {}}));
  if (a.mode == "send") return send(p, a);
  if (a.mode == "expect") return expect(p, a);
  if (a.mode == "send-malformed") return sendMalformed(p, a);
  if (a.mode == "expect-malformed") return expectMalformed(p, a);
  if (a.mode == "stream") return stream(p, a);
  if (a.mode == "receive-stream") return receiveStream(p, a);
  die("unknown mode " + a.mode);
}
