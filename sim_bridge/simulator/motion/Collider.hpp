#pragma once
// The robot's footprint against the world: the collision meshes cut at a few heights of the base
// (floor excluded) into 2D wall segments, bucketed in a grid for fast queries. A circular
// footprint of radius r collides when any segment comes closer than r to its centre.
#include <cstdint>
#include <vector>

#include "sim_bridge/simulator/world/World.hpp"

namespace explorb::sim {

class Collider {
 public:
  // Slices at z = heights (m); default: 0.05 to 0.45 m, the Kobuki-class base and its sensors.
  explicit Collider(const World& world, const std::vector<float>& heights = {0.05F, 0.15F, 0.25F, 0.35F, 0.45F},
                    float bucket = 0.5F);

  [[nodiscard]] bool collides(double x, double y, double radius) const;
  // Distance from (x, y) to the nearest segment within `searchRadius` (infinity if none).
  [[nodiscard]] double clearance(double x, double y, double searchRadius) const;
  [[nodiscard]] std::size_t segments() const noexcept { return segments_.size(); }

 private:
  struct Segment {
    float ax, ay, bx, by;
  };
  void insert(const Segment& s);
  [[nodiscard]] int bucketOf(double x, double y) const;

  double originX_{0}, originY_{0}, bucket_{0.5};
  int cols_{0}, rows_{0};
  std::vector<Segment> segments_;
  std::vector<std::vector<std::uint32_t>> buckets_;  // segment indices per cell (a segment in every cell it crosses)
};

}  // namespace explorb::sim
