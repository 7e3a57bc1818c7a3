// Fuzzes the g2o reader (drivers/formats/G2o): any text gives a pose graph or an error naming the
// source and line. A graph it accepts has edges between its own vertices, finite non-negative
// weights and rotations, and survives writeG2o -> readG2o. Seed: writeG2o of a small graph
// (SeedWriter.cpp).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <variant>

#include "drivers/formats/G2o.hpp"

using namespace explorb::formats;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  const auto r = readG2o(in, "fuzz.g2o");
  const auto* g = std::get_if<PoseGraph>(&r);
  if (g == nullptr) {
    if (std::get<std::string>(r).rfind("fuzz.g2o", 0) != 0) __builtin_trap();
    return 0;
  }
  const int n = static_cast<int>(g->vertices.size());
  for (const Vertex& v : g->vertices) {
    if (!v.Twc.matrix().allFinite()) __builtin_trap();
  }
  for (const Edge& e : g->edges) {
    if (e.from < 0 || e.from >= n || e.to < 0 || e.to >= n || !std::isfinite(e.weight) || e.weight < 0)
      __builtin_trap();
  }
  std::ostringstream out;
  writeG2o(out, *g);
  std::istringstream back(out.str());
  const auto again = readG2o(back, "rewritten.g2o");
  if (!std::holds_alternative<PoseGraph>(again)) __builtin_trap();
  const auto& h = std::get<PoseGraph>(again);
  if (h.vertices.size() != g->vertices.size() || h.edges.size() != g->edges.size()) __builtin_trap();
  return 0;
}
