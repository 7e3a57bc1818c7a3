#include "sim_bridge/simulator/app/CommandLine.hpp"

#include <functional>
#include <map>
#include <optional>

#include "drivers/formats/CommandLine.hpp"

namespace explorb::sim {
namespace {

namespace cli = formats::cli;

struct OptionSpec {
  int arity;          // values after the flag
  const char* form;   // for messages: "--rtf R (> 0, or 0 for as fast as possible)"
  unsigned commands;  // bit per SimCommand
  std::function<bool(SimOptions&, const cli::Values&)> apply;
};

constexpr unsigned bit(SimCommand c) { return 1U << static_cast<unsigned>(c); }
constexpr unsigned kAll =
    bit(SimCommand::Render) | bit(SimCommand::Run) | bit(SimCommand::Drive) | bit(SimCommand::Route);
constexpr unsigned kLive = bit(SimCommand::Run) | bit(SimCommand::Drive);

// `out` = a checked value; false when it is not one.
template <typename T>
bool set(std::optional<double> v, T& out) {
  if (v) out = static_cast<T>(*v);
  return v.has_value();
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
          const std::optional<double> seed = cli::wholeNumber(v[0], 0, 4294967295.0);
          return set(seed, o.world.seed) && set(seed, o.sim.seed);
        }}},
      {"--camera",
       {1, "--camera kinect|paper720", kAll,
        [](SimOptions& o, const auto& v) {
          const std::optional<std::size_t> model = cli::oneOf(v[0], {"kinect", "paper720"});
          if (!model) return false;
          const CameraModel keep = o.sim.camera;
          o.sim.camera = *model == 0 ? CameraModel::kinect() : CameraModel::paper720();
          o.sim.camera.noiseA = keep.noiseA;  // --noise may have come first
          o.sim.camera.noiseB = keep.noiseB;
          return true;
        }}},
      {"--noise",
       {1, "--noise on|off", kAll,
        [](SimOptions& o, const auto& v) {
          const std::optional<std::size_t> choice = cli::oneOf(v[0], {"on", "off"});
          if (!choice) return false;
          const CameraModel clean = CameraModel::kinect();
          const bool on = *choice == 0;
          o.sim.camera.noiseA = on ? clean.noiseA : 0;
          o.sim.camera.noiseB = on ? clean.noiseB : 0;
          o.sim.lidar.sigma = on ? LidarModel{}.sigma : 0;
          return true;
        }}},
      {"--pose",
       {3, "--pose X Y YAW (m, m, rad)", kAll,
        [](SimOptions& o, const auto& v) {
          return set(cli::number(v[0]), o.sim.start.x) && set(cli::number(v[1]), o.sim.start.y) &&
                 set(cli::number(v[2]), o.sim.start.yaw);
        }}},
      {"--out",
       {1, "--out DIR (route: FILE)", bit(SimCommand::Render) | bit(SimCommand::Drive) | bit(SimCommand::Route),
        [](SimOptions& o, const auto& v) {
          o.out = v[0];
          return !v[0].empty();
        }}},
      {"--domain",
       {1, "--domain N (0..232)", bit(SimCommand::Run),
        [](SimOptions& o, const auto& v) { return set(cli::wholeNumber(v[0], 0, 232), o.domain); }}},
      {"--rtf",
       {1, "--rtf R (0.01..100, or 0 for as fast as possible)", bit(SimCommand::Run),
        [](SimOptions& o, const auto& v) {
          return set(cli::number(v[0], 0, 100), o.realTimeFactor) &&
                 (o.realTimeFactor == 0 || o.realTimeFactor >= 0.01);
        }}},
      {"--duration",
       {1, "--duration S (sim seconds > 0)", kLive,
        [](SimOptions& o, const auto& v) { return set(cli::number(v[0], 1e-3, 1e7), o.durationS); }}},
      {"--cmd-timeout",
       {1, "--cmd-timeout S (sim seconds > 0)", bit(SimCommand::Run),
        [](SimOptions& o, const auto& v) { return set(cli::number(v[0], 1e-3, 1e4), o.cmdTimeoutS); }}},
      {"--pause-sensors",
       {2, "--pause-sensors AT S (sim seconds >= 0, > 0)", bit(SimCommand::Run),
        [](SimOptions& o, const auto& v) {
          return set(cli::number(v[0], 0, 1e7), o.pauseSensorsAtS) &&
                 set(cli::number(v[1], 1e-3, 1e7), o.pauseSensorsForS);
        }}},
      {"--can-udp",
       {2, "--can-udp LOCAL_PORT REMOTE_PORT (1..65535)", bit(SimCommand::Run),
        [](SimOptions& o, const auto& v) {
          return set(cli::wholeNumber(v[0], 1, 65535), o.canLocalPort) &&
                 set(cli::wholeNumber(v[1], 1, 65535), o.canRemotePort);
        }}},
      {"--can-host",
       {1, "--can-host IPV4 (the onboard binary's address)", bit(SimCommand::Run),
        [](SimOptions& o, const auto& v) {
          o.canHost = v[0];
          return !v[0].empty();
        }}},
      {"--can-bind",
       {1, "--can-bind IPV4 (the address the drives' end binds)", bit(SimCommand::Run),
        [](SimOptions& o, const auto& v) {
          o.canBind = v[0];
          return !v[0].empty();
        }}},
      {"--run-dir",
       {1, "--run-dir DIR (created if missing)", bit(SimCommand::Run),
        [](SimOptions& o, const auto& v) {
          o.runDir = v[0];
          return !v[0].empty();
        }}},
      {"--ready",
       {1, "--ready FILE (written when the first frame and scan are out)", bit(SimCommand::Run),
        [](SimOptions& o, const auto& v) {
          o.readyFile = v[0];
          return !v[0].empty();
        }}},
      {"--camera-hz",
       {1, "--camera-hz F (0..120, 0 = off)", kLive,
        [](SimOptions& o, const auto& v) { return set(cli::number(v[0], 0, 120), o.sim.cameraHz); }}},
      {"--scan-hz",
       {1, "--scan-hz F (0..100, 0 = off)", kLive,
        [](SimOptions& o, const auto& v) { return set(cli::number(v[0], 0, 100), o.sim.scanHz); }}},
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
         "          [--can-udp LOCAL_PORT REMOTE_PORT] [--can-host IP] [--can-bind IP (127.0.0.1)]: the wheels\n"
         "          are two emulated CANopen CiA 402 drives (nodes 1, 2) on a cannelloni UDP link instead\n"
         "          (rt/cmd_vel ignored), bound to --can-bind's address only; each\n"
         "          quick-stops after 250 sim ms without the master's RPDO1 and SYNC. Once the master was heard,\n"
         "          0.5 s of wall time without a CAN frame from it: the robot is lost; the world runs on for 1 sim\n"
         "          second (the drives stop themselves) and the run ends (exit 3).\n"
         "          [--path FILE]: a scripted base instead, along the planned route through FILE's waypoints\n"
         "          (as drive; rt/cmd_vel ignored); the run ends when the base has stopped at its end.\n"
         "          [--ready FILE]: FILE is written once the first camera frame and scan are out (a script\n"
         "          waits for it, instead of a delay, before it starts the robot).\n"
         "          [--pause-sensors AT S]: no camera frame and no scan from sim time AT for S s (a fault for\n"
         "          the robot: it must stop within 200 ms; sim.json sensor_pause says when its drives did).\n"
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
  const std::optional<std::size_t> c = cli::oneOf(args[0], {"render", "run", "drive", "route"});  // as SimCommand
  if (!c) return SimUsageError{"unknown command '" + args[0] + "' (expected render, run, drive or route)"};
  SimOptions o;
  o.world.dataDir = defaultDataDir;
  o.command = static_cast<SimCommand>(*c);
  const std::string& command = args[0];
  cli::Parser p;
  for (const auto& entry : options()) {
    const std::string& name = entry.first;
    const OptionSpec& s = entry.second;
    if ((s.commands & bit(o.command)) == 0) {  // another command's: named as misplaced where it stands
      p.option(name, 0, "", [&](const cli::Values&) { return name + " does not apply to " + command; });
    } else {
      p.option(name, s.arity, name + " expects a value: " + s.form, [&o, &name, &s](const cli::Values& v) {
        return s.apply(o, v) ? "" : "bad value for " + name + ": expected " + s.form;
      });
    }
  }
  const std::string error =
      p.parse({args.begin() + 1, args.end()}, [](const std::string& a) { return "unknown option '" + a + "'"; });
  if (!error.empty()) return SimUsageError{error};
  if (o.command != SimCommand::Run && o.out.empty()) return SimUsageError{"--out DIR is required for " + command};
  if (o.command == SimCommand::Run && !o.path.empty() && o.canLocalPort != 0) {
    return SimUsageError{"--path and --can-udp both drive the base: give one"};
  }
  return o;
}

}  // namespace explorb::sim
