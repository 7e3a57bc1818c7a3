// explorb-bench-dds: the project's DDS path for a 30 Hz RGB-D stream against Cyclone's ddsperf,
// in one run, on this machine (loopback, the embedded localhost configuration of Participant.cpp).
//
// Phase 1, ours: this program forks+execs itself twice (`--role receiver`, `--role sender`; see
// DdsBenchRoles.cpp): 640x480 rgb8 (921,600 B) on rt/camera/color/image_raw and 640x480 16UC1
// (614,400 B) on rt/camera/depth/image_raw, 30 frame pairs/s for --seconds, topic-table QoS
// (best effort, keep-last-1), zero-copy borrowed buffers, domain --domain (default 150).
// Per stream: frames sent (sender's count), received, lost % = (sent - received) / sent, and one-way
// latency = receiver's CLOCK_MONOTONIC at take - sender's CLOCK_MONOTONIC in header.stamp.
//
// Phase 2, reference: the real `ddsperf` (cyclonedds-tools 0.10.2), one publisher/subscriber pair
// per image size, both pairs at the same time (same aggregate load as ours; pairs on domains
// --domain+1 and +2 so they do not cross-match), CYCLONEDDS_URI = our configuration:
//   ddsperf -i D -u -k 1 -l -D S+15 sub waitset                                      (stopped 1.5 s after its pub
//   exits) ddsperf -i D -u -k 1 -Qminmatch:1 -Qinitwait:20 -D S pub 30Hz size {921600|614400}
// -u -k 1 is best-effort keep-last-1 (our QoS); `sub waitset` takes on an application thread after a
// wait set wake-up, like our receiver. -l (in getopt, not in the help text of 0.10.2) makes the sub
// report ONE-WAY latency (its clock at take - the writer's source timestamp, same machine), the same
// definition as ours. We do not use ping/pong: its round trip/2 assumes symmetric paths and its
// pong writer is reliable, i.e. a different QoS. Loss for ddsperf = lost / (received + lost) from its
// sequence-number gaps (it cannot see samples lost before the first one it received).
//
// Latency percentiles: ddsperf prints one latency summary per second (min, 50 %, 90 %, 99 %, max,
// count; at 30 samples/s its 99 % is that second's max). Its run-wide p50/p99 are estimated from
// the mixture of those per-second distributions (piecewise linear between the printed points). For a
// like-for-like ratio the SAME estimator is applied to our samples (summarised per second of send
// time the way ddsperf does); our exact percentiles over all samples are printed as well.
// CPU: % of one core = whole-process user+sys (wait4 rusage, includes start-up and discovery) / S,
// for every process of both phases; ours also report getrusage over their streaming window.
// Verdict: latency p50 ours <= 1.10 x ddsperf on both streams (p99 shown too: noisy on this VM) and
// under 1 % frames lost on both streams. PASS/MISS is printed; exit 0 unless something failed to run.
// Diagnostic: --only color|depth runs just that stream on both sides (ours: the sender skips the
// other write; ddsperf: one pair), to tell the cost of the two streams overlapping from the layer's.
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>
#include <string>
#include <vector>

#include "drivers/dds/Participant.hpp"
#include "realtime/time/Clock.hpp"
#include "tests/benchmark/dds/DdsBench.hpp"

namespace explorb::bench {
namespace {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One second's latency summary, in ms, as ddsperf prints it.
struct Summary {
  double mn, p50, p90, p99, mx;
  unsigned cnt;
};

// ddsperf's per-interval percentiles (latencystat_print): sorted raw[n - ceil(n * (1 - q))].
Summary summarise(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return {v.front(), v[n - (n + 1) / 2],      v[n - (n + 9) / 10], v[n - (n + 99) / 100],
          v.back(),  static_cast<unsigned>(n)};
}

// The q-quantile of the count-weighted mixture of per-second distributions, each linear between
// (min,0) (p50,.5) (p90,.9) (p99,.99) (max,1).
double mixtureQuantile(const std::vector<Summary>& s, double q) {
  if (s.empty()) return kNaN;
  double lo = s.front().mn, hi = s.front().mx, total = 0;
  for (const Summary& x : s) {
    lo = std::min(lo, x.mn);
    hi = std::max(hi, x.mx);
    total += x.cnt;
  }
  auto cdf = [&](double v) {
    double sum = 0;
    for (const Summary& x : s) {
      const double k[5][2] = {{x.mn, 0}, {x.p50, .5}, {x.p90, .9}, {x.p99, .99}, {x.mx, 1}};
      double f = v >= x.mx ? 1 : 0;
      for (int i = 0; i < 4 && v < x.mx; ++i) {
        if (v >= k[i][0] && v < k[i + 1][0])
          f = k[i][1] + (k[i + 1][1] - k[i][1]) * (v - k[i][0]) / (k[i + 1][0] - k[i][0]);
      }
      sum += x.cnt * f;
    }
    return sum / total;
  };
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cdf(mid) >= q ? hi : lo) = mid;
  }
  return hi;
}

struct Stream {
  double sent{0}, received{0}, lostPct{kNaN};
  double p50{kNaN}, p99{kNaN};            // mixture estimate from per-second summaries
  double p50exact{kNaN}, p99exact{kNaN};  // ours only
};

double nearestRank(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size(), std::max<std::size_t>(i, 1)) - 1];
}

double ratio(double a, double b) { return b > 0 ? a / b : kNaN; }

std::string howEnded(const Child& c) {
  if (c.killed) return "killed at the deadline";
  if (!c.done) return "not started";
  if (WIFSIGNALED(c.status)) return "signal " + std::to_string(WTERMSIG(c.status));
  return "exit " + std::to_string(WEXITSTATUS(c.status));
}

int usage(const char* argv0, int rc) {
  std::fprintf(rc == 0 ? stdout : stderr,
               "usage: %s [--seconds S (10)] [--domain N (150; ddsperf uses N+1, N+2)] [--ddsperf PATH]\n"
               "          [--only color|depth (diagnostic: one stream on both sides)]\n"
               "Our DDS path (2 processes) vs ddsperf (2 pub/sub pairs): 640x480 rgb8 + 16UC1 at 30 Hz.\n",
               argv0);
  return rc;
}

}  // namespace
}  // namespace explorb::bench

int main(int argc, char** argv) {
  using namespace explorb::bench;
  namespace rt = explorb::rt;
  RoleArgs a;
  std::string role, ddsperf = "ddsperf";
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "-h" || k == "--help") return usage(argv[0], 0);
    if (i + 1 >= argc) return usage(argv[0], 2);
    const char* v = argv[++i];
    if (k == "--seconds")
      a.seconds = std::atof(v);
    else if (k == "--domain")
      a.domain = static_cast<std::uint32_t>(std::strtoul(v, nullptr, 10));
    else if (k == "--role")
      role = v;
    else if (k == "--ddsperf")
      ddsperf = v;
    else if (k == "--only")
      a.only = std::strcmp(v, "color") == 0 ? 0 : std::strcmp(v, "depth") == 0 ? 1 : -2;
    else
      return usage(argv[0], 2);
  }
  if (role == "sender") return runSender(a);
  if (role == "receiver") return runReceiver(a);
  if (!role.empty() || a.only < -1 || a.seconds < 1 || a.seconds > 3600 || a.domain > 230) return usage(argv[0], 2);
  const std::vector<int> streams = a.only < 0 ? std::vector<int>{0, 1} : std::vector<int>{a.only};
  const std::size_t n = streams.size();

  const std::string self = "/proc/self/exe", secs = std::to_string(a.seconds), dom = std::to_string(a.domain);
  // What our participants start from (embedded configuration + CYCLONEDDS_URI if set), for ddsperf.
  const std::string uri = explorb::dds::configurationFor({a.domain, ""});
  std::printf("explorb-bench-dds: %.1f s per phase, 640x480 rgb8 (%u B) + 16UC1 (%u B) at %.0f Hz, loopback\n",
              a.seconds, kColorBytes, kDepthBytes, kRateHz);
  std::printf("phase 1: ours, 2 processes (sender, receiver), domain %u ...\n", a.domain);
  std::vector<Child> ours(2);
  ours[0].name = "our receiver";
  ours[0].argv = {self, "--role", "receiver", "--seconds", secs, "--domain", dom};
  ours[1].name = "our sender";
  ours[1].argv = {self, "--role", "sender", "--seconds", secs, "--domain", dom};
  if (a.only >= 0) ours[1].argv.insert(ours[1].argv.end(), {"--only", a.only == 0 ? "color" : "depth"});
  bool failed = !runAll(ours, a.seconds + 60, uri);

  const std::string dA = std::to_string(a.domain + 1), dB = std::to_string(a.domain + 2);
  const std::string subDur = std::to_string(a.seconds + 15);
  std::printf("phase 2: ddsperf, %zu pub/sub pair(s) at once (921600 B on domain %s, 614400 B on domain %s) ...\n", n,
              dA.c_str(), dB.c_str());
  // ref[i]: the sub of streams[i]; ref[n + i]: its pub.
  std::vector<Child> ref(2 * n);
  const std::string sizes[2] = {std::to_string(kColorBytes), std::to_string(kDepthBytes)};
  const std::string doms[2] = {dA, dB};
  for (std::size_t i = 0; i < n; ++i) {
    const int s = streams[i];
    Child& sub = ref[i];
    Child& pub = ref[n + i];
    sub.name = "ddsperf sub " + sizes[s];
    sub.argv = {ddsperf, "-i", doms[s], "-u", "-k", "1", "-l", "-D", subDur, "sub", "waitset"};
    sub.stopAfter = static_cast<int>(n + i);
    pub.name = "ddsperf pub " + sizes[s];
    pub.argv = {ddsperf,         "-i", doms[s], "-u",  "-k",   "1",    "-Qminmatch:1",
                "-Qinitwait:20", "-D", secs,    "pub", "30Hz", "size", sizes[s]};
    sub.ddsperfEnv = pub.ddsperfEnv = true;
  }
  failed = !runAll(ref, a.seconds + 60, uri) || failed;

  // --- ours ---
  Stream mine[2], theirs[2];
  double sent = 0, sWin = 0, sCpu = 0, rWin = 0, rCpu = 0;
  unsigned long long rejected = 0, ddsLost = 0;
  std::vector<double> lat[2];
  std::vector<std::vector<double>> perSecond[2];
  for (const std::string& l : lines(ours[1])) {
    std::sscanf(l.c_str(), "sent %lf", &sent);
    std::sscanf(l.c_str(), "window_s %lf", &sWin);
    std::sscanf(l.c_str(), "cpu_s %lf", &sCpu);
  }
  for (const std::string& l : lines(ours[0])) {
    int s = 0;
    unsigned long long frame = 0;
    long long ns = 0;
    if (std::sscanf(l.c_str(), "L %d %llu %lld", &s, &frame, &ns) == 3 && (s == 0 || s == 1)) {
      const double ms = static_cast<double>(ns) * 1e-6;
      lat[s].push_back(ms);
      const auto sec = static_cast<std::size_t>(static_cast<double>(frame) / kRateHz);
      if (perSecond[s].size() <= sec) perSecond[s].resize(sec + 1);
      perSecond[s][sec].push_back(ms);
      continue;
    }
    std::sscanf(l.c_str(), "rejected %llu", &rejected);
    std::sscanf(l.c_str(), "dds_lost %llu", &ddsLost);
    std::sscanf(l.c_str(), "window_s %lf", &rWin);
    std::sscanf(l.c_str(), "cpu_s %lf", &rCpu);
  }
  for (const int s : streams) {
    Stream& m = mine[s];
    m.sent = sent;
    m.received = static_cast<double>(lat[s].size());
    if (sent > 0) m.lostPct = std::max(0.0, 100 * (sent - m.received) / sent);
    std::vector<Summary> sums;
    for (const auto& v : perSecond[s]) {
      if (!v.empty()) sums.push_back(summarise(v));
    }
    m.p50 = mixtureQuantile(sums, 0.50);
    m.p99 = mixtureQuantile(sums, 0.99);
    std::sort(lat[s].begin(), lat[s].end());
    m.p50exact = nearestRank(lat[s], 0.50);
    m.p99exact = nearestRank(lat[s], 0.99);
  }
  for (const Child& c : ours) {
    if (!c.exitedOk()) {
      std::fprintf(stderr, "explorb-bench-dds: %s failed (%s)\n", c.name.c_str(), howEnded(c).c_str());
      failed = true;
    }
  }
  for (const int s : streams) {
    if (mine[s].received == 0) failed = true;
  }

  // --- ddsperf ---
  for (std::size_t i = 0; i < n; ++i) {
    const int s = streams[i];
    unsigned long long total = 0, lost = 0;
    unsigned size = 0;
    std::vector<Summary> sums;
    for (const std::string& l : lines(ref[i])) {
      Summary x{};
      const char* p = nullptr;
      if (l.find(" sublat ") != std::string::npos && (p = std::strstr(l.c_str(), " mean ")) != nullptr) {
        double mean = 0;
        if (std::sscanf(p, " mean %lfus min %lfus 50%% %lfus 90%% %lfus 99%% %lfus max %lfus cnt %u", &mean, &x.mn,
                        &x.p50, &x.p90, &x.p99, &x.mx, &x.cnt) == 7 &&
            x.cnt > 0) {
          for (double* d : {&x.mn, &x.p50, &x.p90, &x.p99, &x.mx}) *d *= 1e-3;
          sums.push_back(x);
        }
      } else if (l.find(" total ") != std::string::npos && (p = std::strstr(l.c_str(), " size ")) != nullptr) {
        std::sscanf(p, " size %u total %llu lost %llu", &size, &total, &lost);
      }
    }
    Stream& t = theirs[s];
    t.received = static_cast<double>(total);
    t.sent = static_cast<double>(total + lost);
    if (total + lost > 0) t.lostPct = 100.0 * static_cast<double>(lost) / static_cast<double>(total + lost);
    t.p50 = mixtureQuantile(sums, 0.50);
    t.p99 = mixtureQuantile(sums, 0.99);
    if (total == 0 || sums.empty()) {
      std::fprintf(stderr, "explorb-bench-dds: no ddsperf results for size %s\n", sizes[s].c_str());
      failed = true;
    }
  }
  for (const Child& c : ref) {
    if (c.killed || !c.done || !WIFEXITED(c.status) || WEXITSTATUS(c.status) == 127) {
      std::fprintf(stderr, "explorb-bench-dds: %s did not run to completion (%s)\n", c.name.c_str(),
                   howEnded(c).c_str());
      failed = true;
    } else if (WEXITSTATUS(c.status) != 0) {
      std::printf("note: %s exited %d (ddsperf: 1 = matching issue or sample loss)\n", c.name.c_str(),
                  WEXITSTATUS(c.status));
    }
  }

  // --- report ---
  const char* names[2] = {"color rgb8  921600 B", "depth 16UC1 614400 B"};
  std::printf("\n%-21s %-8s %6s %6s %7s %8s %8s   %s\n", "stream", "", "sent", "recv", "lost %", "p50 ms", "p99 ms",
              "(latency: one-way; p50/p99 estimated from per-second summaries, see header)");
  for (const int s : streams) {
    const Stream &m = mine[s], &t = theirs[s];
    std::printf("%-21s %-8s %6.0f %6.0f %7.2f %8.3f %8.3f   exact over all samples: p50 %.3f p99 %.3f\n", names[s],
                "ours", m.sent, m.received, m.lostPct, m.p50, m.p99, m.p50exact, m.p99exact);
    std::printf("%-21s %-8s %6.0f %6.0f %7.2f %8.3f %8.3f   (sent = received + gaps seen by its sub)\n", "", "ddsperf",
                t.sent, t.received, t.lostPct, t.p50, t.p99);
    std::printf("%-21s %-8s %6s %6s %7s %7.2fx %7.2fx\n", "", "ratio", "", "", "", ratio(m.p50, t.p50),
                ratio(m.p99, t.p99));
  }
  const double S = a.seconds;
  double pubs = 0, subs = 0;
  std::string pubList, subList;
  for (std::size_t i = 0; i < n; ++i) {
    subs += ref[i].cpu;
    pubs += ref[n + i].cpu;
    char buf[48];
    std::snprintf(buf, sizeof buf, "%s%.1f", i ? " + " : "", 100 * ref[i].cpu / S);
    subList += buf;
    std::snprintf(buf, sizeof buf, "%s%.1f", i ? " + " : "", 100 * ref[n + i].cpu / S);
    pubList += buf;
  }
  std::printf("\nCPU %% of one core (whole process user+sys from wait4 / %.1f s):\n", S);
  std::printf("  sending side    ours %5.1f   ddsperf pub(s) %s = %5.1f   ratio %.2fx\n", 100 * ours[1].cpu / S,
              pubList.c_str(), 100 * pubs / S, ratio(ours[1].cpu, pubs));
  std::printf("  receiving side  ours %5.1f   ddsperf sub(s) %s = %5.1f   ratio %.2fx\n", 100 * ours[0].cpu / S,
              subList.c_str(), 100 * subs / S, ratio(ours[0].cpu, subs));
  std::printf("  ours over the streaming window only (getrusage): sender %.1f, receiver %.1f\n",
              sWin > 0 ? 100 * sCpu / sWin : kNaN, rWin > 0 ? 100 * rCpu / rWin : kNaN);
  std::printf("  (ddsperf pub paces its rate by waking every 1 ms, which costs it CPU a timed sender does not pay)\n");
  std::printf("  our receiver: %llu samples rejected by validation, %llu reported lost by Cyclone\n", rejected,
              ddsLost);
  if (n == 2) {
    std::printf(
        "note: ours writes colour and depth back to back from one process (a camera's pattern), so the two\n"
        "      samples contend for the 2 cores; the two ddsperf pairs run unsynchronised and rarely overlap.\n"
        "      `--only color|depth` runs one stream on both sides to separate that from the layer's cost.\n");
  }

  bool latOk = true, p99Ok = true, lossOk = true;
  std::string latTxt, p99Txt, lossTxt;
  for (const int s : streams) {
    const double r = ratio(mine[s].p50, theirs[s].p50), q = ratio(mine[s].p99, theirs[s].p99);
    latOk = latOk && r <= 1.10;
    p99Ok = p99Ok && q <= 1.10;
    lossOk = lossOk && mine[s].lostPct < 1.0;
    char buf[64];
    const char* nm = s == 0 ? "color" : "depth";
    std::snprintf(buf, sizeof buf, "%s%s %.2fx", latTxt.empty() ? "" : ", ", nm, r);
    latTxt += buf;
    std::snprintf(buf, sizeof buf, "%s%s %.2fx", p99Txt.empty() ? "" : ", ", nm, q);
    p99Txt += buf;
    std::snprintf(buf, sizeof buf, "%s%s %.2f %%", lossTxt.empty() ? "" : ", ", nm, mine[s].lostPct);
    lossTxt += buf;
  }
  std::printf("\nverdict: latency p50 within 10 %% of ddsperf (ours <= 1.10x): %s (%s)\n", latOk ? "PASS" : "MISS",
              latTxt.c_str());
  std::printf("         latency p99 within 10 %% of ddsperf (noisy here):     %s (%s)\n", p99Ok ? "PASS" : "MISS",
              p99Txt.c_str());
  std::printf("         under 1 %% frames lost (ours):                          %s (%s)\n", lossOk ? "PASS" : "MISS",
              lossTxt.c_str());
  if (failed) std::printf("explorb-bench-dds: something failed to run (see stderr); exit 1\n");
  return failed ? 1 : 0;
}
