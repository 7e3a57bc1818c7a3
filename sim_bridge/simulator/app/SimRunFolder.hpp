#pragma once
// explorb-sim run's part of a run folder (--run-dir): ground_truth.tum streamed during the run and
// sim.json at the end, whatever ended it; the robot writes its own files beside them.
#include <sys/resource.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include <nlohmann/json.hpp>

#include "drivers/formats/AtomicFile.hpp"
#include "realtime/time/Time.hpp"
#include "sim_bridge/simulator/world/BasePose.hpp"

namespace explorb::sim {

namespace fs = std::filesystem;

enum class EndReason { Signal, Duration, RouteDone, RobotLost };

inline const char* nameOf(EndReason r) {
  switch (r) {
    case EndReason::Signal:
      return "signal";
    case EndReason::Duration:
      return "duration";
    case EndReason::RouteDone:
      return "route_done";
    case EndReason::RobotLost:
      return "robot_lost";
  }
  return "?";
}

// CPU time of this process so far (user + system), s.
inline double processCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// What sim.json records about a finished run.
struct RunSummary {
  std::string world;
  double simS{0}, wallS{0}, rtfRequested{0};  // rtf 0: as fast as possible
  std::uint64_t collisions{0}, frames{0}, scans{0};
  double distanceM{0};  // length of the true path of base_link
  EndReason end{EndReason::Duration};
  std::optional<double> robotLostAtS;  // sim seconds
  // --pause-sensors: when the pause began, its length, and how long after the last frame or scan
  // before it both drives' target velocities were zero (nullopt: they never were during the pause).
  std::optional<double> sensorPauseAtS, sensorPauseForS, stoppedAfterPauseS;
  bool movingAtPause{false};  // the drives' targets were not zero when the pause began
};

// The simulator's files in a run folder (the robot writes its own beside them). Each file is
// written as NAME.part and renamed to NAME once complete, so a reader never sees half a file.
class SimRunFolder {
 public:
  static std::variant<std::unique_ptr<SimRunFolder>, std::string> open(const fs::path& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) return "cannot create the run folder " + dir.string() + ": " + ec.message();
    auto folder = std::unique_ptr<SimRunFolder>(new SimRunFolder(dir));
    folder->truth_.reset(std::fopen(partOf(folder->truthPath()).c_str(), "w"));
    if (!folder->truth_) return "cannot write " + partOf(folder->truthPath()).string();
    std::fprintf(folder->truth_.get(),
                 "# base_link in world (explorb-sim ground truth, exact): t x y z qx qy qz qw, t in sim seconds\n");
    return folder;
  }

  // base_link at a camera frame (buffered; a failed write shows at finish()).
  void addPose(rt::Nanos t, const BasePose& p) noexcept {
    std::fprintf(truth_.get(), "%.6f %.6f %.6f %.6f %.7f %.7f %.7f %.7f\n", rt::toSeconds(t), p.x, p.y, 0.0, 0.0, 0.0,
                 std::sin(p.yaw / 2), std::cos(p.yaw / 2));
  }

  // Closes ground_truth.tum and moves it into place, then writes sim.json (atomically). Empty on success, else the
  // error.
  std::string finish(const RunSummary& s) {
    std::FILE* truth = truth_.release();
    const bool truthOk = std::ferror(truth) == 0;
    if (std::fclose(truth) != 0 || !truthOk) return "writing " + partOf(truthPath()).string() + " failed";
    if (std::string e = moveIntoPlace(truthPath()); !e.empty()) return e;

    const auto fixed = [](double v, double unit) { return std::round(v / unit) * unit; };  // as printed
    const nlohmann::ordered_json sim = {
        {"world", s.world},
        {"sim_time_s", fixed(s.simS, 1e-3)},
        {"wall_time_s", fixed(s.wallS, 1e-3)},
        {"rtf", fixed(s.wallS > 0 ? s.simS / s.wallS : 0.0, 1e-3)},
        {"rtf_requested", fixed(s.rtfRequested, 1e-3)},
        {"collisions", s.collisions},
        {"distance_m", fixed(s.distanceM, 1e-3)},
        {"frames", s.frames},
        {"scans", s.scans},
        {"end_reason", nameOf(s.end)},
        {"robot_lost_at_s", s.robotLostAtS ? nlohmann::ordered_json(fixed(*s.robotLostAtS, 1e-3)) : nullptr},
        {"sensor_pause",
         s.sensorPauseAtS
             ? nlohmann::ordered_json{{"at_s", fixed(*s.sensorPauseAtS, 1e-3)},
                                      {"for_s", fixed(s.sensorPauseForS.value_or(0), 1e-3)},
                                      {"moving_at_pause", s.movingAtPause},
                                      {"drives_zero_after_last_sample_s",
                                       s.stoppedAfterPauseS ? nlohmann::ordered_json(fixed(*s.stoppedAfterPauseS, 1e-3))
                                                            : nullptr}}
             : nlohmann::ordered_json(nullptr)},
        {"cpu_s", fixed(processCpuSeconds(), 0.1)}};
    return formats::writeFileAtomically(dir_ / "sim.json", sim.dump(2) + "\n");
  }

  [[nodiscard]] const fs::path& dir() const noexcept { return dir_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const noexcept { std::fclose(f); }
  };
  using File = std::unique_ptr<std::FILE, FileCloser>;

  explicit SimRunFolder(fs::path dir) : dir_(std::move(dir)) {}
  [[nodiscard]] fs::path truthPath() const { return dir_ / "ground_truth.tum"; }
  static fs::path partOf(const fs::path& p) { return formats::partPathOf(p); }
  static std::string moveIntoPlace(const fs::path& p) { return formats::commitPart(partOf(p), p); }

  fs::path dir_;
  File truth_;
};

}  // namespace explorb::sim
