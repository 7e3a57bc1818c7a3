#include "sim_bridge/render/Sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace explorb::sim {
namespace {

struct Rgb {
  float r, g, b;
};

// Bilinear, repeating texture lookup; v is flipped (row = (1 - v) * H) as the COLLADA UVs need.
Rgb sampleTexture(const cv::Mat& tex, float u, float v) {
  const float x = (u - std::floor(u)) * static_cast<float>(tex.cols) - 0.5F;
  const float y = (1.0F - (v - std::floor(v))) * static_cast<float>(tex.rows) - 0.5F;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
  auto at = [&](int xi, int yi) {
    xi = ((xi % tex.cols) + tex.cols) % tex.cols;
    yi = ((yi % tex.rows) + tex.rows) % tex.rows;
    const cv::Vec3b p = tex.at<cv::Vec3b>(yi, xi);
    return Rgb{p[0] / 255.0F, p[1] / 255.0F, p[2] / 255.0F};
  };
  const Rgb a = at(x0, y0), b = at(x0 + 1, y0), c = at(x0, y0 + 1), d = at(x0 + 1, y0 + 1);
  auto mix = [&](float p, float q, float r, float s) {
    return (p * (1 - fx) + q * fx) * (1 - fy) + (r * (1 - fx) + s * fx) * fy;
  };
  return {mix(a.r, b.r, c.r, d.r), mix(a.g, b.g, c.g, d.g), mix(a.b, b.b, c.b, d.b)};
}

Rgb albedo(const World& world, const Mesh& mesh, const Hit& h) {
  if (mesh.material < 0 || static_cast<std::size_t>(mesh.material) >= world.materials.size()) return {0.8F, 0.8F, 0.8F};
  const Material& m = world.materials[static_cast<std::size_t>(mesh.material)];
  if (m.texture >= 0 && !mesh.uvs.empty()) {
    const auto& tri = mesh.triangles[h.triangle];
    const Vec2f& a = mesh.uvs[tri[0]];
    const Vec2f& b = mesh.uvs[tri[1]];
    const Vec2f& c = mesh.uvs[tri[2]];
    const float w = 1.0F - h.u - h.v;
    return sampleTexture(world.textures[static_cast<std::size_t>(m.texture)], w * a.u + h.u * b.u + h.v * c.u,
                         w * a.v + h.u * b.v + h.v * c.v);
  }
  return {m.diffuse[0], m.diffuse[1], m.diffuse[2]};
}

std::uint8_t toByte(float v) { return static_cast<std::uint8_t>(std::clamp(v, 0.0F, 1.0F) * 255.0F + 0.5F); }

}  // namespace

void renderRgbd(const RayScene& scene, const World& world, const CameraModel& cam, const BasePose& pose,
                std::mt19937_64& rng, RgbdImage& out) {
  out.color.create(cam.height, cam.width, CV_8UC3);
  out.depth.create(cam.height, cam.width, CV_16UC1);
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  // Camera optical frame: z forward (heading), x right, y down. World: x forward, y left, z up.
  const Vec3f origin{static_cast<float>(pose.x + cam.mountForward * c), static_cast<float>(pose.y + cam.mountForward * s),
                     static_cast<float>(cam.mountHeight)};
  const float fwd[3] = {static_cast<float>(c), static_cast<float>(s), 0};
  const float right[3] = {static_cast<float>(s), static_cast<float>(-c), 0};
  const float down[3] = {0, 0, -1};
  cv::Mat_<float> zdepth(cam.height, cam.width, 0.0F);  // metres along the optical axis

  alignas(64) RTCRayHit16 rays;
  alignas(64) int valid[16];
  alignas(64) float zscale[16];
  for (int ty = 0; ty < cam.height; ty += 4) {
    for (int tx = 0; tx < cam.width; tx += 4) {
      for (int k = 0; k < 16; ++k) {
        const int px = tx + k % 4, py = ty + k / 4;
        valid[k] = px < cam.width && py < cam.height ? -1 : 0;
        const float a = static_cast<float>((px - cam.cx) / cam.fx), b = static_cast<float>((py - cam.cy) / cam.fy);
        float d[3] = {fwd[0] + a * right[0] + b * down[0], fwd[1] + a * right[1] + b * down[1], fwd[2] + a * right[2] + b * down[2]};
        const float n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        zscale[k] = 1.0F / n;  // optical-axis depth = t / n for a unit ray
        rays.ray.org_x[k] = origin.x;
        rays.ray.org_y[k] = origin.y;
        rays.ray.org_z[k] = origin.z;
        rays.ray.dir_x[k] = d[0] / n;
        rays.ray.dir_y[k] = d[1] / n;
        rays.ray.dir_z[k] = d[2] / n;
        rays.ray.tnear[k] = 0.0F;
        rays.ray.tfar[k] = static_cast<float>(cam.maxDepth * 4);
        rays.ray.time[k] = 0;
        rays.ray.mask[k] = std::numeric_limits<unsigned>::max();
        rays.ray.id[k] = static_cast<unsigned>(k);
        rays.ray.flags[k] = 0;
        rays.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      }
      scene.intersect16(valid, rays);
      for (int k = 0; k < 16; ++k) {
        if (valid[k] == 0) continue;
        const int px = tx + k % 4, py = ty + k / 4;
        cv::Vec3b& rgb = out.color.at<cv::Vec3b>(py, px);
        if (rays.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) {
          rgb = {0, 0, 0};
          continue;
        }
        Hit h;
        h.t = rays.ray.tfar[k];
        h.mesh = rays.hit.geomID[k];
        h.triangle = rays.hit.primID[k];
        h.u = rays.hit.u[k];
        h.v = rays.hit.v[k];
        const float nx = rays.hit.Ng_x[k], ny = rays.hit.Ng_y[k], nz = rays.hit.Ng_z[k];
        const float nn = std::sqrt(nx * nx + ny * ny + nz * nz);
        // Lambert with the normal facing the camera (mesh normals are inconsistently oriented).
        const float lambert = nn > 0 ? std::fabs(nx * rays.ray.dir_x[k] + ny * rays.ray.dir_y[k] + nz * rays.ray.dir_z[k]) / nn : 1.0F;
        const float shade = static_cast<float>(cam.ambient) + static_cast<float>(1 - cam.ambient) * lambert;
        const Rgb a = albedo(world, *scene.meshes()[h.mesh], h);
        rgb = {toByte(a.r * shade), toByte(a.g * shade), toByte(a.b * shade)};
        zdepth(py, px) = h.t * zscale[k];
      }
    }
  }

  std::normal_distribution<double> unit(0.0, 1.0);
  const bool noisy = cam.noiseA > 0 || cam.noiseB > 0;
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      double z = zdepth(y, x);
      bool ok = z >= cam.minDepth && z <= cam.maxDepth;
      if (ok && cam.discontinuity > 0) {
        const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
        for (const auto& q : nb) {  // a much nearer neighbour: we are in the shadow of its edge
          if (q[0] < 0 || q[1] < 0 || q[0] >= cam.width || q[1] >= cam.height) continue;
          const double zn = zdepth(q[1], q[0]);
          if (zn > 0 && z > zn * (1 + cam.discontinuity)) ok = false;
        }
      }
      if (ok && noisy) z += (cam.noiseA + cam.noiseB * (z - 0.4) * (z - 0.4)) * unit(rng);
      out.depth.at<std::uint16_t>(y, x) = ok ? static_cast<std::uint16_t>(std::lround(z * 1000.0)) : 0;
    }
  }
}

void castScan(const RayScene& scene, const LidarModel& lidar, const BasePose& pose, std::mt19937_64& rng,
              std::vector<float>& ranges) {
  ranges.resize(static_cast<std::size_t>(lidar.beams));
  std::normal_distribution<double> noise(0.0, lidar.sigma > 0 ? lidar.sigma : 1.0);
  const Vec3f origin{static_cast<float>(pose.x), static_cast<float>(pose.y), static_cast<float>(lidar.height)};
  for (int i = 0; i < lidar.beams; ++i) {
    const double a = pose.yaw - M_PI + 2 * M_PI * i / lidar.beams;
    const Vec3f dir{static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)), 0.0F};
    const Hit h = scene.intersect(origin, dir, static_cast<float>(lidar.minRange), static_cast<float>(lidar.maxRange));
    double r = h.valid ? static_cast<double>(h.t) : std::numeric_limits<double>::infinity();
    if (h.valid && lidar.sigma > 0) r = std::clamp(r + noise(rng), lidar.minRange, lidar.maxRange);
    ranges[static_cast<std::size_t>(i)] = static_cast<float>(r);
  }
}

}  // namespace explorb::sim
