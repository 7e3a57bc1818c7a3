#include "drivers/dds/Validation.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace explorb::dds {

Verdict Verdict::reject(const char* fmt, ...) noexcept {
  Verdict v;
  v.ok = false;
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(v.reason, sizeof v.reason, fmt, args);
  va_end(args);
  return v;
}

namespace {

bool finite(double v) noexcept { return std::isfinite(v); }

#define EXPLORB_CHECK(cond, ...)                      \
  do {                                                \
    if (!(cond)) return Verdict::reject(__VA_ARGS__); \
  } while (0)

Verdict checkHeader(const Header& h, const char* type) noexcept {
  EXPLORB_CHECK(h.stamp.nanosec < 1'000'000'000U, "%s: header.stamp.nanosec %u (expected < 1e9)", type,
                h.stamp.nanosec);
  EXPLORB_CHECK(h.frame_id != nullptr && std::strlen(h.frame_id) <= kMaxFrameIdLength,
                "%s: header.frame_id missing or longer than %u", type, kMaxFrameIdLength);
  return Verdict::accept();
}

Verdict checkPose(const Pose& p, const char* what) noexcept {
  const auto& t = p.position;
  const auto& q = p.orientation;
  EXPLORB_CHECK(finite(t.x) && finite(t.y) && finite(t.z), "%s: position is not finite", what);
  EXPLORB_CHECK(finite(q.x) && finite(q.y) && finite(q.z) && finite(q.w), "%s: orientation is not finite", what);
  const double n = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  EXPLORB_CHECK(std::fabs(n - 1.0) < 1e-3, "%s: orientation norm^2 %.6f (expected a unit quaternion)", what, n);
  return Verdict::accept();
}

#define EXPLORB_HEADER(m, type)                       \
  do {                                                \
    const Verdict hv = checkHeader((m).header, type); \
    if (!hv.ok) return hv;                            \
  } while (0)

}  // namespace

std::uint32_t bytesPerPixel(const char* e) noexcept {
  if (e == nullptr) return 0;
  if (std::strcmp(e, "rgb8") == 0 || std::strcmp(e, "bgr8") == 0) return 3;
  if (std::strcmp(e, "rgba8") == 0 || std::strcmp(e, "bgra8") == 0) return 4;
  if (std::strcmp(e, "mono8") == 0 || std::strcmp(e, "8UC1") == 0) return 1;
  if (std::strcmp(e, "16UC1") == 0 || std::strcmp(e, "mono16") == 0) return 2;
  if (std::strcmp(e, "32FC1") == 0) return 4;
  return 0;
}

Verdict validate(const Image& m) noexcept {
  EXPLORB_HEADER(m, "Image");
  const std::uint32_t bpp = bytesPerPixel(m.encoding);
  EXPLORB_CHECK(bpp != 0, "Image: encoding '%.32s' (expected rgb8, bgr8, rgba8, bgra8, mono8, 16UC1, mono16 or 32FC1)",
                m.encoding ? m.encoding : "");
  EXPLORB_CHECK(m.width > 0 && m.height > 0 && m.width <= kMaxImageSide && m.height <= kMaxImageSide,
                "Image: %ux%u (expected 1..%u on each side)", m.width, m.height, kMaxImageSide);
  EXPLORB_CHECK(m.is_bigendian <= 1, "Image: is_bigendian %u (expected 0 or 1)", m.is_bigendian);
  EXPLORB_CHECK(std::uint64_t{m.step} >= std::uint64_t{m.width} * bpp, "Image: step %u < width %u x %u bytes", m.step,
                m.width, bpp);
  EXPLORB_CHECK(std::uint64_t{m.data._length} == std::uint64_t{m.step} * m.height,
                "Image: %u data bytes (expected step %u x height %u)", m.data._length, m.step, m.height);
  return Verdict::accept();
}

Verdict validate(const CameraInfo& m) noexcept {
  EXPLORB_HEADER(m, "CameraInfo");
  EXPLORB_CHECK(m.width > 0 && m.height > 0 && m.width <= kMaxImageSide && m.height <= kMaxImageSide,
                "CameraInfo: %ux%u (expected 1..%u on each side)", m.width, m.height, kMaxImageSide);
  EXPLORB_CHECK(m.d._length <= 16, "CameraInfo: %u distortion coefficients (expected at most 16)", m.d._length);
  for (std::uint32_t i = 0; i < m.d._length; ++i)
    EXPLORB_CHECK(finite(m.d._buffer[i]), "CameraInfo: d[%u] is not finite", i);
  for (int i = 0; i < 9; ++i)
    EXPLORB_CHECK(finite(m.k[i]) && finite(m.r[i]), "CameraInfo: k or r[%d] is not finite", i);
  for (int i = 0; i < 12; ++i) EXPLORB_CHECK(finite(m.p[i]), "CameraInfo: p[%d] is not finite", i);
  EXPLORB_CHECK(m.k[0] > 0 && m.k[4] > 0, "CameraInfo: focal lengths fx %g, fy %g (expected > 0)", m.k[0], m.k[4]);
  return Verdict::accept();
}

Verdict validate(const LaserScan& m) noexcept {
  EXPLORB_HEADER(m, "LaserScan");
  EXPLORB_CHECK(std::isfinite(m.angle_min) && std::isfinite(m.angle_max) && std::isfinite(m.angle_increment) &&
                    m.angle_increment != 0.0F,
                "LaserScan: angles not finite or angle_increment 0");
  EXPLORB_CHECK(
      std::isfinite(m.range_min) && std::isfinite(m.range_max) && m.range_min >= 0 && m.range_min < m.range_max,
      "LaserScan: range_min %g, range_max %g (expected 0 <= min < max)", static_cast<double>(m.range_min),
      static_cast<double>(m.range_max));
  EXPLORB_CHECK(m.ranges._length > 0 && m.ranges._length <= kMaxScanBeams, "LaserScan: %u ranges (expected 1..%u)",
                m.ranges._length, kMaxScanBeams);
  const double span = static_cast<double>(m.angle_max) - static_cast<double>(m.angle_min);
  const double beams = std::floor(span / static_cast<double>(m.angle_increment) + 0.5) + 1;
  EXPLORB_CHECK(std::fabs(beams - m.ranges._length) <= 1.0, "LaserScan: %u ranges, but the angles give %.0f beams",
                m.ranges._length, beams);
  EXPLORB_CHECK(m.intensities._length == 0 || m.intensities._length == m.ranges._length,
                "LaserScan: %u intensities for %u ranges", m.intensities._length, m.ranges._length);
  return Verdict::accept();  // ranges may be +inf (no return) or NaN (invalid), REP 117
}

Verdict validate(const OccupancyGrid& m) noexcept {
  EXPLORB_HEADER(m, "OccupancyGrid");
  EXPLORB_CHECK(std::isfinite(m.info.resolution) && m.info.resolution > 0,
                "OccupancyGrid: resolution %g (expected > 0)", static_cast<double>(m.info.resolution));
  const std::uint64_t cells = std::uint64_t{m.info.width} * m.info.height;
  EXPLORB_CHECK(cells <= kMaxGridCells, "OccupancyGrid: %ux%u cells (expected at most %llu)", m.info.width,
                m.info.height, static_cast<unsigned long long>(kMaxGridCells));
  EXPLORB_CHECK(m.data._length == cells, "OccupancyGrid: %u cells of data (expected width %u x height %u)",
                m.data._length, m.info.width, m.info.height);
  return checkPose(m.info.origin, "OccupancyGrid.info.origin");
}

Verdict validate(const PoseStamped& m) noexcept {
  EXPLORB_HEADER(m, "PoseStamped");
  return checkPose(m.pose, "PoseStamped.pose");
}

Verdict validate(const Twist& m) noexcept {
  const double v[] = {m.linear.x, m.linear.y, m.linear.z, m.angular.x, m.angular.y, m.angular.z};
  for (double x : v)
    EXPLORB_CHECK(finite(x) && std::fabs(x) < 100.0, "Twist: component %g (expected finite, |v| < 100)", x);
  return Verdict::accept();
}

Verdict validate(const Clock& m) noexcept {
  EXPLORB_CHECK(m.clock.nanosec < 1'000'000'000U, "Clock: nanosec %u (expected < 1e9)", m.clock.nanosec);
  EXPLORB_CHECK(m.clock.sec >= 0, "Clock: sec %d (expected >= 0)", m.clock.sec);
  return Verdict::accept();
}

Verdict validate(const State& m) noexcept {
  EXPLORB_HEADER(m, "State");
  EXPLORB_CHECK(m.mission_state <= static_cast<std::uint8_t>(MissionState::Fault), "State: mission_state %u",
                m.mission_state);
  EXPLORB_CHECK(m.tracking_state <= static_cast<std::uint8_t>(TrackingState::Lost), "State: tracking_state %u",
                m.tracking_state);
  EXPLORB_CHECK(finite(m.distance_travelled), "State: distance_travelled is not finite");
  return checkPose(m.pose, "State.pose");
}

Verdict validate(const PoseGraph& m) noexcept {
  EXPLORB_HEADER(m, "PoseGraph");
  EXPLORB_CHECK(m.vertices._length <= kMaxGraphElements && m.edges._length <= kMaxGraphElements,
                "PoseGraph: %u vertices, %u edges (expected at most %u each)", m.vertices._length, m.edges._length,
                kMaxGraphElements);
  for (std::uint32_t i = 0; i < m.vertices._length; ++i) {
    const Verdict v = checkPose(m.vertices._buffer[i].pose, "PoseGraph vertex");
    if (!v.ok) return v;
  }
  for (std::uint32_t i = 0; i < m.edges._length; ++i) {
    const auto& e = m.edges._buffer[i];
    EXPLORB_CHECK(finite(e.weight) && e.weight >= 0, "PoseGraph: edge %u weight %g (expected finite, >= 0)", i,
                  e.weight);
    EXPLORB_CHECK(e.kind <= static_cast<std::uint8_t>(EdgeKind::LoopClosure), "PoseGraph: edge %u kind %u", i, e.kind);
  }
  EXPLORB_CHECK(!std::isnan(m.log_spanning_trees) && !std::isnan(m.d_optimality),
                "PoseGraph: log t(G) or D-opt is NaN");
  return Verdict::accept();
}

Verdict validate(const Frontiers& m) noexcept {
  EXPLORB_HEADER(m, "Frontiers");
  EXPLORB_CHECK(m.candidates._length <= kMaxGraphElements, "Frontiers: %u candidates", m.candidates._length);
  for (std::uint32_t i = 0; i < m.candidates._length; ++i) {
    const auto& c = m.candidates._buffer[i];
    EXPLORB_CHECK(finite(c.position.x) && finite(c.position.y) && finite(c.position.z) && finite(c.path_length) &&
                      !std::isnan(c.utility),
                  "Frontiers: candidate %u has a non-finite position, path length or utility", i);
    EXPLORB_CHECK(c.path._length <= kMaxGraphElements, "Frontiers: candidate %u path of %u points", i, c.path._length);
  }
  return Verdict::accept();
}

Verdict validate(const Timing& m) noexcept {
  EXPLORB_HEADER(m, "Timing");
  EXPLORB_CHECK(m.tasks._length <= 256, "Timing: %u tasks (expected at most 256)", m.tasks._length);
  for (std::uint32_t i = 0; i < m.tasks._length; ++i) {
    EXPLORB_CHECK(m.tasks._buffer[i].name != nullptr && std::strlen(m.tasks._buffer[i].name) <= 64,
                  "Timing: task %u name missing or longer than 64", i);
  }
  return Verdict::accept();
}

Verdict validate(const Health& m) noexcept {
  EXPLORB_HEADER(m, "Health");
  EXPLORB_CHECK(m.drives._length <= 16 && m.sensors._length <= 64, "Health: %u drives, %u sensors", m.drives._length,
                m.sensors._length);
  for (std::uint32_t i = 0; i < m.sensors._length; ++i) {
    EXPLORB_CHECK(m.sensors._buffer[i].name != nullptr && std::strlen(m.sensors._buffer[i].name) <= 64,
                  "Health: sensor %u name missing or longer than 64", i);
    EXPLORB_CHECK(!std::isnan(m.sensors._buffer[i].age), "Health: sensor %u age is NaN", i);
  }
  return Verdict::accept();
}

Verdict validate(const Command& m) noexcept {
  EXPLORB_HEADER(m, "Command");
  EXPLORB_CHECK(m.command >= static_cast<std::uint8_t>(CommandKind::Start) &&
                    m.command <= static_cast<std::uint8_t>(CommandKind::Return),
                "Command: command %u (expected 1 start, 2 pause, 3 resume, 4 stop, 5 return)", m.command);
  return Verdict::accept();
}

}  // namespace explorb::dds
