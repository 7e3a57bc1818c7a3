// explorb-bench-dds child processes: the project's DDS path (drivers/dds) for an RGB-D stream.
//
// sender:   one participant (Participant::create with the embedded localhost configuration, on
//           --domain), Writer<Image> on rt/camera/color/image_raw and rt/camera/depth/image_raw
//           with the topic table's QoS (sensor: best effort, keep-last-1, volatile). It waits until
//           both writers have matched a reader (+300 ms, so the reader has matched the writers
//           too), then sends round(seconds * 30) frame pairs at absolute 30 Hz deadlines
//           (clock_nanosleep on CLOCK_MONOTONIC): 640x480 rgb8 (921,600 B) then 640x480 16UC1
//           (614,400 B), both zero-copy from preallocated buffers (borrow()). The frame number is in
//           the first 8 data bytes; each image's header.stamp is CLOCK_MONOTONIC taken just before
//           its own write (so the depth latency does not include the colour write). With
//           --only color|depth (diagnostic) the other stream is not written.
// receiver: one participant, Reader<Image> on both topics (same QoS), one wait set over both
//           readers (woken by whichever has data; the take runs on this process's main thread).
//           Latency = CLOCK_MONOTONIC at take - header.stamp (same machine, same clock).
//           It stops 1 s after the last sample (or 20 s after start if nothing arrives).
// CPU: getrusage(RUSAGE_SELF) user+sys over the streaming window (sender: first to last frame;
// receiver: first to last sample); the parent also takes whole-process figures from wait4.
#include <sys/resource.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string_view>
#include <variant>
#include <vector>

#include "drivers/dds/Endpoint.hpp"
#include "drivers/dds/Participant.hpp"
#include "drivers/dds/Topics.hpp"
#include "realtime/time/Clock.hpp"
#include "tests/benchmark/dds/DdsBench.hpp"

namespace explorb::bench {
namespace {

using dds::Image;
using dds::Participant;
using dds::QosProfile;
using dds::Status;

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

template <typename T>
T value(std::variant<T, Status>&& v) {
  if (auto* s = std::get_if<Status>(&v)) {
    std::fprintf(stderr, "explorb-bench-dds: %s\n", s->message().c_str());
    std::exit(2);
  }
  return std::move(std::get<T>(v));
}

QosProfile qosOf(std::string_view topic) {
  for (const dds::TopicSpec& t : dds::kTopics) {
    if (t.name == topic) return t.qos;
  }
  std::fprintf(stderr, "explorb-bench-dds: %.*s is not in the topic table\n", static_cast<int>(topic.size()),
               topic.data());
  std::exit(2);
}

void sleepUntil(rt::Nanos t) {
  const timespec ts{static_cast<time_t>(t / rt::kNanosPerSecond), static_cast<long>(t % rt::kNanosPerSecond)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

dds::Time stampNow() {
  const rt::Nanos t = rt::monotonicNow();
  return dds::Time{static_cast<std::int32_t>(t / rt::kNanosPerSecond),
                   static_cast<std::uint32_t>(t % rt::kNanosPerSecond)};
}

rt::Nanos toNanos(const dds::Time& t) { return rt::Nanos{t.sec} * rt::kNanosPerSecond + t.nanosec; }

void describe(Image& m, const char* encoding, std::uint32_t bytesPerPixel, std::vector<std::uint8_t>& buf) {
  m.header.frame_id = const_cast<char*>("camera_link");
  m.height = kHeight;
  m.width = kWidth;
  m.encoding = const_cast<char*>(encoding);
  m.is_bigendian = 0;
  m.step = kWidth * bytesPerPixel;
  dds::borrow(m.data, buf.data(), static_cast<std::uint32_t>(buf.size()));
}

}  // namespace

int runSender(const RoleArgs& a) {
  Participant p = value(Participant::create({a.domain, ""}));
  auto color = value(dds::Writer<Image>::create(p, kColorTopic, qosOf(kColorTopic)));
  auto depth = value(dds::Writer<Image>::create(p, kDepthTopic, qosOf(kDepthTopic)));

  const rt::Nanos waitStart = rt::monotonicNow();
  while (color.matchedReaders() == 0 || depth.matchedReaders() == 0) {
    if (rt::monotonicNow() - waitStart > 20 * rt::kNanosPerSecond) {
      std::fprintf(stderr, "explorb-bench-dds sender: no reader matched within 20 s\n");
      return 2;
    }
    sleepUntil(rt::monotonicNow() + 5 * rt::kNanosPerMilli);
  }
  // Discovery is asymmetric: the reader must also know the writer before it accepts data.
  sleepUntil(rt::monotonicNow() + 300 * rt::kNanosPerMilli);

  std::vector<std::uint8_t> rgb(kColorBytes, 90), mm(kDepthBytes, 7);
  Image c{}, d{};
  describe(c, "rgb8", 3, rgb);
  describe(d, "16UC1", 2, mm);

  const auto frames = static_cast<std::uint64_t>(std::llround(a.seconds * kRateHz));
  const auto period = static_cast<rt::Nanos>(1e9 / kRateHz);
  const double cpu0 = cpuSeconds();
  const rt::Nanos start = rt::monotonicNow();
  for (std::uint64_t f = 0; f < frames; ++f) {
    sleepUntil(start + static_cast<rt::Nanos>(f) * period);
    std::memcpy(rgb.data(), &f, sizeof f);
    c.header.stamp = stampNow();
    const Status sc = a.only == 1 ? Status{} : color.write(c);
    std::memcpy(mm.data(), &f, sizeof f);
    d.header.stamp = stampNow();
    const Status sd = a.only == 0 ? Status{} : depth.write(d);
    if (!sc.ok() || !sd.ok()) {
      std::fprintf(stderr, "explorb-bench-dds sender: %s\n", (sc.ok() ? sd : sc).message().c_str());
      return 2;
    }
  }
  const double window = rt::toSeconds(rt::monotonicNow() - start);
  std::printf("sent %llu\nwindow_s %.4f\ncpu_s %.4f\n", static_cast<unsigned long long>(frames), window,
              cpuSeconds() - cpu0);
  return 0;
}

int runReceiver(const RoleArgs& a) {
  Participant p = value(Participant::create({a.domain, ""}));
  auto color = value(dds::Reader<Image>::create(p, kColorTopic, qosOf(kColorTopic)));
  auto depth = value(dds::Reader<Image>::create(p, kDepthTopic, qosOf(kDepthTopic)));
  // One wait set over both readers, so neither stream waits for the other's wake-up.
  const dds::Entity ws(dds_create_waitset(p.get()));
  const dds_entity_t rc0 = dds_create_readcondition(color.get(), DDS_ANY_STATE);
  const dds_entity_t rc1 = dds_create_readcondition(depth.get(), DDS_ANY_STATE);
  if (!ws || rc0 < 0 || rc1 < 0 || dds_waitset_attach(ws.get(), rc0, 0) < 0 ||
      dds_waitset_attach(ws.get(), rc1, 1) < 0) {
    std::fprintf(stderr, "explorb-bench-dds receiver: cannot create the wait set\n");
    return 2;
  }

  struct Sample {
    int stream;
    std::uint64_t frame;
    rt::Nanos latency;
  };
  std::vector<Sample> got;
  got.reserve(static_cast<std::size_t>(a.seconds * kRateHz * 2) + 64);
  const rt::Nanos start = rt::monotonicNow();
  rt::Nanos firstRx = -1, lastRx = -1;
  double cpuFirst = 0, cpuLast = 0;
  auto onFrame = [&](int stream) {
    return [&, stream](const Image& m, const dds_sample_info_t&) {
      const rt::Nanos now = rt::monotonicNow();
      std::uint64_t frame = 0;
      if (m.data._length >= sizeof frame) std::memcpy(&frame, m.data._buffer, sizeof frame);
      got.push_back({stream, frame, now - toNanos(m.header.stamp)});
      if (firstRx < 0) {
        firstRx = now;
        cpuFirst = cpuSeconds();
      }
      lastRx = now;
    };
  };
  for (;;) {
    const rt::Nanos now = rt::monotonicNow();
    if (lastRx >= 0 && now - lastRx > rt::kNanosPerSecond) break;
    if (lastRx < 0 && now - start > 20 * rt::kNanosPerSecond) break;
    if (now - start > static_cast<rt::Nanos>((a.seconds + 40) * 1e9)) break;
    dds_waitset_wait(ws.get(), nullptr, 0, DDS_MSECS(100));
    const std::size_t before = got.size();
    const auto t0 = color.take(onFrame(0));
    const auto t1 = depth.take(onFrame(1));
    if (std::holds_alternative<Status>(t0) || std::holds_alternative<Status>(t1)) {
      std::fprintf(stderr, "explorb-bench-dds receiver: take failed\n");
      return 2;
    }
    if (got.size() != before) cpuLast = cpuSeconds();
  }
  for (const Sample& s : got) {
    std::printf("L %d %llu %lld\n", s.stream, static_cast<unsigned long long>(s.frame),
                static_cast<long long>(s.latency));
  }
  std::printf("rejected %llu\ndds_lost %llu\nwindow_s %.4f\ncpu_s %.4f\n",
              static_cast<unsigned long long>(color.counters().rejected + depth.counters().rejected),
              static_cast<unsigned long long>(color.counters().lost + depth.counters().lost),
              firstRx < 0 ? 0.0 : rt::toSeconds(lastRx - firstRx), cpuLast - cpuFirst);
  if (got.empty()) {
    std::fprintf(stderr, "explorb-bench-dds receiver: nothing received\n");
    return 1;
  }
  return 0;
}

}  // namespace explorb::bench
