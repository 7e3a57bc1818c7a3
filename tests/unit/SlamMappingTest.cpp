// Map building (issue 6): triangulation of keypoints without depth between keyframes, on a
// synthetic two-view scene with known poses; and the pose composition that the motion model
// repeats every frame staying a rigid motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "firmware_app/slam/map/Map.hpp"
#include "firmware_app/slam/map/MapSnapshot.hpp"
#include "firmware_app/slam/mapping/Culling.hpp"
#include "firmware_app/slam/mapping/Triangulation.hpp"
#include "tests/support/AllocCounter.hpp"
#include "tests/support/TwoViewScene.hpp"

namespace explorb::slam {
namespace {

const std::vector<float> kScales = {1.0F, 1.2F, 1.44F, 1.728F, 2.0736F, 2.48832F, 2.985984F, 3.5831808F};

using test::cameraAt;

TEST(Triangulation, FarPointsWithoutDepthAreMappedAtTheirTruePositions) {
  test::TwoViewScene s = test::twoViewScene(0.5, 0.3);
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
  test::TwoViewScene s = test::twoViewScene(0.05, 0.3);  // below the 0.0762 m minimum: no parallax to speak of
  EXPECT_EQ(triangulateNewPoints(s.map, 1, s.cam, kScales), 0);
}

TEST(Triangulation, KeypointsThatAlreadySeeAPointAreLeftAlone) {
  test::TwoViewScene s = test::twoViewScene(0.5, 0.3);
  const int first = triangulateNewPoints(s.map, 1, s.cam, kScales);
  ASSERT_GT(first, 0);
  EXPECT_EQ(triangulateNewPoints(s.map, 1, s.cam, kScales), 0) << "the second pass finds nothing new";
}

TEST(Triangulation, MismatchedDescriptorsAreNotTriangulated) {
  test::TwoViewScene s = test::twoViewScene(0.5, 0.3);
  auto changed = std::make_shared<Frame>(*s.map.keyframe(1).features);
  changed->descriptors = ~changed->descriptors;  // every descriptor now differs in all 256 bits
  s.map.keyframe(1).features = changed;
  EXPECT_EQ(triangulateNewPoints(s.map, 1, s.cam, kScales), 0);
}

// `n` keyframes 0.1 m apart along x, every one seeing the same `points` close points (with depth,
// octave 0) at the same keypoint index.
Map sharedView(int n, int points) {
  Map map;
  RgbdCamera cam;
  for (int k = 0; k < n; ++k) {
    Frame f;
    f.width = 640;
    f.height = 480;
    f.Tcw = cameraAt(0.1 * k, 0);
    for (int i = 0; i < points; ++i) {
      const Vec3 X(-1 + 2.0 * i / points, 0.3 * std::sin(i), 2.0);
      const Vec3 uvr = cam.project(f.Tcw * X);
      f.keypoints.emplace_back(static_cast<float>(uvr.x()), static_cast<float>(uvr.y()), 31.0F, -1.0F, 0.0F, 0);
    }
    f.descriptors = cv::Mat::zeros(points, 32, CV_8UC1);
    f.depth.assign(static_cast<std::size_t>(points), 2.0F);
    f.grid.build(f.keypoints, f.width, f.height);
    std::vector<int> matched(static_cast<std::size_t>(points), -1);
    for (int i = 0; k > 0 && i < points; ++i) matched[static_cast<std::size_t>(i)] = i;
    const int id = map.addKeyFrame(f, matched);
    for (int i = 0; k == 0 && i < points; ++i)
      (void)map.addPoint(Vec3(-1 + 2.0 * i / points, 0.3 * std::sin(i), 2.0), id, i);
  }
  return map;
}

TEST(Map, SpanningTreeCovisibilityAndErasure) {
  Map map = sharedView(4, 20);
  EXPECT_EQ(map.keyframe(1).parent, 0);
  EXPECT_EQ(map.keyframe(0).covisibility.at(3), 20);
  EXPECT_EQ(map.children(0).size(), 3U) << "every later keyframe shares most with keyframe 0 (first of the ties)";
  map.erasePoint(5);
  EXPECT_TRUE(map.point(5).bad);
  EXPECT_TRUE(map.point(5).observations.empty());
  EXPECT_EQ(map.keyframe(2).points[5], -1);
  EXPECT_EQ(map.keyframe(0).covisibility.at(3), 19);
  map.eraseKeyFrame(0);
  EXPECT_FALSE(map.keyframe(0).bad) << "keyframe 0 holds the gauge";
  const std::uint64_t v = map.version();
  map.eraseKeyFrame(1);
  EXPECT_TRUE(map.keyframe(1).bad);
  EXPECT_GT(map.version(), v);
  EXPECT_EQ(map.keyframe(0).covisibility.count(1), 0U);
  for (int p = 0; p < map.points(); ++p) {
    for (const auto& [kf, kp] : map.point(p).observations)
      EXPECT_NE(kf, 1) << "no dangling observation of the erased keyframe";
  }
  std::vector<int> covisible = map.covisible(2, 10);
  std::sort(covisible.begin(), covisible.end());
  EXPECT_EQ(covisible, (std::vector<int>{0, 3}));
}

TEST(Map, NormalsAndScaleRangesPredictTheLevel) {
  Map map = sharedView(1, 10);
  const MapPoint& p = map.point(0);
  const double d = (p.Xw - cameraAt(0, 0).inverse().translation()).norm();
  EXPECT_NEAR(p.maxDistance, d, 1e-9) << "first seen at octave 0: the finest level's distance";
  EXPECT_NEAR(p.minDistance, d / std::pow(1.2, 7), 1e-9);
  EXPECT_NEAR(p.normal.norm(), 1.0, 1e-12);
  EXPECT_GT(p.normal.z(), 0.8);
  EXPECT_EQ(map.predictLevel(p, d), 0);
  EXPECT_EQ(map.predictLevel(p, d / std::pow(1.2, 3) * 1.01), 3);
  EXPECT_EQ(map.predictLevel(p, d / 100), 7) << "clamped to the coarsest level";
}

TEST(Culling, PointsRarelyFoundWhereTheyShouldBeAreErased) {
  Map map = sharedView(1, 4);
  map.point(0).visible = 20, map.point(0).found = 2;   // 10 %: erased
  map.point(1).visible = 20, map.point(1).found = 10;  // 50 %: kept
  map.point(2).visible = 5, map.point(2).found = 0;    // too few frames in view to judge
  std::vector<int> recent{0, 1, 2, 3};
  EXPECT_EQ(cullRecentPoints(map, 0, recent), 1);
  EXPECT_TRUE(map.point(0).bad);
  EXPECT_FALSE(map.point(1).bad);
  EXPECT_FALSE(map.point(2).bad);
  EXPECT_EQ(recent, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(cullRecentPoints(map, 3, recent), 0);
  EXPECT_TRUE(recent.empty()) << "three keyframes on, the survivors leave probation";
}

TEST(Culling, RedundantKeyframesGoNeverTheFirstOrTheNewest) {
  Map map = sharedView(6, 30);  // every point seen by all six: each keyframe is redundant
  const int culled = cullKeyFrames(map, 5);
  EXPECT_EQ(culled, 3);
  EXPECT_FALSE(map.keyframe(0).bad);
  EXPECT_FALSE(map.keyframe(5).bad);
  int alive = 0;
  for (int k = 0; k < map.keyframes(); ++k) alive += map.keyframe(k).bad ? 0 : 1;
  EXPECT_EQ(alive, 6 - culled);
  EXPECT_EQ(alive, 3) << "culling stops once the points are seen by three keyframes only";
  Map sparse = sharedView(3, 30);  // two other observers at most: nothing is redundant
  EXPECT_EQ(cullKeyFrames(sparse, 2), 0);
}

TEST(MapSnapshot, IsTheMapAtOneVersionAndStaysSo) {
  Map map = sharedView(4, 20);
  map.eraseKeyFrame(2);
  const std::shared_ptr<const MapSnapshot> s = takeSnapshot(map);
  EXPECT_EQ(s->version, map.version());
  ASSERT_EQ(s->keyframes.size(), 3U) << "the culled keyframe is left out";
  EXPECT_EQ(s->keyframes[2].id, 3);
  EXPECT_EQ(s->points.size(), 20U);
  ASSERT_EQ(s->observationsOf(s->points[7]).size(), 3U);
  EXPECT_TRUE(std::ranges::equal(s->observationsOf(s->points[7]), map.point(7).observations));
  EXPECT_EQ(s->observations.size(), 20U * 3U) << "every point's observations in one array";
  // The map moves on; the snapshot does not.
  const Vec3 before = s->points[7].Xw;
  map.point(7).Xw += Vec3(1, 0, 0);
  map.keyframe(3).Tcw = SE3::Identity();
  map.erasePoint(8);
  EXPECT_EQ(s->points[7].Xw, before);
  EXPECT_FALSE(s->keyframes[2].Tcw.isApprox(SE3::Identity()));
  EXPECT_EQ(s->observationsOf(s->points[8]).size(), 3U);
  EXPECT_GT(map.version(), s->version);
  EXPECT_EQ(s->keyframes[0].features.get(), map.keyframe(0).features.get()) << "features shared, not copied";
}

TEST(MapSnapshot, ChannelHandsTheNewestToTheReaderOnRequest) {
  Map map = sharedView(2, 5);
  SnapshotChannel channel;
  SnapshotChannel::Ptr got;
  EXPECT_FALSE(channel.wanted());
  EXPECT_FALSE(channel.take(got));
  channel.request();
  ASSERT_TRUE(channel.wanted());
  channel.publish(takeSnapshot(map));
  EXPECT_FALSE(channel.wanted());
  ASSERT_TRUE(channel.take(got));
  EXPECT_EQ(got->version, map.version());
  EXPECT_FALSE(channel.take(got)) << "one snapshot per request";
}

// A reused slot holds the same copy a fresh snapshot would, however the map changed since it
// was written last (keyframes culled, points erased), and is not written while a reader holds it.
TEST(SnapshotPool, WritesASlotAgainOnlyOnceItsReadersLetGoAndThenAllocatesNoStorage) {
  Map map = sharedView(4, 20);
  SnapshotPool pool(2);
  SnapshotPool::Ptr first = pool.take(map);
  const MapSnapshot* slot = first.get();
  ASSERT_EQ(first->keyframes.size(), 4U);
  map.eraseKeyFrame(2);
  map.erasePoint(8);
  map.point(7).Xw += Vec3(1, 0, 0);
  SnapshotPool::Ptr second = pool.take(map);
  EXPECT_NE(second.get(), slot) << "the first is held: the other slot";
  EXPECT_EQ(first->keyframes.size(), 4U) << "a held snapshot is not written";
  SnapshotPool::Ptr third = pool.take(map);
  EXPECT_NE(third.get(), slot);
  EXPECT_NE(third.get(), second.get()) << "every slot held: a fresh snapshot";
  first.reset();
  third.reset();
  map.point(7).Xw += Vec3(1, 0, 0);
  std::uint64_t allocations = 0;
  {
    const test::AllocationScope scope;
    first = pool.take(map);
    allocations = scope.count();
  }
  EXPECT_EQ(first.get(), slot) << "let go of: written again";
  EXPECT_LE(allocations, 1U) << "the reader's pointer only: the storage was there";
  const std::shared_ptr<const MapSnapshot> fresh = takeSnapshot(map);
  EXPECT_EQ(first->version, fresh->version);
  ASSERT_EQ(first->keyframes.size(), fresh->keyframes.size());
  for (std::size_t k = 0; k < fresh->keyframes.size(); ++k) {
    EXPECT_EQ(first->keyframes[k].id, fresh->keyframes[k].id);
    EXPECT_EQ(first->keyframes[k].points, fresh->keyframes[k].points);
    EXPECT_TRUE(first->keyframes[k].Tcw.isApprox(fresh->keyframes[k].Tcw));
  }
  ASSERT_EQ(first->points.size(), fresh->points.size());
  for (std::size_t p = 0; p < fresh->points.size(); ++p) {
    EXPECT_EQ(first->points[p].Xw, fresh->points[p].Xw) << p;
    EXPECT_TRUE(std::ranges::equal(first->observationsOf(first->points[p]), fresh->observationsOf(fresh->points[p])))
        << p;
  }
  EXPECT_EQ(first->observationsOf(first->points[8]).size(), 0U) << "the erased point's observations are gone";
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
