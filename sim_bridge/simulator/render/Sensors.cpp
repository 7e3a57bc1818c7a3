#include "sim_bridge/simulator/render/Sensors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

namespace explorb::sim {
namespace {

struct Rgb {
  float r, g, b;
};

// A mesh's shading inputs, resolved once per frame so that the per-pixel path is plain pointer
// arithmetic (no material/texture index checks, no cv::Mat::at).
struct TextureLevel {
  const std::uint8_t* texels{nullptr};  // CV_8UC3 RGB, row-major with `step`
  std::size_t step{0};
  int cols{0}, rows{0};
};
struct Surface {
  std::array<TextureLevel, RayScene::kMaxMipLevels> levels{};  // levels[0].texels == nullptr: plain colour
  int levelCount{0};
  float texelsPerUv{0};                          // sqrt(cols * rows) of level 0
  const std::array<Vec2f, 3>* corners{nullptr};  // RayScene::cornerUvs(), per triangle
  const float* uvPerMetre{nullptr};              // RayScene::uvPerMetre(), per triangle
  Rgb diffuse{0.8F, 0.8F, 0.8F};                 // the plain colour (also the ceiling's and a bad material's)
  [[nodiscard]] bool textured() const noexcept { return levelCount > 0; }
};

std::vector<Surface> surfacesOf(const RayScene& scene, const World& world) {
  std::vector<Surface> out(scene.meshes().size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Mesh& mesh = *scene.meshes()[i];
    Surface& s = out[i];
    if (mesh.material < 0 || static_cast<std::size_t>(mesh.material) >= world.materials.size()) continue;
    const Material& m = world.materials[static_cast<std::size_t>(mesh.material)];
    s.diffuse = {m.diffuse[0], m.diffuse[1], m.diffuse[2]};
    const auto& corners = scene.cornerUvs(static_cast<std::uint32_t>(i));
    if (m.texture < 0 || static_cast<std::size_t>(m.texture) >= world.textures.size() || corners.empty()) continue;
    const std::vector<cv::Mat>& levels = scene.textureLevels(static_cast<std::size_t>(m.texture));
    if (levels.empty() || levels[0].type() != CV_8UC3) continue;
    for (const cv::Mat& l : levels)
      s.levels[static_cast<std::size_t>(s.levelCount++)] = {l.data, l.step[0], l.cols, l.rows};
    s.texelsPerUv = std::sqrt(static_cast<float>(levels[0].cols) * static_cast<float>(levels[0].rows));
    s.corners = corners.data();
    s.uvPerMetre = scene.uvPerMetre(static_cast<std::uint32_t>(i)).data();
  }
  return out;
}

// floor(log2(x)) for x >= 1 from the float's exponent bits (no libm call); 0 below 1.
inline int floorLog2(float x) {
  if (!(x >= 1.0F)) return 0;
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return static_cast<int>((bits >> 23) & 0xFF) - 127;
}

// A tile's hits, SoA: what shading and depth need (16 x 16 pixels: the staged texture
// prefetches below need many pixels in flight).
constexpr int kTile = 16;
constexpr int kTileRays = kTile * kTile;
struct TileHits {
  std::array<std::uint32_t, kTileRays> geom, prim;
  std::array<float, kTileRays> t, u, v, nx, ny, nz, dx, dy, dz, zscale;
};

// Where pixel k's bilinear taps are: two row pointers, two byte offsets and the weights.
struct Taps {
  std::array<const std::uint8_t*, kTileRays> r0, r1;
  std::array<std::uint32_t, kTileRays> xa, xb;
  std::array<float, kTileRays> fx, fy;
};

// A tile's albedo, SoA (0 where nothing was hit).
struct Albedo {
  std::array<float, kTileRays> r, g, b;
  std::array<bool, kTileRays> textured;
};

// floor() for the small magnitudes of texture coordinates, without a libm call.
inline float floorSmall(float v) {
  const float t = static_cast<float>(static_cast<int>(v));
  return t > v ? t - 1.0F : t;
}

// The fractional part in [0, 1]; non-finite or absurd coordinates (broken UVs) map to 0.
inline float wrapUnit(float v) { return std::fabs(v) < 1e6F ? v - floorSmall(v) : 0.0F; }

// A bilinear tap index in [-1, n] wrapped into [0, n) (repeat), without a division.
inline int wrapIndex(int i, int n) { return i < 0 ? i + n : (i >= n ? i - n : i); }

// Bilinear, repeating texture lookup, split in two so that the texels can be prefetched between:
// tapsAt() finds the four taps of the triangle's interpolated UV (v is flipped, row = (1 - v) * H,
// as the COLLADA UVs need), bilinear() blends them.
void tapsAt(const Surface& surface, int level, std::uint32_t triangle, float bu, float bv, std::size_t k, Taps& t) {
  const TextureLevel& s = surface.levels[static_cast<std::size_t>(level)];
  const auto& [a, b, c] = surface.corners[triangle];
  const float w = 1.0F - bu - bv;
  const float u = w * a.u + bu * b.u + bv * c.u, v = w * a.v + bu * b.v + bv * c.v;
  const float x = wrapUnit(u) * static_cast<float>(s.cols) - 0.5F;                     // in [-0.5, cols - 0.5]
  const float y = (1.0F - wrapUnit(v)) * static_cast<float>(s.rows) - 0.5F;            // in [-0.5, rows - 0.5]
  const int x0 = static_cast<int>(x + 1.0F) - 1, y0 = static_cast<int>(y + 1.0F) - 1;  // floor, as x, y > -1
  t.fx[k] = x - static_cast<float>(x0);
  t.fy[k] = y - static_cast<float>(y0);
  t.r0[k] = s.texels + static_cast<std::size_t>(wrapIndex(y0, s.rows)) * s.step;
  t.r1[k] = s.texels + static_cast<std::size_t>(wrapIndex(y0 + 1, s.rows)) * s.step;
  t.xa[k] = 3 * static_cast<std::uint32_t>(wrapIndex(x0, s.cols));
  t.xb[k] = 3 * static_cast<std::uint32_t>(wrapIndex(x0 + 1, s.cols));
}

Rgb bilinear(const Taps& t, std::size_t k) {
  constexpr float kByte = 1.0F / 255.0F;
  const float fx = t.fx[k], fy = t.fy[k];
  const float wa = (1 - fx) * (1 - fy) * kByte, wb = fx * (1 - fy) * kByte, wc = (1 - fx) * fy * kByte,
              wd = fx * fy * kByte;
  const std::uint8_t *r0 = t.r0[k], *r1 = t.r1[k];
  const std::uint32_t xa = t.xa[k], xb = t.xb[k];
  auto mix = [&](std::uint32_t ch) {
    return wa * r0[xa + ch] + wb * r0[xb + ch] + wc * r1[xa + ch] + wd * r1[xb + ch];
  };
  return {mix(0), mix(1), mix(2)};
}

// v already scaled to 0..255.
std::uint8_t toByte255(float v) { return static_cast<std::uint8_t>(std::min(std::max(v, 0.0F), 255.0F) + 0.5F); }

// The camera's rays for one frame: pixel (x, y) looks along fwd + a[x] right + b[y] down, which
// only rotates with the base's yaw, so the per-pixel work is two table reads and a vectorised sqrt.
struct Rays {
  Vec3f origin;
  float c{1}, s{0};         // heading; fwd = (c, s, 0), right = (s, -c, 0), down = (0, 0, -1)
  std::vector<float> a, b;  // (x - cx) / fx per column, (y - cy) / fy per row
};

Rays raysOf(const CameraModel& cam, const BasePose& pose) {
  Rays r;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  // Camera optical frame: z forward (heading), x right, y down. World: x forward, y left, z up.
  r.origin = {static_cast<float>(pose.x + cam.mountForward * c), static_cast<float>(pose.y + cam.mountForward * s),
              static_cast<float>(cam.mountHeight)};
  r.c = static_cast<float>(c);
  r.s = static_cast<float>(s);
  r.a.resize(static_cast<std::size_t>(cam.width));
  r.b.resize(static_cast<std::size_t>(cam.height));
  for (int x = 0; x < cam.width; ++x) r.a[static_cast<std::size_t>(x)] = static_cast<float>((x - cam.cx) / cam.fx);
  for (int y = 0; y < cam.height; ++y) r.b[static_cast<std::size_t>(y)] = static_cast<float>((y - cam.cy) / cam.fy);
  return r;
}

// Packet q of a tile: 4x4 pixels from (qx, qy), lane k at (qx + k % 4, qy + k / 4). Lanes outside
// the image repeat its last column/row (and are not traced).
void tracePacket(const RayScene& scene, const Rays& r, const CameraModel& cam, int qx, int qy, int tx, int ty,
                 TileHits& h) {
  alignas(64) RTCRayHit16 rays;
  alignas(64) int valid[16];
  alignas(64) float a[16], b[16];
  for (int k = 0; k < 16; ++k) {
    const int px = qx + k % 4, py = qy + k / 4;
    valid[k] = px < cam.width && py < cam.height ? -1 : 0;
    a[k] = r.a[static_cast<std::size_t>(std::min(px, cam.width - 1))];
    b[k] = r.b[static_cast<std::size_t>(std::min(py, cam.height - 1))];
  }
  const float tfar = static_cast<float>(cam.maxDepth * 4);
  for (int k = 0; k < 16; ++k) {  // plain SoA arithmetic: vectorised (sqrt without errno, see CMakeLists)
    const float inv = 1.0F / std::sqrt(1.0F + a[k] * a[k] + b[k] * b[k]);
    rays.ray.org_x[k] = r.origin.x;
    rays.ray.org_y[k] = r.origin.y;
    rays.ray.org_z[k] = r.origin.z;
    rays.ray.dir_x[k] = (r.c + a[k] * r.s) * inv;
    rays.ray.dir_y[k] = (r.s - a[k] * r.c) * inv;
    rays.ray.dir_z[k] = -b[k] * inv;
    rays.ray.tnear[k] = 0.0F;
    rays.ray.tfar[k] = tfar;
    rays.ray.time[k] = 0;
    rays.ray.mask[k] = std::numeric_limits<unsigned>::max();
    rays.ray.id[k] = static_cast<unsigned>(k);
    rays.ray.flags[k] = 0;
    rays.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    b[k] = inv;  // reused: optical-axis depth = t / |d| for a unit ray
  }
  // Primary rays of a 4x4 block share the origin and nearly the direction: Embree's coherent mode
  // traverses them as one frustum (measured 3x faster than the default incoherent packet mode).
  scene.intersect16(valid, rays, true);
  for (int k = 0; k < 16; ++k) {
    const auto lk = static_cast<std::size_t>((qy - ty + k / 4) * kTile + (qx - tx + k % 4));
    h.geom[lk] = valid[k] != 0 ? rays.hit.geomID[k] : RTC_INVALID_GEOMETRY_ID;
    h.prim[lk] = rays.hit.primID[k];
    h.t[lk] = rays.ray.tfar[k];
    h.u[lk] = rays.hit.u[k];
    h.v[lk] = rays.hit.v[k];
    h.nx[lk] = rays.hit.Ng_x[k];
    h.ny[lk] = rays.hit.Ng_y[k];
    h.nz[lk] = rays.hit.Ng_z[k];
    h.dx[lk] = rays.ray.dir_x[k];
    h.dy[lk] = rays.ray.dir_y[k];
    h.dz[lk] = rays.ray.dir_z[k];
    h.zscale[lk] = b[k];
  }
}

// A kTile x kTile tile as 4x4 packets.
void traceTile(const RayScene& scene, const Rays& r, const CameraModel& cam, int tx, int ty, TileHits& h) {
  constexpr int kPerRow = kTile / 4;
  for (int q = 0; q < kPerRow * kPerRow; ++q)
    tracePacket(scene, r, cam, tx + 4 * (q % kPerRow), ty + 4 * (q / kPerRow), tx, ty, h);
}

// The texture lookups are a chain of dependent cache misses (the triangle's UVs -> texels, in
// textures far larger than the cache). Shading a tile in stages, each issuing the next stage's
// prefetches for the whole tile, overlaps those misses instead of paying them one by one; the
// arithmetic that needs no lookup runs last, over plain arrays the compiler vectorises.
// The mip level is the one whose texels are no smaller than the pixel's footprint on the surface
// (depth / f, stretched by the obliquity; isotropic, rounded down: slightly sharp rather than blurred).
void albedoTile(const TileHits& h, const std::vector<Surface>& surfaces, float invFocal, Albedo& out) {
  for (std::size_t k = 0; k < kTileRays; ++k) {
    if (h.geom[k] == RTC_INVALID_GEOMETRY_ID) continue;
    const Surface& s = surfaces[h.geom[k]];
    if (s.textured()) {
      __builtin_prefetch(&s.corners[h.prim[k]]);
      __builtin_prefetch(&s.uvPerMetre[h.prim[k]]);
    }
  }
  Taps taps;
  for (std::size_t k = 0; k < kTileRays; ++k) {
    out.textured[k] = false;
    out.r[k] = out.g[k] = out.b[k] = 0;
    if (h.geom[k] == RTC_INVALID_GEOMETRY_ID) continue;
    const Surface& s = surfaces[h.geom[k]];
    if (!s.textured()) {
      out.r[k] = s.diffuse.r;
      out.g[k] = s.diffuse.g;
      out.b[k] = s.diffuse.b;
      continue;
    }
    out.textured[k] = true;
    const float nx = h.nx[k], ny = h.ny[k], nz = h.nz[k];
    const float nn = std::sqrt(nx * nx + ny * ny + nz * nz);
    const float facing = nn > 0 ? std::max(std::fabs(nx * h.dx[k] + ny * h.dy[k] + nz * h.dz[k]) / nn, 0.05F) : 1.0F;
    const float footprint = h.t[k] * h.zscale[k] * invFocal / std::sqrt(facing);  // m per pixel on the surface
    const float texelsPerPixel = s.uvPerMetre[h.prim[k]] * s.texelsPerUv * footprint;
    const int level = std::min(floorLog2(texelsPerPixel), s.levelCount - 1);
    tapsAt(s, level, h.prim[k], h.u[k], h.v[k], k, taps);
    __builtin_prefetch(taps.r0[k] + taps.xa[k]);
    __builtin_prefetch(taps.r0[k] + taps.xb[k]);
    __builtin_prefetch(taps.r1[k] + taps.xa[k]);
    __builtin_prefetch(taps.r1[k] + taps.xb[k]);
  }
  for (std::size_t k = 0; k < kTileRays; ++k) {
    if (!out.textured[k]) continue;
    const Rgb a = bilinear(taps, k);
    out.r[k] = a.r;
    out.g[k] = a.g;
    out.b[k] = a.b;
  }
}

// Lambert + ambient on the albedo, and the optical-axis depth (0 where nothing was hit).
void shadeTile(const TileHits& h, const std::vector<Surface>& surfaces, const CameraModel& cam, int tx, int ty,
               RgbdImage& out, cv::Mat_<float>& zdepth) {
  Albedo albedo;
  albedoTile(h, surfaces, static_cast<float>(2.0 / (cam.fx + cam.fy)), albedo);
  const float ambient = static_cast<float>(cam.ambient), diffuse = 1.0F - ambient;
  alignas(64) std::array<float, kTileRays> z, shade;
  for (std::size_t k = 0; k < kTileRays; ++k) {
    const bool hit = h.geom[k] != RTC_INVALID_GEOMETRY_ID;
    const float nx = h.nx[k], ny = h.ny[k], nz = h.nz[k];
    const float nn = nx * nx + ny * ny + nz * nz;
    // Lambert with the normal facing the camera (mesh normals are inconsistently oriented).
    const float lambert = nn > 0 ? std::fabs(nx * h.dx[k] + ny * h.dy[k] + nz * h.dz[k]) / std::sqrt(nn) : 1.0F;
    shade[k] = (ambient + diffuse * lambert) * 255.0F;
    z[k] = hit ? h.t[k] * h.zscale[k] : 0.0F;
  }
  alignas(64) std::array<std::uint8_t, 3 * kTileRays> rgb;
  for (std::size_t k = 0; k < kTileRays; ++k) {  // albedo is 0 where nothing was hit: black
    rgb[3 * k] = toByte255(albedo.r[k] * shade[k]);
    rgb[3 * k + 1] = toByte255(albedo.g[k] * shade[k]);
    rgb[3 * k + 2] = toByte255(albedo.b[k] * shade[k]);
  }
  const int w = std::min(kTile, cam.width - tx), hgt = std::min(kTile, cam.height - ty);
  for (int j = 0; j < hgt; ++j) {
    const auto row = static_cast<std::size_t>(j * kTile);
    std::memcpy(out.color.ptr<std::uint8_t>(ty + j) + 3 * tx, &rgb[3 * row], 3 * static_cast<std::size_t>(w));
    std::memcpy(zdepth.ptr<float>(ty + j) + tx, &z[row], sizeof(float) * static_cast<std::size_t>(w));
  }
}

// 2^14 standard normal quantiles at (i + 0.5) / N (Newton on erfc, once per process): a depth
// noise deviate is one table read at a random index instead of a polar-method draw (two uniforms,
// log, sqrt, rejection) per pixel. Exactly symmetric, so zero mean; tails cut at +-3.9 sigma.
constexpr std::size_t kNormalBits = 14;
const std::array<float, std::size_t{1} << kNormalBits>& normalTable() {
  static const auto table = [] {
    std::array<float, std::size_t{1} << kNormalBits> t{};
    const double n = static_cast<double>(t.size());
    for (std::size_t i = 0; i < t.size() / 2; ++i) {
      const double p = (static_cast<double>(i) + 0.5) / n;  // lower half; the upper is its mirror
      double x = 0;
      for (int it = 0; it < 100; ++it) {  // Phi is convex below 0: Newton from 0 approaches monotonically
        const double f = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
        const double step = f / (std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI));
        x -= step;
        if (std::fabs(step) < 1e-12) break;
      }
      t[i] = static_cast<float>(x);
      t[t.size() - 1 - i] = static_cast<float>(-x);
    }
    return t;
  }();
  return table;
}

// SplitMix64: a fast stream seeded once per frame from the caller's generator, so the noise stays
// deterministic for the caller's seed.
inline std::uint64_t splitmix(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Range limits, the invalid shadow at depth discontinuities, noise and 1 mm quantisation.
void depthPass(const CameraModel& cam, const cv::Mat_<float>& zdepth, std::mt19937_64& rng, cv::Mat& depth) {
  const auto& gauss = normalTable();
  std::uint64_t state = rng();
  const bool noisy = cam.noiseA > 0 || cam.noiseB > 0;
  const float minD = static_cast<float>(cam.minDepth), maxD = static_cast<float>(cam.maxDepth);
  const float edge = cam.discontinuity > 0 ? static_cast<float>(1 + cam.discontinuity) : 0.0F;
  const float na = static_cast<float>(cam.noiseA), nb = static_cast<float>(cam.noiseB);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (int y = 0; y < cam.height; ++y) {
    const float* row = zdepth.ptr<float>(y);
    const float* up = y > 0 ? zdepth.ptr<float>(y - 1) : nullptr;
    const float* down = y + 1 < cam.height ? zdepth.ptr<float>(y + 1) : nullptr;
    auto* outRow = depth.ptr<std::uint16_t>(y);
    for (int x = 0; x < cam.width; ++x) {
      float z = row[x];
      bool ok = z >= minD && z <= maxD;
      if (ok && edge > 0) {  // a much nearer neighbour: we are in the shadow of its edge
        auto nearer = [&](float zn) { return zn > 0 ? zn : kInf; };
        float zn = kInf;
        if (x > 0) zn = std::min(zn, nearer(row[x - 1]));
        if (x + 1 < cam.width) zn = std::min(zn, nearer(row[x + 1]));
        if (up != nullptr) zn = std::min(zn, nearer(up[x]));
        if (down != nullptr) zn = std::min(zn, nearer(down[x]));
        ok = !(z > zn * edge);
      }
      if (ok && noisy) z += (na + nb * (z - 0.4F) * (z - 0.4F)) * gauss[splitmix(state) >> (64 - kNormalBits)];
      outRow[x] = ok ? static_cast<std::uint16_t>(z * 1000.0F + 0.5F) : 0;  // z > 0: +0.5 rounds
    }
  }
}

}  // namespace

void renderRgbd(const RayScene& scene, const World& world, const CameraModel& cam, const BasePose& pose,
                std::mt19937_64& rng, RgbdImage& out) {
  out.color.create(cam.height, cam.width, CV_8UC3);
  out.depth.create(cam.height, cam.width, CV_16UC1);
  // Metres along the optical axis, 0 where nothing was hit. Kept across frames: a fresh 1.2 MB
  // buffer per frame costs its page faults and the kernel's zeroing every time.
  thread_local cv::Mat_<float> zdepth;
  zdepth.create(cam.height, cam.width);
  const Rays rays = raysOf(cam, pose);
  const std::vector<Surface> surfaces = surfacesOf(scene, world);
  TileHits hits;
  for (int ty = 0; ty < cam.height; ty += kTile) {
    for (int tx = 0; tx < cam.width; tx += kTile) {
      traceTile(scene, rays, cam, tx, ty, hits);  // shading right after: the tile's hits are still in L1
      shadeTile(hits, surfaces, cam, tx, ty, out, zdepth);
    }
  }
  depthPass(cam, zdepth, rng, out.depth);
}

void castScan(const RayScene& scene, const LidarModel& lidar, const BasePose& pose, std::mt19937_64& rng,
              std::vector<float>& ranges) {
  ranges.resize(static_cast<std::size_t>(lidar.beams));
  std::normal_distribution<double> noise(0.0, lidar.sigma > 0 ? lidar.sigma : 1.0);
  alignas(64) RTCRayHit16 rays;
  alignas(64) int valid[16];
  // Beams in packets of 16 (one call per 16 beams instead of per beam); they fan out from one
  // origin, so the default incoherent mode.
  for (int first = 0; first < lidar.beams; first += 16) {
    for (int k = 0; k < 16; ++k) {
      const int i = first + k;
      const double a = pose.yaw - M_PI + 2 * M_PI * i / lidar.beams;
      valid[k] = i < lidar.beams ? -1 : 0;
      rays.ray.org_x[k] = static_cast<float>(pose.x);
      rays.ray.org_y[k] = static_cast<float>(pose.y);
      rays.ray.org_z[k] = static_cast<float>(lidar.height);
      rays.ray.dir_x[k] = static_cast<float>(std::cos(a));
      rays.ray.dir_y[k] = static_cast<float>(std::sin(a));
      rays.ray.dir_z[k] = 0.0F;
      rays.ray.tnear[k] = static_cast<float>(lidar.minRange);
      rays.ray.tfar[k] = static_cast<float>(lidar.maxRange);
      rays.ray.time[k] = 0;
      rays.ray.mask[k] = std::numeric_limits<unsigned>::max();
      rays.ray.id[k] = static_cast<unsigned>(k);
      rays.ray.flags[k] = 0;
      rays.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    }
    scene.intersect16(valid, rays);
    for (int k = 0; k < 16 && first + k < lidar.beams; ++k) {
      const bool hit = rays.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
      double r = hit ? static_cast<double>(rays.ray.tfar[k]) : std::numeric_limits<double>::infinity();
      if (hit && lidar.sigma > 0) r = std::clamp(r + noise(rng), lidar.minRange, lidar.maxRange);
      ranges[static_cast<std::size_t>(first + k)] = static_cast<float>(r);
    }
  }
}

}  // namespace explorb::sim
