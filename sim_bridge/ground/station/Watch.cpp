#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <stdexcept>
#include <thread>

#include "drivers/dds/Endpoint.hpp"
#include "drivers/dds/Topics.hpp"
#include "sim_bridge/ground/station/Views.hpp"

namespace explorb::gs {
namespace {

const char* missionName(std::uint8_t s) {
  static const char* names[] = {"idle", "exploring", "paused", "recovering", "returning", "done", "stopped", "fault"};
  return s < 8 ? names[s] : "?";
}
const char* trackingName(std::uint8_t s) {
  static const char* names[] = {"not initialized", "ok", "LOST"};
  return s < 3 ? names[s] : "?";
}
double ms(std::int64_t ns) { return static_cast<double>(ns) * 1e-6; }

// The latest sample of one topic, copied out of the loan into owned text.
template <typename T>
struct Latest {
  explicit Latest(dds::Reader<T> r) : reader(std::move(r)) {}
  dds::Reader<T> reader;
  std::string text;
  std::chrono::steady_clock::time_point at{};
  bool any{false};
};

template <typename T>
dds::Reader<T> readerOf(const dds::Participant& p, std::string_view topic) {
  auto r = dds::Reader<T>::create(p, topic, dds::qosOf(topic));
  if (auto* s = std::get_if<dds::Status>(&r)) throw std::runtime_error(s->message());
  return std::move(std::get<dds::Reader<T>>(r));
}

std::string formatState(const dds::State& m) {
  char b[512];
  std::snprintf(b, sizeof b,
                "mission %-10s tracking %-15s pose x %7.2f y %7.2f m  v %5.2f m/s  w %5.2f rad/s\n"
                "distance %.1f m  keyframes %u  map points %u  loop closures %u  frontiers %u  frames dropped %llu\n",
                missionName(m.mission_state), trackingName(m.tracking_state), m.pose.position.x, m.pose.position.y,
                m.velocity.linear.x, m.velocity.angular.z, m.distance_travelled, m.keyframes, m.map_points,
                m.loop_closures, m.frontiers, static_cast<unsigned long long>(m.frames_dropped));
  return b;
}

std::string formatTiming(const dds::Timing& m) {
  std::string out = "task                  runs   budget    mean     p99      max   over  missed skipped (ms)\n";
  char b[256];
  for (std::uint32_t i = 0; i < m.tasks._length; ++i) {
    const auto& t = m.tasks._buffer[i];
    const bool over = t.budget_ns > 0 && t.p99_ns > t.budget_ns;
    std::snprintf(b, sizeof b, "%-18.18s %7llu %8.3f %7.3f %7.3f %8.3f %6llu %7llu %7llu%s\n", t.name,
                  static_cast<unsigned long long>(t.runs), ms(t.budget_ns), ms(t.mean_ns), ms(t.p99_ns), ms(t.max_ns),
                  static_cast<unsigned long long>(t.budget_overruns),
                  static_cast<unsigned long long>(t.deadline_misses),
                  static_cast<unsigned long long>(t.skipped_releases), over ? "  OVER BUDGET" : "");
    out += b;
  }
  return out;
}

std::string formatHealth(const dds::Health& m) {
  static const char* drive[] = {"unknown", "disabled", "enabled", "FAULT", "LOST"};
  std::string out;
  char b[256];
  for (std::uint32_t i = 0; i < m.drives._length; ++i) {
    const auto& d = m.drives._buffer[i];
    std::snprintf(b, sizeof b, "drive %u: %-8s heartbeat %s  emcy %u (last 0x%04x)\n", d.node_id,
                  d.state < 5 ? drive[d.state] : "?", d.heartbeat_ok ? "ok" : "MISSING", d.emcy_count,
                  d.last_emcy_code);
    out += b;
  }
  for (std::uint32_t i = 0; i < m.sensors._length; ++i) {
    const auto& s = m.sensors._buffer[i];
    std::snprintf(b, sizeof b, "sensor %-28s age %6.3f s  received %llu  rejected %llu  dropped %llu\n", s.name, s.age,
                  static_cast<unsigned long long>(s.received), static_cast<unsigned long long>(s.rejected),
                  static_cast<unsigned long long>(s.dropped));
    out += b;
  }
  std::snprintf(b, sizeof b, "faults 0x%08x  CAN error frames %llu\n", m.faults,
                static_cast<unsigned long long>(m.can_error_frames));
  return out + b;
}

template <typename T, typename F>
void refresh(Latest<T>& l, F format) {
  l.reader.take([&](const T& m, const dds_sample_info_t&) {
    l.text = format(m);
    l.at = std::chrono::steady_clock::now();
    l.any = true;
  });
}

template <typename T>
std::string section(const char* title, const Latest<T>& l) {
  if (!l.any) return std::string("== ") + title + ": nothing received yet\n";
  const double age = std::chrono::duration<double>(std::chrono::steady_clock::now() - l.at).count();
  char head[96];
  std::snprintf(head, sizeof head, "== %s (%.1f s ago)\n", title, age);
  return head + l.text;
}

}  // namespace

std::string watch(const dds::Participant& p, double seconds, const std::atomic<bool>& stop) {
  try {
    Latest<dds::State> state{readerOf<dds::State>(p, "rt/explorb/state")};
    Latest<dds::Timing> timing{readerOf<dds::Timing>(p, "rt/explorb/timing")};
    Latest<dds::Health> health{readerOf<dds::Health>(p, "rt/explorb/health")};
    const bool tty = isatty(STDOUT_FILENO) != 0;
    const auto start = std::chrono::steady_clock::now();
    while (!stop.load()) {
      refresh(state, formatState);
      refresh(timing, formatTiming);
      refresh(health, formatHealth);
      const std::string screen = section("state", state) + section("timing", timing) + section("health", health);
      if (tty) {
        std::printf("\x1b[H\x1b[2Jexplorb-gs watch (domain %u, Ctrl-C to quit)\n%s", p.domainId(), screen.c_str());
      } else {
        std::printf("---\n%s", screen.c_str());
      }
      std::fflush(stdout);
      if (seconds > 0 && std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(seconds)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(tty ? 200 : 1000));
    }
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

}  // namespace explorb::gs
