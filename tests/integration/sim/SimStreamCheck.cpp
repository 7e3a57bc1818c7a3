// sim_stream_check: the robot's side of `explorb-sim run`, as another process on the same DDS
// domain. Receives colour + depth (paired by the firmware's own CameraInput), camera_info, scan,
// clock and ground truth, and drives the base over rt/cmd_vel: turning at 0.4 rad/s for the first
// TURN sim seconds, then silent until 2 TURN + 1 sim seconds (phases in sim time, so a slow machine
// running the simulator below real time only takes longer). Passes when
//   - every stream arrives at >= 90 % of its rate in sim time (rt/clock), with sane content;
//   - the ground truth turns as commanded (>= 50 % of W * time), and after the commands stop the
//     base stops (the simulator's command timeout) and stays still.
//   sim_stream_check --domain D [--turn TURN (2)] [--timeout S (60 wall seconds)]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "drivers/dds/Topics.hpp"
#include "drivers/sensors/CameraInput.hpp"
#include "realtime/time/Clock.hpp"

using namespace explorb;
using namespace explorb::dds;

namespace {

[[noreturn]] void die(const std::string& why) {
  std::fprintf(stderr, "sim_stream_check: %s\n", why.c_str());
  std::exit(2);
}

template <typename T>
T value(std::variant<T, Status>&& v) {
  if (auto* s = std::get_if<Status>(&v)) die(s->message());
  return std::move(std::get<T>(v));
}

rt::Nanos nanos(const Time& t) { return rt::Nanos{t.sec} * rt::kNanosPerSecond + t.nanosec; }
double yawOf(const Pose& p) { return 2 * std::atan2(p.orientation.z, p.orientation.w); }

struct TruthSample {
  rt::Nanos stamp;
  double yaw;
};

int failures = 0;
void check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

}  // namespace

int main(int argc, char** argv) {
  std::uint32_t domain = 0;
  double turnS = 2, timeoutS = 60;
  const double turnRate = 0.4;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--domain") == 0)
      domain = static_cast<std::uint32_t>(std::atoi(argv[i + 1]));
    else if (std::strcmp(argv[i], "--turn") == 0)
      turnS = std::atof(argv[i + 1]);
    else if (std::strcmp(argv[i], "--timeout") == 0)
      timeoutS = std::atof(argv[i + 1]);
    else
      die(std::string("unknown option ") + argv[i]);
  }
  const Participant p = value(Participant::create({domain, {}}));
  auto input = value(sensors::CameraInput::create(p, {}));
  auto info = value(Reader<CameraInfo>::create(p, "rt/camera/camera_info", qosOf("rt/camera/camera_info")));
  auto scan = value(Reader<LaserScan>::create(p, "rt/scan", qosOf("rt/scan")));
  auto clock = value(Reader<Clock>::create(p, "rt/clock", qosOf("rt/clock")));
  auto truth = value(Reader<PoseStamped>::create(p, "rt/sim/ground_truth", qosOf("rt/sim/ground_truth")));
  auto cmdVel = value(Writer<Twist>::create(p, "rt/cmd_vel", qosOf("rt/cmd_vel")));

  // Wait for the simulator (world loading takes a second or two).
  const rt::Nanos waitStart = rt::monotonicNow();
  while (clock.take([](const Clock&, const dds_sample_info_t&) {}).index() == 0 && clock.counters().received == 0) {
    if (rt::toSeconds(rt::monotonicNow() - waitStart) > 30)
      die("no rt/clock within 30 s: is explorb-sim run on domain " + std::to_string(domain) + "?");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  rt::Nanos firstClock = -1, lastClock = -1, turnEnd = -1;
  std::uint64_t clocks = 0, scans = 0, infos = 0, badScans = 0, badInfos = 0, frames = 0, badFrames = 0;
  std::vector<TruthSample> truths;
  const rt::Nanos start = rt::monotonicNow();
  rt::Nanos nextCmd = start;
  for (;;) {
    const double simS = firstClock < 0 ? 0 : rt::toSeconds(lastClock - firstClock);
    if (simS > 2 * turnS + 1) break;
    if (rt::toSeconds(rt::monotonicNow() - start) > timeoutS)
      die("the simulation did not advance 2 TURN + 1 sim seconds in time");
    const bool turning = simS < turnS;
    if (turning && rt::monotonicNow() >= nextCmd) {
      Twist cmd{};
      cmd.angular.z = turnRate;
      (void)cmdVel.write(cmd);
      nextCmd += 100 * rt::kNanosPerMilli;  // 10 Hz, as the onboard binary sends it
    }
    (void)clock.take([&](const Clock& c, const dds_sample_info_t&) {
      const rt::Nanos now = nanos(c.clock);
      if (firstClock < 0) firstClock = now;
      lastClock = now;
      ++clocks;
      if (!turning && turnEnd < 0) turnEnd = now;
    });
    input->poll();
    sensors::CameraInput::FramePtr f;
    if (input->latest(f)) {
      ++frames;
      std::uint64_t sum = 0, valid = 0;
      for (std::size_t i = 0; i < std::size_t{f->width} * f->height; ++i) {
        sum += f->color[3 * i];
        valid += f->depth[i] >= 500 && f->depth[i] <= 4500;
      }
      const double pixels = static_cast<double>(f->width) * f->height;
      if (f->width != 640 || f->height != 480 || static_cast<double>(sum) / pixels < 5 ||
          static_cast<double>(valid) / pixels < 0.2)
        ++badFrames;
    }
    (void)scan.take([&](const LaserScan& s, const dds_sample_info_t&) {
      ++scans;
      std::size_t finite = 0;
      for (std::uint32_t i = 0; i < s.ranges._length; ++i) finite += std::isfinite(s.ranges._buffer[i]) ? 1 : 0;
      if (s.ranges._length != 720 || std::strcmp(s.header.frame_id, "laser") != 0 || finite < 360) ++badScans;
    });
    (void)info.take([&](const CameraInfo& c, const dds_sample_info_t&) {
      ++infos;
      if (c.width != 640 || c.height != 480 || c.k[0] != 525 || c.k[2] != 319.5 || c.k[5] != 239.5) ++badInfos;
    });
    (void)truth.take([&](const PoseStamped& g, const dds_sample_info_t&) {
      truths.push_back({nanos(g.header.stamp), yawOf(g.pose)});
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }

  const double span = rt::toSeconds(lastClock - firstClock);
  const double wallS = rt::toSeconds(rt::monotonicNow() - start);
  std::printf("observed %.1f s of sim time in %.1f s wall (rtf %.2f)\n", span, wallS, span / wallS);
  const auto c = input->counters();
  auto rate = [&](const char* what, double count, double hz) {
    char line[160];
    std::snprintf(line, sizeof line, "%s: %.0f in %.2f sim s = %.1f Hz (expected %.0f Hz, at least 90 %%)", what, count,
                  span, count / span, hz);
    check(span > 1 && count >= 0.9 * hz * span, line);
  };
  rate("rt/clock", static_cast<double>(clocks), 100);
  rate("colour + depth pairs (CameraInput)", static_cast<double>(c.published), 30);
  rate("rt/scan", static_cast<double>(scans), 10);
  rate("rt/sim/ground_truth", static_cast<double>(truths.size()), 30);
  check(infos >= 1 && badInfos == 0,
        "rt/camera/camera_info: " + std::to_string(infos) + " received, the Kinect intrinsics");
  check(badFrames == 0 && frames > 0, "frames with 640x480 content and valid depth: " +
                                          std::to_string(frames - badFrames) + " of " + std::to_string(frames));
  check(badScans == 0, "scans with 720 beams in frame 'laser', half of them hits: " + std::to_string(scans - badScans) +
                           " of " + std::to_string(scans));
  check(c.unpaired == 0 && c.wrongFormat == 0 && c.rejected == 0, "no unpaired, wrong-format or rejected images");

  // Turning, then stopping: integrate the yaw changes of the ground truth in the two phases.
  double turned = 0, afterStop = 0;
  for (std::size_t i = 1; i < truths.size(); ++i) {
    const double d = std::remainder(truths[i].yaw - truths[i - 1].yaw, 2 * M_PI);
    if (truths[i].stamp <= turnEnd) turned += d;
    // After the timeout (0.5 s) and the deceleration (0.4 / 0.7 s) the base must stand still.
    else if (truths[i - 1].stamp > turnEnd + rt::fromSeconds(1.5))
      afterStop += std::fabs(d);
  }
  const double turnedS = rt::toSeconds(turnEnd - firstClock);
  char line[200];
  std::snprintf(line, sizeof line, "turned %.2f rad while commanded %.1f rad/s for %.1f sim s (expected >= %.2f)",
                turned, turnRate, turnedS, 0.5 * turnRate * turnedS);
  check(turnEnd > 0 && turned >= 0.5 * turnRate * turnedS, line);
  std::snprintf(line, sizeof line,
                "after rt/cmd_vel stopped: turned %.4f rad once the command timeout passed (expected 0)", afterStop);
  check(rt::toSeconds(lastClock - turnEnd) > turnS && afterStop < 1e-6, line);
  return failures == 0 ? 0 : 1;
}
