// Fuzzes the COLLADA import (sim_bridge/simulator/world/MeshImport importMeshFile, Assimp with the
// loader's settings) on a .dae file: any file gives meshes or an error. Imported meshes must be
// usable by the renderer: triangles index their own vertices, one uv per vertex or none, a
// material the file has. Seeds: small hand-written COLLADA files (a textured quad, a coloured box)
// of the form the AWS worlds' DAE files take.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "sim_bridge/simulator/world/MeshImport.hpp"
#include "tests/fuzz/FuzzSupport.hpp"

using namespace explorb::sim::detail;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = explorb::fuzz::Scratch::dir() / "mesh.dae";
  explorb::fuzz::writeFile(path, explorb::fuzz::bytesOf(data, size));
  std::string error;
  const std::optional<LocalFile> f = importMeshFile(path, error);
  if (!f) return 0;
  for (const LocalMesh& m : f->meshes) {
    for (const auto& t : m.triangles) {
      for (std::uint32_t i : t) {
        if (i >= m.vertices.size()) __builtin_trap();
      }
    }
    if (!m.uvs.empty() && m.uvs.size() != m.vertices.size()) __builtin_trap();
    if (m.material < -1 || m.material >= static_cast<int>(f->materials.size())) __builtin_trap();
  }
  return 0;
}
