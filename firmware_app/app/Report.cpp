#include "firmware_app/app/Report.hpp"

#include <cmath>
#include <cstdio>

namespace explorb::app {
namespace {

std::string ms(rt::Nanos t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", rt::toMillis(t));
  return buf;
}

void step(std::ostream& os, const rt::StepResult& r, const char* indent) {
  os << indent << (r.ok ? "[ ok ] " : "[warn] ") << r.step << ": " << r.message << "\n";
}

}  // namespace

void printStartup(std::ostream& os, const Deployment& d) {
  os << "start-up:\n";
  for (const auto& r : d.processSteps()) step(os, r, "  ");
  for (const auto& w : d.scheduler().workerReports()) {
    os << "  " << w.worker << ":\n";
    for (const auto& r : w.steps) step(os, r, "    ");
  }
}

void printTiming(std::ostream& os, const rt::Scheduler& s) {
  char line[256];
  std::snprintf(line, sizeof line, "%-16s %-14s %8s %9s %9s %9s %9s %9s %7s %7s %7s %10s %10s\n", "task", "worker",
                "runs", "budget", "last", "mean", "p50", "p99", "max", "over", "missed", "skipped", "jit p99");
  os << "timing (ms; over = runs over budget, missed = deadline misses, jit = start - release):\n" << line;
  for (std::size_t i = 0; i < s.taskCount(); ++i) {
    const rt::TaskSpec& t = s.task(i);
    const rt::TaskStatsSnapshot st = s.stats(i).snapshot();
    std::snprintf(line, sizeof line, "%-16.*s %-14.*s %8llu %9s %9s %9s %9s %9s %7s %7llu %7llu %10llu %10s\n",
                  static_cast<int>(t.name.size()), t.name.data(), static_cast<int>(t.worker.size()), t.worker.data(),
                  static_cast<unsigned long long>(st.runs), ms(t.budget).c_str(), ms(st.lastExec).c_str(),
                  ms(st.meanExec).c_str(), ms(st.p50Exec).c_str(), ms(st.p99Exec).c_str(), ms(st.maxExec).c_str(),
                  static_cast<unsigned long long>(st.budgetOverruns),
                  static_cast<unsigned long long>(st.deadlineMisses),
                  static_cast<unsigned long long>(st.skippedReleases), ms(st.p99AbsJitter).c_str());
    os << line;
  }
}

void printProgress(std::ostream& os, const Deployment& d, double wallS) {
  const SlamCounters& c = d.tracking().counters();
  const double simS = d.options().clock.source == ClockSource::RtClock ? rt::toSeconds(d.missionClock().now()) : wallS;
  std::string over;
  const rt::Scheduler& s = d.scheduler();
  for (std::size_t i = 0; i < s.taskCount(); ++i) {
    const rt::TaskStatsSnapshot st = s.stats(i).snapshot();
    if (st.budgetOverruns + st.skippedReleases == 0) continue;
    over += (over.empty() ? "" : ", ") + std::string(s.task(i).name) + " " + std::to_string(st.budgetOverruns) + "/" +
            std::to_string(st.runs) +
            (st.skippedReleases > 0 ? " (" + std::to_string(st.skippedReleases) + " skipped)" : "");
  }
  char line[256];
  std::snprintf(line, sizeof line,
                "progress: sim %.1f s, wall %.1f s (rtf %.2f), distance %.1f m, waypoint %d/%d, keyframes %llu, "
                "loops %llu, tracking %s, over budget (runs over/runs): ",
                simS, wallS, wallS > 0 ? simS / wallS : 0.0, d.health().distance(), d.navigation().waypoint(),
                d.navigation().waypoints(), static_cast<unsigned long long>(c.keyframes.load()),
                static_cast<unsigned long long>(c.loopsClosed.load()),
                slam::toString(static_cast<slam::TrackingState>(c.state.load())));
  os << line << (over.empty() ? "none" : over) << std::endl;
}

void printSlam(std::ostream& os, const Deployment& d) {
  if (d.camera() == nullptr) return;
  const SlamCounters& c = d.tracking().counters();
  const sensors::CameraInputCounters in = d.camera()->counters();
  os << "SLAM: " << c.frames.load() << " frames, " << c.tracked.load() << " tracked, " << c.lost.load() << " lost, "
     << c.waiting.load() << " before initialisation ("
     << slam::toString(static_cast<slam::TrackingState>(c.state.load())) << " at the end); " << c.keyframes.load()
     << " keyframes (" << c.mapped.load() << " mapped, " << d.localMapping().interrupted() << " BAs cut short), "
     << c.mapPoints.load() << " map points; camera: " << in.published << " frames in, " << in.overwritten
     << " overwritten before tracking took them, "
     << in.poolEmpty + in.unpaired + in.wrongFormat + in.rejected + in.outOfOrder << " lost on the way\n";
  os << "place recognition: " << (d.placeRecognition() ? "on" : "off") << "; " << c.relocalisations.load()
     << " relocalisations, " << c.loopsClosed.load() << " loops closed (" << c.loopsRejected.load()
     << " candidates rejected), " << c.globalBas.load() << " global BAs merged, " << c.refusedByOdometry.load()
     << " places refused by the odometry\n";
  const GraphCounters& g = d.graph().counters();
  os << "pose graph: " << g.graphs.load() << " extracted (" << g.published.load() << " published), the last with "
     << g.vertices.load() << " keyframes, " << g.edges.load() << " edges, log t(G) " << g.logTrees.load() << ", D-opt "
     << g.dOptimality.load() << "\n";
}

std::vector<Check> selfChecks(const Deployment& d, double durationS) {
  std::vector<Check> out;
  const rt::Scheduler& s = d.scheduler();
  for (std::size_t i = 0; i < s.taskCount(); ++i) {
    const rt::TaskSpec& t = s.task(i);
    if (t.trigger != rt::Trigger::Periodic) continue;
    // Releases at t0, t0 + T, ...: floor(duration / T) + 1, less what the skip policy dropped.
    const auto expected = static_cast<long long>(std::floor(durationS / rt::toSeconds(t.period))) + 1;
    const rt::TaskStatsSnapshot st = s.stats(i).snapshot();
    const auto served = static_cast<long long>(st.runs + st.skippedReleases);
    const long long slack = 2 + expected / 50;  // start/stop edges and a loaded machine
    out.push_back({std::string(t.name) + " released " + std::to_string(served) + " times (expected " +
                       std::to_string(expected) + " +- " + std::to_string(slack) + ")",
                   std::llabs(served - expected) <= slack});
  }
  if (d.camera() != nullptr) {
    const SlamCounters& c = d.tracking().counters();
    out.push_back(
        {"SLAM: " + std::to_string(c.frames.load()) + " camera frames tracked or reported lost", c.frames.load() > 0});
  }
  return out;
}

std::vector<std::string> selfWarnings(const Deployment& d) {
  std::vector<std::string> out;
  if (d.participant() == nullptr) return out;
  const dds::Network n = d.participant()->network();
  if (!n.known) {
    out.push_back("DDS: the interfaces and peers are not known (the configuration sets Tracing itself)");
  } else if (!n.loopbackOnly()) {
    out.push_back("DDS is not loopback-only: " + n.describe() +
                  "; the robot's topics and commands are open to that network (CYCLONEDDS_URI or dds.deployment_xml)");
  }
  return out;
}

}  // namespace explorb::app
