#include "sim_bridge/simulator/motion/Collider.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace explorb::sim {
namespace {

double pointSegment(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double cx = ax + t * dx - px, cy = ay + t * dy - py;
  return std::sqrt(cx * cx + cy * cy);
}

}  // namespace

Collider::Collider(const World& world, const std::vector<float>& heights, float bucket)
    : bucket_(static_cast<double>(bucket)) {
  const double margin = 2.0;
  originX_ = static_cast<double>(world.minX) - margin;
  originY_ = static_cast<double>(world.minY) - margin;
  cols_ = std::max(1, static_cast<int>(std::ceil((static_cast<double>(world.maxX) - originX_ + margin) / bucket_)));
  rows_ = std::max(1, static_cast<int>(std::ceil((static_cast<double>(world.maxY) - originY_ + margin) / bucket_)));
  buckets_.resize(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_));
  for (const Mesh& m : world.collision) {
    for (const auto& tri : m.triangles) {
      const Vec3f* p[3] = {&m.vertices[tri[0]], &m.vertices[tri[1]], &m.vertices[tri[2]]};
      for (float h : heights) {
        // The points where the triangle's edges cross z = h (a crossing triangle has two).
        float pts[4];
        int n = 0;
        for (int e = 0; e < 3 && n < 4; ++e) {
          const Vec3f& a = *p[e];
          const Vec3f& b = *p[(e + 1) % 3];
          if ((a.z - h) * (b.z - h) >= 0 || a.z == b.z) continue;
          const float t = (h - a.z) / (b.z - a.z);
          pts[n++] = a.x + t * (b.x - a.x);
          pts[n++] = a.y + t * (b.y - a.y);
        }
        if (n == 4) insert({pts[0], pts[1], pts[2], pts[3]});
      }
    }
  }
}

int Collider::bucketOf(double x, double y) const {
  const int c = static_cast<int>(std::floor((x - originX_) / bucket_));
  const int r = static_cast<int>(std::floor((y - originY_) / bucket_));
  if (c < 0 || r < 0 || c >= cols_ || r >= rows_) return -1;
  return r * cols_ + c;
}

void Collider::insert(const Segment& s) {
  const auto index = static_cast<std::uint32_t>(segments_.size());
  segments_.push_back(s);
  // Every bucket the segment's bounding box touches (segments are short: mesh triangles).
  auto col = [&](float x) { return static_cast<int>(std::floor((static_cast<double>(x) - originX_) / bucket_)); };
  auto row = [&](float y) { return static_cast<int>(std::floor((static_cast<double>(y) - originY_) / bucket_)); };
  const int c0 = col(std::min(s.ax, s.bx)), c1 = col(std::max(s.ax, s.bx));
  const int r0 = row(std::min(s.ay, s.by)), r1 = row(std::max(s.ay, s.by));
  for (int r = std::max(r0, 0); r <= std::min(r1, rows_ - 1); ++r) {
    for (int c = std::max(c0, 0); c <= std::min(c1, cols_ - 1); ++c) {
      buckets_[static_cast<std::size_t>(r * cols_ + c)].push_back(index);
    }
  }
}

double Collider::clearance(double x, double y, double searchRadius) const {
  double best = std::numeric_limits<double>::infinity();
  const int reach = static_cast<int>(std::ceil(searchRadius / bucket_));
  const int c = static_cast<int>(std::floor((x - originX_) / bucket_));
  const int r = static_cast<int>(std::floor((y - originY_) / bucket_));
  for (int rr = std::max(r - reach, 0); rr <= std::min(r + reach, rows_ - 1); ++rr) {
    for (int cc = std::max(c - reach, 0); cc <= std::min(c + reach, cols_ - 1); ++cc) {
      for (std::uint32_t i : buckets_[static_cast<std::size_t>(rr * cols_ + cc)]) {
        const Segment& s = segments_[i];
        best = std::min(best, pointSegment(x, y, s.ax, s.ay, s.bx, s.by));
      }
    }
  }
  return best;
}

bool Collider::collides(double x, double y, double radius) const {
  if (bucketOf(x, y) < 0) return true;  // outside the world's grid: nowhere to be
  return clearance(x, y, radius) < radius;
}

}  // namespace explorb::sim
