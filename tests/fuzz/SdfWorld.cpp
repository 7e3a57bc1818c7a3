// Fuzzes the SDF world loader (sim_bridge/simulator/world/WorldLoader loadWorld). One input is a
// small world package, cut at lines "=== next file" into worlds/w.world, models/Thing_01/model.sdf
// and models/Thing_01/meshes/thing.dae (each written only when its part is there), so includes,
// model:// look-ups, poses and meshes are all reachable. Any package gives a World or an error
// naming the file; a World's triangles index its own vertices, one uv per vertex or none, and
// materials and textures it has. Seeds: the unit tests' synthetic worlds (WorldLoaderTest.cpp).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>

#include "sim_bridge/simulator/world/WorldLoader.hpp"
#include "tests/fuzz/FuzzSupport.hpp"

using namespace explorb::sim;
namespace fs = std::filesystem;

namespace {

void checkMeshes(const World& w, const std::vector<Mesh>& meshes) {
  for (const Mesh& m : meshes) {
    for (const auto& t : m.triangles) {
      for (std::uint32_t i : t) {
        if (i >= m.vertices.size()) __builtin_trap();
      }
    }
    if (!m.uvs.empty() && m.uvs.size() != m.vertices.size()) __builtin_trap();
    if (m.material < 0 || static_cast<std::size_t>(m.material) >= w.materials.size()) __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path root = explorb::fuzz::Scratch::dir() / "package";
  std::error_code ec;
  fs::remove_all(root, ec);
  const char* names[] = {"worlds/w.world", "models/Thing_01/model.sdf", "models/Thing_01/meshes/thing.dae"};
  const auto parts = explorb::fuzz::splitParts(explorb::fuzz::bytesOf(data, size), "=== next file", 3);
  for (std::size_t i = 0; i < parts.size(); ++i) explorb::fuzz::writeFile(root / names[i], parts[i]);
  WorldLoadOptions options;
  const std::string path = (root / names[0]).string();
  const auto r = loadWorld(path, options);
  if (const auto* w = std::get_if<World>(&r)) {
    checkMeshes(*w, w->visual);
    checkMeshes(*w, w->collision);
    for (const Material& m : w->materials) {
      if (m.texture < -1 || m.texture >= static_cast<int>(w->textures.size())) __builtin_trap();
    }
  } else if (std::get<std::string>(r).find(path) == std::string::npos) {
    __builtin_trap();
  }
  return 0;
}
