#include "firmware_app/app/RunFolder.hpp"

#include <sys/resource.h>

#include <nlohmann/json.hpp>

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

using Json = nlohmann::ordered_json;  // keys in the order written

// Milliseconds to the microsecond (the statistics' resolution is finer than anyone reads).
double roundedMs(rt::Nanos t) { return std::round(rt::toMillis(t) * 1000) / 1000; }

std::string timingJson(const rt::Scheduler& s) {
  Json tasks = Json::array();
  for (std::size_t i = 0; i < s.taskCount(); ++i) {
    const rt::TaskSpec& t = s.task(i);
    const rt::TaskStatsSnapshot st = s.stats(i).snapshot();
    tasks.push_back({{"name", t.name},
                     {"worker", t.worker},
                     {"runs", st.runs},
                     {"budget_ms", roundedMs(t.budget)},
                     {"mean_ms", roundedMs(st.meanExec)},
                     {"p50_ms", roundedMs(st.p50Exec)},
                     {"p99_ms", roundedMs(st.p99Exec)},
                     {"max_ms", roundedMs(st.maxExec)},
                     {"overruns", st.budgetOverruns},
                     {"deadline_misses", st.deadlineMisses},
                     {"misses_preempted", st.preemptedMisses},
                     {"overruns_stalled", st.overrunsStalled},
                     {"skipped", st.skippedReleases},
                     {"jitter_p99_ms", roundedMs(st.p99AbsJitter)}});
  }
  Json out = {{"tasks", std::move(tasks)}};
  if (const rt::StallWitness* w = s.stallWitness(); w != nullptr) {
    // Stalls of the CPUs seen by their witnesses, summed over the CPUs (a stall of the whole machine
    // counts once per CPU); the misses they explain are in misses_preempted, the overruns in
    // overruns_stalled.
    const rt::StallWitnessCounters c = w->counters();
    out["machine_stalls"] = {{"cpus_watched", s.stallWitnessThreads()},
                             {"count", c.stalls},
                             {"longest_ms", roundedMs(c.longestStall)},
                             {"total_ms", roundedMs(c.stalledTotal)},
                             {"misses_explained", c.missesExplained},
                             {"overruns_explained", c.overrunsExplained},
                             {"wakeups", c.wakeups}};
  }
  return out.dump(2) + "\n";
}

// A finite number, or null.
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(); }

// What any thread may read while the workers run (atomics): the checkpoints' robot.json, and the
// final one's first part.
Json countersJson(const Deployment& d, const RunSummary& r) {
  const SlamCounters& c = d.tracking().counters();
  const sensors::CameraInputCounters cam =
      d.camera() != nullptr ? d.camera()->counters() : sensors::CameraInputCounters{};
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return {
      {"end_reason", r.endReason},
      {"wall_time_s", number(r.wallTimeS)},
      {"sim_time_s", number(r.simTimeS)},
      {"cpu_s", number(static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
                       1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec))},
      {"frames", c.frames.load()},
      {"frames_tracked", c.tracked.load()},
      {"frames_lost", c.lost.load()},
      {"frames_coasted", c.coasted.load()},  // OK on the wheel odometry alone
      {"keyframes_bridged",
       c.bridged.load()},  // made on the dead reckoning: an unmapped view after one that did not track
      {"visual_poses_rejected", c.rejected.load()},  // against the odometry or an impossible step
      {"tracking_lost_ever", c.lost.load() > 0},
      {"frames_dropped", cam.overwritten + cam.poolEmpty},
      {"frames_unpaired", cam.unpaired},
      {"keyframes", c.keyframes.load()},
      {"map_points", c.mapPoints.load()},
      {"loop_closures", c.loopsClosed.load()},
      {"loops_rejected", c.loopsRejected.load()},
      {"global_bas", c.globalBas.load()},
      {"relocalisations", c.relocalisations.load()},
      {"places_refused_by_odometry", c.refusedByOdometry.load()},
      {"distance_m", number(d.health().distance())},
      {"scans", d.scans() != nullptr ? d.scans()->received() : 0},
      {"faults_at_end", d.health().faults()},
      {"telemetry_published", d.telemetry().published()},
  };
}

// After the workers stopped: the counters and what only the stopped tasks' own state holds.
std::string robotJson(const Deployment& d, const RunSummary& r) {
  const mapping::Pose2& origin = d.navigation().origin();
  const mission::RouteFollower* f = d.navigation().follower();
  Json out = countersJson(d, r);
  out["frames_not_recorded"] = d.tracking().framesNotRecorded();
  out["slam_origin"] = {{"x", number(origin.x)}, {"y", number(origin.y)}, {"yaw", number(origin.yaw)}};
  out["drives_stopped"] = d.drivesStopped();
  const can::BaseCounters& base = d.motor().counters();
  out["heartbeat_losses"] = base.heartbeatLosses;
  out["bus_faults"] = base.busFaults;
  out["safe_stop_after_heartbeat_s"] = number(rt::toSeconds(base.worstHeartbeatStop));  // 0: none lost
  out["waypoints"] = f != nullptr ? f->route().size() : 0;
  out["waypoints_reached"] = f != nullptr ? f->counters().reached : 0;
  out["waypoints_skipped"] = f != nullptr ? f->counters().skipped : 0;
  out["replans"] = f != nullptr ? f->counters().replans : 0;
  out["blocked_s"] = number(f != nullptr ? f->counters().blocked_s : 0.0);
  Json events = Json::array();
  for (const mission::Event& e : d.navigation().events()) {
    Json item = {{"t_s", number(e.t_s)}, {"event", mission::toString(e.kind)}, {"waypoint", e.waypoint}};
    if (e.kind == mission::EventKind::Skipped) item["reason"] = mission::toString(e.reason);
    item["x"] = number(e.where.x);
    item["y"] = number(e.where.y);
    events.push_back(std::move(item));
  }
  out["events"] = std::move(events);
  Json loops = Json::array();
  for (const ClosedLoop& l : d.tracking().loops()) {  // how far each loop moved the current keyframe
    loops.push_back({{"t_s", number(l.stamp)},
                     {"keyframe", l.keyframe},
                     {"loop_keyframe", l.loopKeyframe},
                     {"correction_m", number(l.metres)},
                     {"correction_rad", number(l.radians)}});
  }
  out["loops"] = std::move(loops);
  return out.dump(2) + "\n";
}

std::string writeTrajectory(const fs::path& dir, const std::vector<std::pair<double, slam::SE3>>& Twc,
                            const mapping::Pose2& origin) {
  std::vector<formats::tum::StampedPose> base;
  base.reserve(Twc.size());
  for (const auto& [stamp, pose] : Twc) base.push_back({stamp, baseInMap(pose, CameraMount{}, origin)});
  return formats::tum::writeTrajectory((dir / "trajectory.tum").string(), base, "base_link in map");
}

}  // namespace

Checkpoints::Checkpoints(std::string dir, double periodS)
    : dir_(std::move(dir)), period_(rt::fromSeconds(periodS)), next_(rt::monotonicNow() + period_) {}

std::string Checkpoints::poll(Deployment& d, const RunSummary& sofar) {
  for (std::pair<double, slam::SE3> p; d.tracking().takeLive(p);) live_.push_back(p);
  const rt::Nanos now = rt::monotonicNow();
  if (dir_.empty() || now < next_) return {};
  next_ = now + period_;
  const fs::path dir(dir_);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return "cannot create the run folder " + dir_ + ": " + ec.message();
  mapping::Pose2 origin;
  if (!live_.empty() && d.navigation().originKnown(origin)) {
    if (std::string e = writeTrajectory(dir, live_, origin); !e.empty()) return e;
  }
  if (std::string e = writeFile(dir, "timing.json", timingJson(d.scheduler())); !e.empty()) return e;
  Json robot = countersJson(d, sofar);
  robot["checkpoint"] = true;  // the run had not ended: a later checkpoint or the end replaces it
  robot["live_poses_dropped"] = d.tracking().liveDropped();
  if (std::string e = writeFile(dir, "robot.json", robot.dump(2) + "\n"); !e.empty()) return e;
  ++written_;
  return {};
}

std::variant<std::vector<std::string>, std::string> writeRunFolder(const std::string& dirName, Deployment& d,
                                                                   const RunSummary& summary) {
  const fs::path dir(dirName);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return "cannot create the run folder " + dirName + ": " + ec.message();
  std::vector<std::string> written;

  if (std::string e = writeTrajectory(dir, d.tracking().trajectory(), d.navigation().origin()); !e.empty()) return e;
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
