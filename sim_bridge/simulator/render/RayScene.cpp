#include "sim_bridge/simulator/render/RayScene.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

namespace explorb::sim {
namespace {

bool addMesh(RTCDevice device, RTCScene scene, const Mesh& m, unsigned id) {
  if (m.triangles.empty()) return true;
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  if (g == nullptr) return false;
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.vertices.size()));
  auto* t = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.triangles.size()));
  if (v == nullptr || t == nullptr) {
    rtcReleaseGeometry(g);
    return false;
  }
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    v[3 * i] = m.vertices[i].x;
    v[3 * i + 1] = m.vertices[i].y;
    v[3 * i + 2] = m.vertices[i].z;
  }
  std::memcpy(t, m.triangles.data(), m.triangles.size() * sizeof(m.triangles[0]));
  rtcCommitGeometry(g);
  rtcAttachGeometryByID(scene, g, id);
  rtcReleaseGeometry(g);
  return true;
}

// Two triangles at the ceiling height over the footprint (with a margin): rays that would leave
// through the missing ceilings see a plain one instead.
Mesh ceilingOf(const World& w) {
  Mesh m;
  m.source = "ceiling plane (substitute for the worlds' commented-out ceilings)";
  const float margin = 1.0F;
  const float z = w.ceilingHeight;
  m.vertices = {{w.minX - margin, w.minY - margin, z},
                {w.maxX + margin, w.minY - margin, z},
                {w.maxX + margin, w.maxY + margin, z},
                {w.minX - margin, w.maxY + margin, z}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.material = -1;  // shaded plain light grey
  return m;
}

std::vector<std::array<Vec2f, 3>> cornerUvsOf(const Mesh& m) {
  std::vector<std::array<Vec2f, 3>> out;
  if (m.uvs.size() != m.vertices.size()) return out;
  out.reserve(m.triangles.size());
  for (const auto& t : m.triangles) out.push_back({m.uvs[t[0]], m.uvs[t[1]], m.uvs[t[2]]});
  return out;
}

std::vector<float> uvPerMetreOf(const Mesh& m) {
  std::vector<float> out;
  if (m.uvs.size() != m.vertices.size()) return out;
  out.reserve(m.triangles.size());
  for (const auto& t : m.triangles) {
    const Vec3f &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    const float ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z, vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
    const float cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
    const float area = std::sqrt(cx * cx + cy * cy + cz * cz);
    const Vec2f &p = m.uvs[t[0]], &q = m.uvs[t[1]], &r = m.uvs[t[2]];
    const float uvArea = std::fabs((q.u - p.u) * (r.v - p.v) - (q.v - p.v) * (r.u - p.u));
    out.push_back(area > 0 && std::isfinite(uvArea) ? std::sqrt(uvArea / area) : 0.0F);
  }
  return out;
}

std::vector<cv::Mat> mipLevelsOf(const cv::Mat& texture) {
  std::vector<cv::Mat> levels{texture};
  while (levels.size() < RayScene::kMaxMipLevels && std::max(levels.back().cols, levels.back().rows) > 4) {
    const cv::Mat& prev = levels.back();
    cv::Mat next;
    cv::resize(prev, next, cv::Size((prev.cols + 1) / 2, (prev.rows + 1) / 2), 0, 0, cv::INTER_AREA);
    levels.push_back(std::move(next));
  }
  return levels;
}

}  // namespace

std::variant<RayScene, std::string> RayScene::build(const World& world) {
  RayScene s;
  // One thread: the simulator's budget is one core (the other is the robot's), builds stay
  // deterministic, and no TBB worker threads run behind the sanitizers' backs.
  s.device_ = rtcNewDevice("threads=1");
  if (s.device_ == nullptr)
    return std::string("Embree: cannot create a device (error ") + std::to_string(rtcGetDeviceError(nullptr)) + ")";
  s.scene_ = rtcNewScene(s.device_);
  rtcSetSceneBuildQuality(s.scene_, RTC_BUILD_QUALITY_HIGH);
  s.ceiling_ = ceilingOf(world);
  for (const Mesh& m : world.visual) s.meshes_.push_back(&m);
  s.meshes_.push_back(&s.ceiling_);
  for (std::size_t i = 0; i + 1 < s.meshes_.size(); ++i) {
    if (!addMesh(s.device_, s.scene_, *s.meshes_[i], static_cast<unsigned>(i))) {
      return "Embree: cannot add mesh " + s.meshes_[i]->source;
    }
  }
  addMesh(s.device_, s.scene_, s.ceiling_, static_cast<unsigned>(s.meshes_.size() - 1));
  for (const Mesh* m : s.meshes_) {
    s.cornerUvs_.push_back(cornerUvsOf(*m));
    s.uvPerMetre_.push_back(uvPerMetreOf(*m));
  }
  for (const cv::Mat& t : world.textures) s.mips_.push_back(t.empty() ? std::vector<cv::Mat>{} : mipLevelsOf(t));
  rtcCommitScene(s.scene_);
  if (rtcGetDeviceError(s.device_) != RTC_ERROR_NONE) return std::string("Embree: scene build failed");
  return s;
}

RayScene::RayScene(RayScene&& o) noexcept
    : device_(std::exchange(o.device_, nullptr)),
      scene_(std::exchange(o.scene_, nullptr)),
      ceiling_(std::move(o.ceiling_)),
      meshes_(std::move(o.meshes_)),
      cornerUvs_(std::move(o.cornerUvs_)),
      uvPerMetre_(std::move(o.uvPerMetre_)),
      mips_(std::move(o.mips_)) {
  if (!meshes_.empty()) meshes_.back() = &ceiling_;  // the ceiling moved with us
}

RayScene::~RayScene() {
  if (scene_ != nullptr) rtcReleaseScene(scene_);
  if (device_ != nullptr) rtcReleaseDevice(device_);
}

Hit RayScene::intersect(const Vec3f& o, const Vec3f& d, float tnear, float tfar) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  rh.ray.org_x = o.x;
  rh.ray.org_y = o.y;
  rh.ray.org_z = o.z;
  rh.ray.dir_x = d.x;
  rh.ray.dir_y = d.y;
  rh.ray.dir_z = d.z;
  rh.ray.tnear = tnear;
  rh.ray.tfar = tfar;
  rh.ray.mask = std::numeric_limits<unsigned>::max();
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &ctx, &rh);
  Hit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.valid = true;
  h.t = rh.ray.tfar;
  h.mesh = rh.hit.geomID;
  h.triangle = rh.hit.primID;
  h.u = rh.hit.u;
  h.v = rh.hit.v;
  h.normal = {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z};
  return h;
}

void RayScene::intersect16(const int* valid, RTCRayHit16& rays, bool coherent) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  if (coherent) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect16(valid, scene_, &ctx, &rays);
}

}  // namespace explorb::sim
