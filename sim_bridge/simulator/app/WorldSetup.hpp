#pragma once
// What every explorb-sim command starts from: the world chosen on the command line (an AWS world
// by name, a .world path, or the built-in procedural world), its ray-cast scene and its collider,
// built once. Without an explicit --world the house is used when the AWS worlds are found, else
// the procedural world (SPEC section 6: the main job runs on a clone without ../shared).
#include <cstdint>
#include <memory>
#include <string>
#include <variant>

#include "sim_bridge/simulator/motion/Collider.hpp"
#include "sim_bridge/simulator/render/RayScene.hpp"
#include "sim_bridge/simulator/world/World.hpp"

namespace explorb::sim {

struct WorldChoice {
  std::string name;     // "house", "bookstore", "procedural", a .world path, or empty = default
  std::string dataDir;  // the folder holding worlds/
  std::uint32_t seed{1};
};

// The data folder when none is given: $EXPLORB_DATA_DIR, else the build's default.
std::string defaultDataDir(const char* buildDefault);

struct LoadedWorld {
  World world;
  std::unique_ptr<RayScene> scene;  // points into world: declared after it, destroyed before it
  std::unique_ptr<Collider> collider;
  double loadMillis{0};
};

// Loads and prepares the world; the error text names what failed (and where the AWS worlds were
// looked for when they are missing). Prints the world's one-line summary and its substitutions.
std::variant<std::unique_ptr<LoadedWorld>, std::string> setUpWorld(const WorldChoice& choice);

}  // namespace explorb::sim
