#include "sim_bridge/simulator/world/FreeSpace.hpp"

#include <cmath>
#include <utility>

namespace explorb::sim {

int FreeSpaceGrid::cell(float x, float y) const {
  const auto c = static_cast<int>(std::floor((x - originX) / resolution));
  const auto r = static_cast<int>(std::floor((y - originY) / resolution));
  return (c < 0 || r < 0 || c >= cols || r >= rows) ? -1 : r * cols + c;
}

std::vector<std::uint8_t> FreeSpaceGrid::reachableFrom(float x, float y) const {
  std::vector<std::uint8_t> seen(occupied.size(), 0);
  const int start = cell(x, y);
  if (start < 0 || occupied[static_cast<std::size_t>(start)] != 0) return seen;
  std::vector<int> stack{start};
  seen[static_cast<std::size_t>(start)] = 1;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const int c = i % cols, r = i / cols;
    for (const auto& [dc, dr] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      if (c + dc < 0 || r + dr < 0 || c + dc >= cols || r + dr >= rows) continue;
      const int j = (r + dr) * cols + c + dc;
      auto& s = seen[static_cast<std::size_t>(j)];
      if (s == 0 && occupied[static_cast<std::size_t>(j)] == 0) {
        s = 1;
        stack.push_back(j);
      }
    }
  }
  return seen;
}

FreeSpaceGrid rasteriseCollision(const World& world, const std::vector<float>& heights, float resolution,
                                 float margin) {
  FreeSpaceGrid g;
  g.originX = world.minX - margin;
  g.originY = world.minY - margin;
  g.resolution = resolution;
  g.cols = static_cast<int>(std::ceil((world.maxX - world.minX + 2 * margin) / resolution)) + 1;
  g.rows = static_cast<int>(std::ceil((world.maxY - world.minY + 2 * margin) / resolution)) + 1;
  g.occupied.assign(static_cast<std::size_t>(g.cols) * static_cast<std::size_t>(g.rows), 0);
  for (const Mesh& m : world.collision) {
    for (const auto& t : m.triangles) {
      for (const float z : heights) {
        Vec3f cut[3];
        int n = 0;
        for (int e = 0; e < 3 && n < 2; ++e) {  // where the edges cross z
          const Vec3f& a = m.vertices[t[static_cast<std::size_t>(e)]];
          const Vec3f& b = m.vertices[t[static_cast<std::size_t>((e + 1) % 3)]];
          if ((a.z - z) * (b.z - z) > 0 || a.z == b.z) continue;
          const float s = (z - a.z) / (b.z - a.z);
          cut[n++] = Vec3f{a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), z};
        }
        if (n < 2) continue;
        const float length = std::hypot(cut[1].x - cut[0].x, cut[1].y - cut[0].y);
        const int steps = static_cast<int>(length / (resolution / 4)) + 1;
        for (int k = 0; k <= steps; ++k) {
          const float s = static_cast<float>(k) / static_cast<float>(steps);
          const int i = g.cell(cut[0].x + s * (cut[1].x - cut[0].x), cut[0].y + s * (cut[1].y - cut[0].y));
          if (i >= 0) g.occupied[static_cast<std::size_t>(i)] = 1;
        }
      }
    }
  }
  return g;
}

}  // namespace explorb::sim
