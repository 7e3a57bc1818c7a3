// Map building (issue 6): triangulation of keypoints without depth between keyframes, on a
// synthetic two-view scene with known poses; and the pose composition that the motion model
// repeats every frame staying a rigid motion.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "firmware_app/slam/map/Map.hpp"
#include "firmware_app/slam/mapping/Triangulation.hpp"

namespace explorb::slam {
namespace {

const std::vector<float> kScales = {1.0F, 1.2F, 1.44F, 1.728F, 2.0736F, 2.48832F, 2.985984F, 3.5831808F};

SE3 cameraAt(double x, double yawRad) {  // camera looking along world +z, moved along x, turned about y
  SE3 Twc = SE3::Identity();
  Twc.linear() = Eigen::AngleAxisd(yawRad, Vec3::UnitY()).toRotationMatrix();
  Twc.translation() = Vec3(x, 0, 0);
  return Twc.inverse();
}

struct TwoViews {
  RgbdCamera cam;
  std::vector<Vec3> truth;
  std::vector<int> truthOf0;  // true point of each keypoint of keyframe 0
  Map map;
};

// Points 4-12 m ahead (beyond a Kinect's depth range: no depth), seen by keyframes at x = 0 and
// x = baseline, each point with the same random descriptor in both; `noisePx` on the keypoints.
TwoViews makeTwoViews(double baseline, double noisePx, unsigned seed = 3) {
  TwoViews s;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-3, 3), uz(4, 12);
  std::normal_distribution<double> noise(0, noisePx);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < 200; ++i) s.truth.emplace_back(ux(rng), ux(rng) * 0.5, uz(rng));
  cv::Mat desc(static_cast<int>(s.truth.size()), 32, CV_8UC1);
  for (int r = 0; r < desc.rows; ++r)
    for (int c = 0; c < 32; ++c) desc.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(byte(rng));
  for (const SE3& Tcw : {cameraAt(0, 0), cameraAt(baseline, 0.05)}) {
    Frame f;
    f.width = 640;
    f.height = 480;
    f.Tcw = Tcw;
    std::vector<int> rows;
    for (std::size_t i = 0; i < s.truth.size(); ++i) {
      const Vec3 uvr = s.cam.project(Tcw * s.truth[i]);
      const double u = uvr.x() + noise(rng), v = uvr.y() + noise(rng);
      if (u < 0 || v < 0 || u >= 640 || v >= 480) continue;
      f.keypoints.emplace_back(static_cast<float>(u), static_cast<float>(v), 31.0F, -1.0F, 0.0F, 0);
      rows.push_back(static_cast<int>(i));
    }
    f.descriptors.create(static_cast<int>(rows.size()), 32, CV_8UC1);
    for (std::size_t k = 0; k < rows.size(); ++k) desc.row(rows[k]).copyTo(f.descriptors.row(static_cast<int>(k)));
    f.depth.assign(f.size(), 0.0F);
    f.grid.build(f.keypoints, f.width, f.height);
    if (s.map.keyframes() == 0) s.truthOf0 = rows;
    (void)s.map.addKeyFrame(f, std::vector<int>(f.size(), -1));
  }
  // Covisibility comes from shared points: one anchor point seen by both makes them neighbours.
  const int anchor = s.map.addPoint(s.truth[0], 0, 0);
  s.map.addObservation(anchor, 1, 0);
  return s;
}

TEST(Triangulation, FarPointsWithoutDepthAreMappedAtTheirTruePositions) {
  TwoViews s = makeTwoViews(0.5, 0.3);
  const int created = triangulateNewPoints(s.map, 1, s.cam, kScales);
  EXPECT_GT(created, 150) << "of about 190 points in both views";
  int checked = 0;
  for (int p = 1; p < s.map.points(); ++p) {
    const MapPoint& mp = s.map.point(p);
    ASSERT_EQ(mp.observations.size(), 2U);
    // The true point: the one keyframe 0 saw at that keypoint.
    const int kp0 = mp.observations[0].first == 0 ? mp.observations[0].second : mp.observations[1].second;
    const Vec3& X = s.truth[static_cast<std::size_t>(s.truthOf0[static_cast<std::size_t>(kp0)])];
    // A two-view depth is uncertain by sigma_z = z^2 sqrt(2) sigma_px / (f b): 0.23 m at 12 m over
    // 0.5 m with 0.3 px. Within 4 sigma_z (and so, a correct correspondence).
    const double sigmaZ = X.z() * X.z() * std::sqrt(2.0) * 0.3 / (s.cam.fx * 0.5);
    EXPECT_LT((X - mp.Xw).norm(), 4 * sigmaZ + 0.01) << "point " << p << " at depth " << X.z();
    ++checked;
  }
  EXPECT_EQ(checked, created);
}

TEST(Triangulation, NoPointsFromTooShortABaseline) {
  TwoViews s = makeTwoViews(0.05, 0.3);  // below the 0.0762 m minimum: no parallax to speak of
  EXPECT_EQ(triangulateNewPoints(s.map, 1, s.cam, kScales), 0);
}

TEST(Triangulation, KeypointsThatAlreadySeeAPointAreLeftAlone) {
  TwoViews s = makeTwoViews(0.5, 0.3);
  const int first = triangulateNewPoints(s.map, 1, s.cam, kScales);
  ASSERT_GT(first, 0);
  EXPECT_EQ(triangulateNewPoints(s.map, 1, s.cam, kScales), 0) << "the second pass finds nothing new";
}

TEST(Triangulation, MismatchedDescriptorsAreNotTriangulated) {
  TwoViews s = makeTwoViews(0.5, 0.3);
  auto changed = std::make_shared<Frame>(*s.map.keyframe(1).features);
  changed->descriptors = ~changed->descriptors;  // every descriptor now differs in all 256 bits
  s.map.keyframe(1).features = changed;
  EXPECT_EQ(triangulateNewPoints(s.map, 1, s.cam, kScales), 0);
}

// The motion model composes the last pose with the inverse of the one before on every frame.
// Isometry3d::inverse() transposes the rotation, so without re-orthonormalisation the rounding
// doubled each frame and the poses stopped being rigid after a few hundred frames.
TEST(Se3, RepeatedMotionModelCompositionStaysRigid) {
  SE3 last = cameraAt(0, 0), current = leftUpdate((Vec6() << 0.001, 0.004, -0.002, 0.01, 0, 0.005).finished(), last);
  for (int frame = 0; frame < 5000; ++frame) {
    const SE3 velocity = orthonormalised(current * last.inverse());
    last = current;
    current = leftUpdate((Vec6() << 1e-5, -2e-5, 0, 1e-4, 0, -1e-4).finished(), orthonormalised(velocity * current));
  }
  const Mat3 R = current.linear();
  EXPECT_LT((R * R.transpose() - Mat3::Identity()).norm(), 1e-12);
  EXPECT_TRUE(current.translation().allFinite());
}

}  // namespace
}  // namespace explorb::slam
