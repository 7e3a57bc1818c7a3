#include "sim_bridge/simulator/app/CommandLine.hpp"

#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>

namespace explorb::sim {
namespace {

bool toDouble(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0' && std::isfinite(v);
}

struct OptionSpec {
  int arity;          // values after the flag
  const char* form;   // for messages: "--rtf R (> 0, or 0 for as fast as possible)"
  unsigned commands;  // bit per SimCommand
  std::function<bool(SimOptions&, const std::vector<std::string>&)> apply;
};

constexpr unsigned bit(SimCommand c) { return 1U << static_cast<unsigned>(c); }
constexpr unsigned kAll =
    bit(SimCommand::Render) | bit(SimCommand::Run) | bit(SimCommand::Drive) | bit(SimCommand::Route);
constexpr unsigned kLive = bit(SimCommand::Run) | bit(SimCommand::Drive);

bool number(const std::string& s, double lo, double hi, double& out) {
  return toDouble(s, out) && out >= lo && out <= hi;
}

const std::map<std::string, OptionSpec>& options() {
  static const std::map<std::string, OptionSpec> table = {
      {"--world",
       {1, "--world house|bookstore|procedural|FILE.world", kAll,
        [](SimOptions& o, const auto& v) {
          o.world.name = v[0];
          return !v[0].empty();
        }}},
      {"--data",
       {1, "--data DIR (the folder holding worlds/)", kAll,
        [](SimOptions& o, const auto& v) {
          o.world.dataDir = v[0];
          return !v[0].empty();
        }}},
      {"--seed",
       {1, "--seed N (0..4294967295)", kAll,
        [](SimOptions& o, const auto& v) {
          double s = 0;
          if (!number(v[0], 0, 4294967295.0, s) || s != std::floor(s)) return false;
          o.world.seed = static_cast<std::uint32_t>(s);
          o.sim.seed = static_cast<std::uint64_t>(s);
          return true;
        }}},
      {"--camera",
       {1, "--camera kinect|paper720", kAll,
        [](SimOptions& o, const auto& v) {
          const CameraModel keep = o.sim.camera;
          if (v[0] == "kinect")
            o.sim.camera = CameraModel::kinect();
          else if (v[0] == "paper720")
            o.sim.camera = CameraModel::paper720();
          else
            return false;
          o.sim.camera.noiseA = keep.noiseA;  // --noise may have come first
          o.sim.camera.noiseB = keep.noiseB;
          return true;
        }}},
      {"--noise",
       {1, "--noise on|off", kAll,
        [](SimOptions& o, const auto& v) {
          if (v[0] != "on" && v[0] != "off") return false;
          const CameraModel clean = CameraModel::kinect();
          const bool on = v[0] == "on";
          o.sim.camera.noiseA = on ? clean.noiseA : 0;
          o.sim.camera.noiseB = on ? clean.noiseB : 0;
          o.sim.lidar.sigma = on ? LidarModel{}.sigma : 0;
          return true;
        }}},
      {"--pose",
       {3, "--pose X Y YAW (m, m, rad)", kAll,
        [](SimOptions& o, const auto& v) {
          return toDouble(v[0], o.sim.start.x) && toDouble(v[1], o.sim.start.y) && toDouble(v[2], o.sim.start.yaw);
        }}},
      {"--out",
       {1, "--out DIR (route: FILE)", bit(SimCommand::Render) | bit(SimCommand::Drive) | bit(SimCommand::Route),
        [](SimOptions& o, const auto& v) {
          o.out = v[0];
          return !v[0].empty();
        }}},
      {"--domain",
       {1, "--domain N (0..232)", bit(SimCommand::Run),
        [](SimOptions& o, const auto& v) {
          double d = 0;
          if (!number(v[0], 0, 232, d) || d != std::floor(d)) return false;
          o.domain = static_cast<std::uint32_t>(d);
          return true;
        }}},
      {"--rtf",
       {1, "--rtf R (0.01..100, or 0 for as fast as possible)", bit(SimCommand::Run),
        [](SimOptions& o, const auto& v) {
          return number(v[0], 0, 100, o.realTimeFactor) && (o.realTimeFactor == 0 || o.realTimeFactor >= 0.01);
        }}},
      {"--duration",
       {1, "--duration S (sim seconds > 0)", kLive,
        [](SimOptions& o, const auto& v) { return number(v[0], 1e-3, 1e7, o.durationS); }}},
      {"--cmd-timeout",
       {1, "--cmd-timeout S (sim seconds > 0)", bit(SimCommand::Run),
        [](SimOptions& o, const auto& v) { return number(v[0], 1e-3, 1e4, o.cmdTimeoutS); }}},
      {"--can-udp",
       {2, "--can-udp LOCAL_PORT REMOTE_PORT (1..65535)", bit(SimCommand::Run),
        [](SimOptions& o, const auto& v) {
          double a = 0, b = 0;
          if (!number(v[0], 1, 65535, a) || !number(v[1], 1, 65535, b) || a != std::floor(a) || b != std::floor(b))
            return false;
          o.canLocalPort = static_cast<std::uint16_t>(a);
          o.canRemotePort = static_cast<std::uint16_t>(b);
          return true;
        }}},
      {"--can-host",
       {1, "--can-host IPV4 (the onboard binary's address)", bit(SimCommand::Run),
        [](SimOptions& o, const auto& v) {
          o.canHost = v[0];
          return !v[0].empty();
        }}},
      {"--run-dir",
       {1, "--run-dir DIR (created if missing)", bit(SimCommand::Run),
        [](SimOptions& o, const auto& v) {
          o.runDir = v[0];
          return !v[0].empty();
        }}},
      {"--camera-hz",
       {1, "--camera-hz F (0..120, 0 = off)", kLive,
        [](SimOptions& o, const auto& v) { return number(v[0], 0, 120, o.sim.cameraHz); }}},
      {"--scan-hz",
       {1, "--scan-hz F (0..100, 0 = off)", kLive,
        [](SimOptions& o, const auto& v) { return number(v[0], 0, 100, o.sim.scanHz); }}},
      {"--path",
       {1, "--path FILE (route.yaml, or one \"x y\" waypoint per line)", kLive | bit(SimCommand::Route),
        [](SimOptions& o, const auto& v) {
          o.path = v[0];
          return !v[0].empty();
        }}},
  };
  return table;
}

}  // namespace

const char* simUsageText() {
  return "usage: explorb-sim COMMAND [options]\n"
         "  render  --out DIR [--pose X Y YAW]     color.png, depth.png (16-bit mm), scan.png at one pose\n"
         "  run     [--domain N] [--rtf R] [--duration S] [--cmd-timeout S] [--run-dir DIR]\n"
         "          the world live over DDS: rt/camera/{color,depth}/image_raw, rt/camera/camera_info, rt/scan,\n"
         "          rt/clock, rt/sim/ground_truth; the base follows rt/cmd_vel (stopped after --cmd-timeout\n"
         "          sim seconds without one, default 0.5). Ctrl-C (or SIGTERM) stops it.\n"
         "          [--can-udp LOCAL_PORT REMOTE_PORT] [--can-host IP]: the wheels are two emulated CANopen\n"
         "          CiA 402 drives (nodes 1, 2) on a cannelloni UDP link instead (rt/cmd_vel ignored); each\n"
         "          quick-stops after 250 sim ms without the master's RPDO1 and SYNC. Once the master was heard,\n"
         "          0.5 s of wall time without a CAN frame from it: the robot is lost; the world runs on for 1 sim\n"
         "          second (the drives stop themselves) and the run ends (exit 3).\n"
         "          [--path FILE]: a scripted base instead, along the planned route through FILE's waypoints\n"
         "          (as drive; rt/cmd_vel ignored); the run ends when the base has stopped at its end.\n"
         "          --run-dir DIR (created if missing; the robot writes its own files there too):\n"
         "          DIR/ground_truth.tum (base_link in the world at every camera frame: t x y z qx qy qz qw,\n"
         "          t in sim seconds) and, at the end, DIR/sim.json (world, sim_time_s, wall_time_s, rtf,\n"
         "          rtf_requested, collisions, distance_m, frames, scans, end_reason signal|duration|\n"
         "          route_done|robot_lost, robot_lost_at_s); each written as NAME.part, renamed when complete.\n"
         "  drive   --out DIR [--path FILE] [--duration S]\n"
         "          drives through the waypoints of FILE (a world's routes/route.yaml, or \"x y\" lines;\n"
         "          default: a figure-eight around the start) along planned collision-free paths and writes\n"
         "          a TUM RGB-D folder: rgb/, depth/ (value / 5000 = m), rgb.txt, depth.txt,\n"
         "          associations.txt, groundtruth.txt, camera-intrinsics.txt\n"
         "  route   --out FILE [--path FILE]\n"
         "          writes the waypoints drive would take (FILE's, or the figure-eight around the start) as\n"
         "          \"x y\" lines: a mission route for explorb (mission.route) in a world that has no route file\n"
         "common:   [--world house|bookstore|procedural|FILE.world] [--data DIR] [--seed N]\n"
         "          [--camera kinect|paper720] [--noise on|off] [--pose X Y YAW (start)]\n"
         "          run/drive: [--camera-hz F (30)] [--scan-hz F (10)]\n"
         "--world defaults to the house when the AWS worlds are found, else the built-in procedural world.\n"
         "--data (the folder holding worlds/) defaults to $EXPLORB_DATA_DIR, else the source tree's ../shared/data.\n"
         "Exit codes: 0 ok, 1 an error (the world, the output, the run folder or DDS failed), 2 bad command\n"
         "line, 3 the robot went away (run --can-udp: no CAN traffic from the master for 0.5 s).\n";
}

std::variant<SimOptions, SimUsageError> parseSimCommandLine(const std::vector<std::string>& args,
                                                            const std::string& defaultDataDir) {
  if (args.empty()) return SimUsageError{"a command is required (render, run, drive or route)"};
  SimOptions o;
  o.world.dataDir = defaultDataDir;
  const std::map<std::string, SimCommand> commands = {{"render", SimCommand::Render},
                                                      {"run", SimCommand::Run},
                                                      {"drive", SimCommand::Drive},
                                                      {"route", SimCommand::Route}};
  const auto c = commands.find(args[0]);
  if (c == commands.end())
    return SimUsageError{"unknown command '" + args[0] + "' (expected render, run, drive or route)"};
  o.command = c->second;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const auto spec = options().find(args[i]);
    if (spec == options().end()) return SimUsageError{"unknown option '" + args[i] + "'"};
    const OptionSpec& s = spec->second;
    if ((s.commands & bit(o.command)) == 0) return SimUsageError{args[i] + " does not apply to " + args[0]};
    if (i + static_cast<std::size_t>(s.arity) >= args.size())
      return SimUsageError{args[i] + " expects a value: " + s.form};
    const std::vector<std::string> values(args.begin() + static_cast<std::ptrdiff_t>(i) + 1,
                                          args.begin() + static_cast<std::ptrdiff_t>(i) + 1 + s.arity);
    if (!s.apply(o, values)) return SimUsageError{"bad value for " + args[i] + ": expected " + s.form};
    i += static_cast<std::size_t>(s.arity);
  }
  if (o.command != SimCommand::Run && o.out.empty()) return SimUsageError{"--out DIR is required for " + args[0]};
  if (o.command == SimCommand::Run && !o.path.empty() && o.canLocalPort != 0) {
    return SimUsageError{"--path and --can-udp both drive the base: give one"};
  }
  return o;
}

}  // namespace explorb::sim
