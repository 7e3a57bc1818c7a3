#include "sim_bridge/simulator/app/WorldSetup.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "sim_bridge/simulator/world/ProceduralWorld.hpp"
#include "sim_bridge/simulator/world/WorldLoader.hpp"

namespace explorb::sim {

std::string defaultDataDir(const char* buildDefault) {
  const char* env = std::getenv("EXPLORB_DATA_DIR");
  return env != nullptr && *env != '\0' ? env : buildDefault;
}

std::variant<std::unique_ptr<LoadedWorld>, std::string> setUpWorld(const WorldChoice& choice) {
  const auto t0 = std::chrono::steady_clock::now();
  auto out = std::make_unique<LoadedWorld>();
  const std::string worldsDir = choice.dataDir + "/worlds";
  const bool awsFound =
      std::filesystem::exists(std::filesystem::path(worldsDir) / "small-house/worlds/small_house.world");
  const std::string name = choice.name.empty() ? (awsFound ? "house" : "procedural") : choice.name;
  if (name == "procedural") {
    out->world = proceduralWorld(choice.seed);
  } else {
    WorldLoadOptions options;
    options.dataDir = worldsDir;
    auto loaded = loadWorld(name, options);
    if (auto* e = std::get_if<std::string>(&loaded)) {
      std::string why = *e;
      if (!awsFound) {
        why += "\n  (no AWS worlds under " + worldsDir +
               ": set --data or EXPLORB_DATA_DIR to the folder holding worlds/, or use --world procedural)";
      }
      return why;
    }
    out->world = std::move(std::get<World>(loaded));
  }
  std::printf("%s\n", out->world.summary().c_str());
  for (const std::string& s : out->world.substitutions) std::printf("  substituted: %s\n", s.c_str());
  auto built = RayScene::build(out->world);
  if (auto* e = std::get_if<std::string>(&built)) return *e;
  out->scene = std::make_unique<RayScene>(std::move(std::get<RayScene>(built)));
  out->collider = std::make_unique<Collider>(out->world);
  out->loadMillis = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace explorb::sim
