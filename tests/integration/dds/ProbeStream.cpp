// dds_probe modes for malformed samples and the 30 Hz RGB-D stream.
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <vector>

#include "tests/integration/dds/ProbeCommon.hpp"

namespace explorb::probe {
namespace {

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

Time stampNow() {
  const rt::Nanos t = rt::monotonicNow();
  return Time{static_cast<std::int32_t>(t / rt::kNanosPerSecond), static_cast<std::uint32_t>(t % rt::kNanosPerSecond)};
}
rt::Nanos toNanos(const Time& t) { return rt::Nanos{t.sec} * rt::kNanosPerSecond + t.nanosec; }

}  // namespace

// Every second sample on each topic is malformed, cycling through the ways it can be.
int sendMalformed(const Participant& p, const Args& a) {
  auto images = value(Writer<Image>::create(p, "rt/camera/color/image_raw", tableQos("rt/camera/color/image_raw")));
  auto scans = value(Writer<LaserScan>::create(p, "rt/scan", tableQos("rt/scan")));
  auto poses = value(Writer<PoseStamped>::create(p, "rt/sim/ground_truth", tableQos("rt/sim/ground_truth")));
  Samples s;
  const rt::Nanos start = rt::monotonicNow();
  for (std::int32_t k = 1; elapsed(start) < a.seconds; ++k) {
    Image img = s.color(k);
    LaserScan scan = s.scan(k);
    PoseStamped pose = s.groundTruth(k);
    if (k % 2 == 0) {
      switch ((k / 2) % 4) {
        case 0:
          img.step = img.width * 3 - 1;
          break;  // step too small for the width
        case 1:
          img.width = 100000;
          break;  // huge width
        case 2:
          img.data._length = img.data._length - 100;
          break;  // truncated data
        default:
          img.encoding = const_cast<char*>("yuv422");
          break;  // unknown encoding
      }
      scan.ranges._length = 100;                                        // fewer ranges than the angles say
      pose.pose.position.y = std::numeric_limits<double>::quiet_NaN();  // NaN pose
    }
    if (!images.write(img).ok() || !scans.write(scan).ok() || !poses.write(pose).ok()) die("write failed");
    markReady(a);
    sleepFor(0.02);
  }
  return 0;
}

int expectMalformed(const Participant& p, const Args& a) {
  auto images = value(Reader<Image>::create(p, "rt/camera/color/image_raw", tableQos("rt/camera/color/image_raw")));
  auto scans = value(Reader<LaserScan>::create(p, "rt/scan", tableQos("rt/scan")));
  auto poses = value(Reader<PoseStamped>::create(p, "rt/sim/ground_truth", tableQos("rt/sim/ground_truth")));
  markReady(a);
  std::set<std::string> imageReasons;
  std::uint64_t seenRejections = 0;
  bool allGood = true;
  const rt::Nanos start = rt::monotonicNow();
  while (elapsed(start) < a.seconds) {
    images.waitForData(DDS_MSECS(20));
    images.take([&](const Image& m, const dds_sample_info_t&) { allGood = allGood && validate(m).ok; });
    scans.take([&](const LaserScan& m, const dds_sample_info_t&) { allGood = allGood && validate(m).ok; });
    poses.take([&](const PoseStamped& m, const dds_sample_info_t&) { allGood = allGood && validate(m).ok; });
    if (images.counters().rejected != seenRejections) {
      seenRejections = images.counters().rejected;
      // The reason with its numbers masked: one entry per kind of defect.
      std::string r = images.lastRejection();
      for (char& c : r) {
        if (c >= '0' && c <= '9') c = '#';
      }
      imageReasons.insert(r);
    }
    if (imageReasons.size() >= 4 && scans.counters().rejected > 0 && scans.counters().received > 0 &&
        poses.counters().rejected > 0 && poses.counters().received > 0) {
      break;
    }
  }
  std::printf(
      "images: %llu accepted, %llu rejected (%zu kinds); scans: %llu accepted, %llu rejected (last: %s); "
      "poses: %llu accepted, %llu rejected (last: %s)\n",
      static_cast<unsigned long long>(images.counters().received),
      static_cast<unsigned long long>(images.counters().rejected), imageReasons.size(),
      static_cast<unsigned long long>(scans.counters().received),
      static_cast<unsigned long long>(scans.counters().rejected), scans.lastRejection(),
      static_cast<unsigned long long>(poses.counters().received),
      static_cast<unsigned long long>(poses.counters().rejected), poses.lastRejection());
  for (const auto& r : imageReasons) std::printf("  image rejection: %s\n", r.c_str());
  const bool ok = allGood && imageReasons.size() >= 4 && scans.counters().rejected > 0 &&
                  scans.counters().received > 0 && poses.counters().rejected > 0 && poses.counters().received > 0;
  return ok ? 0 : 1;
}

// 640x480 rgb8 + 16UC1 depth at `rate`, zero-copy from preallocated buffers; the frame number is
// in the first bytes of the data and the send time (CLOCK_MONOTONIC) in the header stamp.
int stream(const Participant& p, const Args& a) {
  auto color = value(Writer<Image>::create(p, "rt/camera/color/image_raw", tableQos("rt/camera/color/image_raw")));
  auto depth = value(Writer<Image>::create(p, "rt/camera/depth/image_raw", tableQos("rt/camera/depth/image_raw")));
  std::vector<std::uint8_t> rgb(640 * 480 * 3, 90), mm(640 * 480 * 2, 7);
  const rt::Nanos period = static_cast<rt::Nanos>(1e9 / a.rate);
  const double cpu0 = cpuSeconds();
  const rt::Nanos start = rt::monotonicNow();
  std::uint64_t frame = 0;
  for (; elapsed(start) < a.seconds; ++frame) {
    const rt::Nanos due = start + static_cast<rt::Nanos>(frame) * period;
    while (rt::monotonicNow() < due) sleepFor(rt::toSeconds(due - rt::monotonicNow()));
    std::memcpy(rgb.data(), &frame, sizeof frame);
    std::memcpy(mm.data(), &frame, sizeof frame);
    Image c{}, d{};
    c.header.frame_id = d.header.frame_id = const_cast<char*>("camera_link");
    c.height = d.height = 480;
    c.width = d.width = 640;
    c.encoding = const_cast<char*>("rgb8");
    d.encoding = const_cast<char*>("16UC1");
    c.step = 640 * 3;
    d.step = 640 * 2;
    borrow(c.data, rgb.data(), static_cast<std::uint32_t>(rgb.size()));
    borrow(d.data, mm.data(), static_cast<std::uint32_t>(mm.size()));
    c.header.stamp = d.header.stamp = stampNow();
    if (!color.write(c).ok() || !depth.write(d).ok()) die("write failed");
    markReady(a);
  }
  const double wall = elapsed(start);
  std::printf("sender: %llu frame pairs in %.2f s, CPU %.1f %% of one core\n", static_cast<unsigned long long>(frame),
              wall, 100 * (cpuSeconds() - cpu0) / wall);
  return 0;
}

int receiveStream(const Participant& p, const Args& a) {
  auto color = value(Reader<Image>::create(p, "rt/camera/color/image_raw", tableQos("rt/camera/color/image_raw")));
  auto depth = value(Reader<Image>::create(p, "rt/camera/depth/image_raw", tableQos("rt/camera/depth/image_raw")));
  markReady(a);
  struct Stream {
    std::uint64_t first{UINT64_MAX}, last{0}, received{0};
    std::vector<rt::Nanos> latency;
  } streams[2];
  auto onFrame = [](Stream& s) {
    return [&s](const Image& m, const dds_sample_info_t&) {
      s.latency.push_back(rt::monotonicNow() - toNanos(m.header.stamp));
      std::uint64_t n = 0;
      std::memcpy(&n, m.data._buffer, sizeof n);
      s.first = std::min(s.first, n);
      s.last = std::max(s.last, n);
      ++s.received;
    };
  };
  const double cpu0 = cpuSeconds();
  const rt::Nanos start = rt::monotonicNow();
  while (elapsed(start) < a.seconds) {
    color.waitForData(DDS_MSECS(5));
    color.take(onFrame(streams[0]));
    depth.take(onFrame(streams[1]));
  }
  const double cpu = 100 * (cpuSeconds() - cpu0) / elapsed(start);
  bool ok = true;
  const char* names[2] = {"color rgb8", "depth 16UC1"};
  for (int i = 0; i < 2; ++i) {
    Stream& s = streams[i];
    if (s.received == 0) {
      std::printf("%s: nothing received\n", names[i]);
      ok = false;
      continue;
    }
    std::sort(s.latency.begin(), s.latency.end());
    const double expected = static_cast<double>(s.last - s.first + 1);
    const double fraction = static_cast<double>(s.received) / expected;
    std::printf("%s: %llu of %.0f frames (%.2f %% lost), latency p50 %.3f ms p99 %.3f ms\n", names[i],
                static_cast<unsigned long long>(s.received), expected, 100 * (1 - fraction),
                rt::toMillis(s.latency[s.latency.size() / 2]), rt::toMillis(s.latency[s.latency.size() * 99 / 100]));
    ok = ok && fraction >= a.minFraction && expected >= a.rate * a.seconds * 0.5;
  }
  std::printf("receiver: CPU %.1f %% of one core; rejected %llu\n", cpu,
              static_cast<unsigned long long>(color.counters().rejected + depth.counters().rejected));
  return ok && color.counters().rejected == 0 && depth.counters().rejected == 0 ? 0 : 1;
}

}  // namespace explorb::probe
