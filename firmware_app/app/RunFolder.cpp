#include "firmware_app/app/RunFolder.hpp"

#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "firmware_app/graph/Extraction.hpp"
#include "drivers/formats/AtomicFile.hpp"
#include "drivers/formats/G2o.hpp"
#include "drivers/formats/Tum.hpp"

namespace explorb::app {
namespace {

namespace fs = std::filesystem;

// Writes `text` to dir/name, complete or absent; the error names the file.
std::string writeFile(const fs::path& dir, const std::string& name, const std::string& text) {
  return formats::writeFileAtomically(dir / name, text);
}

std::string ms(rt::Nanos t) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", rt::toMillis(t));
  return b;
}

std::string timingJson(const rt::Scheduler& s) {
  std::string out = "{\n  \"tasks\": [\n";
  for (std::size_t i = 0; i < s.taskCount(); ++i) {
    const rt::TaskSpec& t = s.task(i);
    const rt::TaskStatsSnapshot st = s.stats(i).snapshot();
    out += "    {\"name\": \"" + std::string(t.name) + "\", \"worker\": \"" + std::string(t.worker) +
           "\", \"runs\": " + std::to_string(st.runs) + ", \"budget_ms\": " + ms(t.budget) +
           ", \"mean_ms\": " + ms(st.meanExec) + ", \"p50_ms\": " + ms(st.p50Exec) + ", \"p99_ms\": " + ms(st.p99Exec) +
           ", \"max_ms\": " + ms(st.maxExec) + ", \"overruns\": " + std::to_string(st.budgetOverruns) +
           ", \"deadline_misses\": " + std::to_string(st.deadlineMisses) +
           ", \"misses_preempted\": " + std::to_string(st.preemptedMisses) +
           ", \"overruns_stalled\": " + std::to_string(st.overrunsStalled) +
           ", \"skipped\": " + std::to_string(st.skippedReleases) + ", \"jitter_p99_ms\": " + ms(st.p99AbsJitter) +
           "}" + (i + 1 < s.taskCount() ? ",\n" : "\n");
  }
  out += "  ]";
  if (const rt::StallWitness* w = s.stallWitness(); w != nullptr) {
    // Stalls of the CPUs seen by their witnesses, summed over the CPUs (a stall of the whole machine
    // counts once per CPU); the misses they explain are in misses_preempted, the overruns in
    // overruns_stalled.
    const rt::StallWitnessCounters c = w->counters();
    out += ",\n  \"machine_stalls\": {\"cpus_watched\": " + std::to_string(s.stallWitnessThreads()) +
           ", \"count\": " + std::to_string(c.stalls) + ", \"longest_ms\": " + ms(c.longestStall) +
           ", \"total_ms\": " + ms(c.stalledTotal) + ", \"misses_explained\": " + std::to_string(c.missesExplained) +
           ", \"overruns_explained\": " + std::to_string(c.overrunsExplained) +
           ", \"wakeups\": " + std::to_string(c.wakeups) + "}";
  }
  return out + "\n}\n";
}

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string robotJson(const Deployment& d, const RunSummary& r) {
  const SlamCounters& c = d.tracking().counters();
  const sensors::CameraInputCounters cam =
      d.camera() != nullptr ? d.camera()->counters() : sensors::CameraInputCounters{};
  std::string out = "{\n";
  auto field = [&](const char* k, const std::string& v, bool last = false) {
    out += std::string("  \"") + k + "\": " + v + (last ? "\n" : ",\n");
  };
  field("end_reason", "\"" + r.endReason + "\"");
  field("wall_time_s", number(r.wallTimeS));
  field("sim_time_s", number(r.simTimeS));
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  field("cpu_s", number(static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
                        1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec)));
  field("frames", std::to_string(c.frames.load()));
  field("frames_tracked", std::to_string(c.tracked.load()));
  field("frames_lost", std::to_string(c.lost.load()));
  field("frames_coasted", std::to_string(c.coasted.load()));  // OK on the wheel odometry alone
  field("keyframes_bridged",
        std::to_string(c.bridged.load()));  // made on the dead reckoning: an unmapped view after one that did not track
  field("visual_poses_rejected", std::to_string(c.rejected.load()));  // against the odometry or an impossible step
  field("tracking_lost_ever", c.lost.load() > 0 ? "true" : "false");
  field("frames_dropped", std::to_string(cam.overwritten + cam.poolEmpty));
  field("frames_unpaired", std::to_string(cam.unpaired));
  field("frames_not_recorded", std::to_string(d.tracking().framesNotRecorded()));
  field("keyframes", std::to_string(c.keyframes.load()));
  field("map_points", std::to_string(c.mapPoints.load()));
  field("loop_closures", std::to_string(c.loopsClosed.load()));
  field("loops_rejected", std::to_string(c.loopsRejected.load()));
  field("global_bas", std::to_string(c.globalBas.load()));
  field("relocalisations", std::to_string(c.relocalisations.load()));
  field("places_refused_by_odometry", std::to_string(c.refusedByOdometry.load()));
  field("distance_m", number(d.health().distance()));
  field("scans", std::to_string(d.scans() != nullptr ? d.scans()->received() : 0));
  const mapping::Pose2& origin = d.navigation().origin();
  field("slam_origin",
        "{\"x\": " + number(origin.x) + ", \"y\": " + number(origin.y) + ", \"yaw\": " + number(origin.yaw) + "}");
  field("drives_stopped", d.drivesStopped() ? "true" : "false");
  field("faults_at_end", std::to_string(d.health().faults()));
  field("telemetry_published", std::to_string(d.telemetry().published()));
  const mission::RouteFollower* f = d.navigation().follower();
  field("waypoints", std::to_string(f != nullptr ? f->route().size() : 0));
  field("waypoints_reached", std::to_string(f != nullptr ? f->counters().reached : 0));
  field("waypoints_skipped", std::to_string(f != nullptr ? f->counters().skipped : 0));
  field("replans", std::to_string(f != nullptr ? f->counters().replans : 0));
  field("blocked_s", number(f != nullptr ? f->counters().blocked_s : 0.0));
  // A JSON array, one item per line.
  auto list = [](const std::vector<std::string>& items) {
    std::string a = "[";
    for (const std::string& i : items) a += (a.size() > 1 ? ",\n    " : "\n    ") + i;
    return a + (items.empty() ? "]" : "\n  ]");
  };
  std::vector<std::string> items;
  for (const mission::Event& e : d.navigation().events()) {
    items.push_back("{\"t_s\": " + number(e.t_s) + ", \"event\": \"" + mission::toString(e.kind) +
                    "\", \"waypoint\": " + std::to_string(e.waypoint) +
                    (e.kind == mission::EventKind::Skipped
                         ? std::string(", \"reason\": \"") + mission::toString(e.reason) + "\""
                         : "") +
                    ", \"x\": " + number(e.where.x) + ", \"y\": " + number(e.where.y) + "}");
  }
  field("events", list(items));
  items.clear();
  for (const ClosedLoop& l : d.tracking().loops()) {  // how far each loop moved the current keyframe
    items.push_back("{\"t_s\": " + number(l.stamp) + ", \"keyframe\": " + std::to_string(l.keyframe) +
                    ", \"loop_keyframe\": " + std::to_string(l.loopKeyframe) +
                    ", \"correction_m\": " + number(l.metres) + ", \"correction_rad\": " + number(l.radians) + "}");
  }
  field("loops", list(items), true);
  return out + "}\n";
}

}  // namespace

std::variant<std::vector<std::string>, std::string> writeRunFolder(const std::string& dirName, Deployment& d,
                                                                   const RunSummary& summary) {
  const fs::path dir(dirName);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return "cannot create the run folder " + dirName + ": " + ec.message();
  std::vector<std::string> written;

  std::vector<formats::tum::StampedPose> base;
  for (const auto& [stamp, Twc] : d.tracking().trajectory()) {
    base.push_back({stamp, baseInMap(Twc, CameraMount{}, d.navigation().origin())});
  }
  if (std::string e = formats::tum::writeTrajectory((dir / "trajectory.tum").string(), base, "base_link in map");
      !e.empty()) {
    return e;
  }
  written.push_back("trajectory.tum");

  if (d.camera() != nullptr) {
    formats::PoseGraph g = graph::extractPoseGraph(*slam::takeSnapshot(d.tracking().tracker().map()), d.rgbdCamera(),
                                                   d.tracking().tracker().invSigma2());
    // Vertices from the SLAM's world (its first camera frame) into the map; the edges are relative.
    const slam::SE3 Tms = mapFromSlam(CameraMount{}, d.navigation().origin());
    for (formats::Vertex& v : g.vertices) v.Twc = Tms * v.Twc;
    std::ostringstream text;
    formats::writeG2o(text, g);
    if (std::string e = writeFile(dir, "pose_graph.g2o", text.str()); !e.empty()) return e;
    written.push_back("pose_graph.g2o");
  }
  if (std::string e = writeFile(dir, "timing.json", timingJson(d.scheduler())); !e.empty()) return e;
  written.push_back("timing.json");
  if (std::string e = writeFile(dir, "robot.json", robotJson(d, summary)); !e.empty()) return e;
  written.push_back("robot.json");
  return written;
}

}  // namespace explorb::app
