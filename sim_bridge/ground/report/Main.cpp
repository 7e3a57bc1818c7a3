// explorb-report: turns a simulated run's folder into metrics.json and map.png, off the robot
// (the robot never reads ground truth; this tool does). See CommandLine.cpp for the usage and
// RunFolder.hpp for the inputs. Each output is written as NAME.part and renamed: complete or
// absent. A run folder with a malformed file, or without trajectory.tum or ground_truth.tum (a
// program was killed), still gets its report, which says so in metrics.json "files", but the
// exit code is 1 so that a script notices; only an unusable folder, world or map writes nothing.
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "drivers/formats/AtomicFile.hpp"
#include "sim_bridge/ground/report/CommandLine.hpp"
#include "sim_bridge/ground/report/MapImage.hpp"
#include "sim_bridge/ground/report/Metrics.hpp"
#include "sim_bridge/ground/report/RunFolder.hpp"
#include "sim_bridge/simulator/world/WorldLoader.hpp"

namespace {

namespace fs = std::filesystem;
using namespace explorb;

// The AWS worlds ship a map_server map beside their .world: <package>/maps/turtlebot3_waffle_pi/.
std::string mapServerYaml(const std::string& worldName, const std::string& dataDir) {
  const fs::path world(sim::worldFilePath(worldName, dataDir + "/worlds"));
  return (world.parent_path().parent_path() / "maps" / "turtlebot3_waffle_pi" / "map.yaml").string();
}

// The AWS world's map_server map when it has one, else the world's collision geometry.
std::variant<report::Background, std::string> background(const sim::WorldChoice& choice, const sim::World& world,
                                                         const report::RunFolder& run) {
  if (world.name.rfind("procedural-", 0) != 0) {
    // setUpWorld's default, when it did not fall back to the procedural world, is the house.
    const std::string yaml = mapServerYaml(choice.name.empty() ? "house" : choice.name, choice.dataDir);
    if (fs::exists(yaml)) return report::loadMapServerMap(yaml);
  }
  const Eigen::Vector2d start = report::startPosition(run).value_or(Eigen::Vector2d::Zero());  // SPEC: the world origin
  return report::rasterisedBackground(world, start.x(), start.y());
}

int fail(const std::string& message) {
  std::fprintf(stderr, "explorb-report: %s\n", message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  auto parsed = report::parseReportCommandLine(args, sim::defaultDataDir(EXPLORB_DEFAULT_DATA_DIR));
  if (auto* e = std::get_if<report::UsageError>(&parsed)) {
    std::fprintf(stderr, "explorb-report: %s\n%s", e->message.c_str(), report::reportUsageText());
    return 2;
  }
  const report::ReportOptions& o = std::get<report::ReportOptions>(parsed);
  if (o.help) {
    std::fputs(report::reportUsageText(), stdout);
    return 0;
  }

  auto read = report::readRunFolder(o.runDir);
  if (auto* e = std::get_if<std::string>(&read)) return fail(*e);
  const report::RunFolder& run = std::get<report::RunFolder>(read);

  // The world as explorb-sim chose it (the same default, data folder and seed); prints its summary.
  auto loaded = sim::setUpWorld(o.world);
  if (auto* e = std::get_if<std::string>(&loaded)) return fail(*e);
  const sim::World& world = std::get<0>(loaded)->world;

  if (const auto* simWorld = run.sim.isObject() ? run.sim.find("world") : nullptr;
      simWorld != nullptr && simWorld->isString() && simWorld->asString() != world.name) {
    std::fprintf(
        stderr, "explorb-report: warning: sim.json says the run was in %s, the report draws %s (see --world, --seed)\n",
        simWorld->asString().c_str(), world.name.c_str());
  }

  auto chosen = background(o.world, world, run);
  if (auto* e = std::get_if<std::string>(&chosen)) return fail(*e);
  const report::Background& background = std::get<report::Background>(chosen);

  const report::TrajectoryErrors errors = report::trajectoryErrors(run);
  const std::string metrics = report::metricsJson(run, errors, {world.name, background.description}).dump(2) + "\n";
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", report::drawMap(background, run, errors), png)) return fail("cannot encode map.png");

  const fs::path dir(o.runDir);
  if (std::string e = formats::writeFileAtomically(
          dir / "map.png", std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
      !e.empty())
    return fail(e);
  if (std::string e = formats::writeFileAtomically(dir / "metrics.json", metrics); !e.empty()) return fail(e);

  if (errors.ate) {
    std::printf("ATE %.4f m RMSE over %zu pairs (SE(3)-aligned), %.4f m unaligned\n", errors.ate->rmse,
                errors.ate->pairs, errors.unalignedRmse.value_or(0.0));
  } else {
    std::fprintf(stderr, "explorb-report: no ATE: %s\n", errors.ateError.c_str());
  }
  std::printf("map.png background: %s\n", background.description.c_str());
  for (const report::InputFile& f : run.files) {
    if (f.status == report::FileStatus::Missing && !f.required) std::printf("%s: missing (optional)\n", f.name.c_str());
  }
  std::printf("wrote %s and %s\n", (dir / "metrics.json").c_str(), (dir / "map.png").c_str());
  if (run.defective()) {
    for (const report::InputFile& f : run.files) {
      if (!f.error.empty()) std::fprintf(stderr, "explorb-report: %s\n", f.error.c_str());
    }
    std::fprintf(stderr,
                 "explorb-report: the report is incomplete (metrics.json \"files\" and \"file_errors\" say why)\n");
    return 1;
  }
  return 0;
}
