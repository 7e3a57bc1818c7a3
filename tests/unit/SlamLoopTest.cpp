// Loop closing and its map surgery (issue 7) on synthetic scenes with known truth: a keyframe K
// that returns to the first keyframe's place after a chain of drifted keyframes is verified,
// corrected and fused into the first keyframe's points; corrections computed on a copy are merged
// with keyframes and points made meanwhile; a verified place the wheel odometry disagrees with is
// refused; loop candidates must be consistent over keyframes; the
// observation fit tells true keyframe poses from shifted ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "firmware_app/slam/loop/GlobalBa.hpp"
#include "firmware_app/slam/loop/LoopClosing.hpp"
#include "firmware_app/slam/loop/LoopDetector.hpp"
#include "firmware_app/slam/map/MapCorrection.hpp"

namespace explorb::slam {
namespace {

const std::vector<float> kInvSigma2 = {1.0F, 0.694F, 0.482F, 0.335F, 0.233F, 0.162F, 0.112F, 0.078F};

SE3 pose(double x, double z, double yawRad) {  // world to camera; the camera at (x, 0, z), turned about y
  SE3 Twc = SE3::Identity();
  Twc.linear() = Eigen::AngleAxisd(yawRad, Vec3::UnitY()).toRotationMatrix();
  Twc.translation() = Vec3(x, 0, z);
  return Twc.inverse();
}

// A world of points with one random descriptor each; frames see them with depth.
struct Scene {
  RgbdCamera cam;
  std::vector<Vec3> points;
  cv::Mat descriptors;
  std::mt19937 rng{7};

  int add(const Vec3& p) {
    std::uniform_int_distribution<int> byte(0, 255);
    cv::Mat d(1, 32, CV_8UC1);
    for (int c = 0; c < 32; ++c) d.at<std::uint8_t>(0, c) = static_cast<std::uint8_t>(byte(rng));
    descriptors.push_back(d);
    points.push_back(p);
    return static_cast<int>(points.size()) - 1;
  }
  // A block of points 2-4 m in front of the camera at Tcw.
  std::vector<int> block(const SE3& Tcw, int n) {
    std::uniform_real_distribution<double> u(-1, 1), z(2, 4);
    std::vector<int> out;
    for (int i = 0; i < n; ++i) {
      const double depth = z(rng);
      const double y = u(rng), x = u(rng);  // y first: the scene the tolerances were measured on
      out.push_back(add(Tcw.inverse() * Vec3{x * depth * 0.5, y * depth * 0.35, depth}));
    }
    return out;
  }
  // The frame of a camera at true pose `truth` seeing `ids`, its pose set to `estimate`.
  Frame frame(const SE3& truth, const SE3& estimate, const std::vector<int>& ids, std::vector<int>& seen) const {
    Frame f;
    f.width = 640;
    f.height = 480;
    f.Tcw = estimate;
    seen.clear();
    for (int id : ids) {
      const Vec3 Xc = truth * points[static_cast<std::size_t>(id)];
      const Vec3 uvr = cam.project(Xc);
      if (Xc.z() < 0.3 || uvr.x() < 0 || uvr.y() < 0 || uvr.x() >= 640 || uvr.y() >= 480) continue;
      f.keypoints.emplace_back(static_cast<float>(uvr.x()), static_cast<float>(uvr.y()), 31.0F, -1.0F, 0.0F, 0);
      f.depth.push_back(static_cast<float>(Xc.z()));
      f.descriptors.push_back(descriptors.row(id));
      seen.push_back(id);
    }
    f.grid.build(f.keypoints, f.width, f.height);
    return f;
  }
};

// A small vocabulary over the scene's descriptors, in "images" of 50.
Vocabulary trainOn(const Scene& s) {
  std::vector<cv::Mat> images;
  for (int r = 0; r < s.descriptors.rows; r += 50)
    images.push_back(s.descriptors.rowRange(r, std::min(r + 50, s.descriptors.rows)));
  return Vocabulary::train(images, 8, 3);
}

// Adds a keyframe whose keypoints see the given map points (-1: a new point at the drifted
// position `drift * truth`).
int addKeyframe(Map& map, const Scene& s, const Frame& f, const std::vector<int>& seen, std::vector<int>& mapPointOf,
                const SE3& drift) {
  std::vector<int> matched(f.size(), -1);
  for (std::size_t k = 0; k < seen.size(); ++k) matched[k] = mapPointOf[static_cast<std::size_t>(seen[k])];
  const int kf = map.addKeyFrame(f, matched);
  for (std::size_t k = 0; k < seen.size(); ++k) {
    if (matched[k] >= 0) continue;
    mapPointOf[static_cast<std::size_t>(seen[k])] =
        map.addPoint(drift * s.points[static_cast<std::size_t>(seen[k])], kf, static_cast<int>(k));
  }
  return kf;
}

// Every observation of a live point is its keyframe's entry, and every entry is an observation.
void expectConsistent(const Map& map) {
  for (int p = 0; p < map.points(); ++p) {
    const MapPoint& mp = map.point(p);
    if (mp.bad) {
      EXPECT_TRUE(mp.observations.empty()) << "bad point " << p << " still observed";
      continue;
    }
    for (const auto& [kf, kp] : mp.observations) EXPECT_EQ(map.keyframe(kf).points[static_cast<std::size_t>(kp)], p);
  }
  for (int k = 0; k < map.keyframes(); ++k) {
    for (int p : map.keyframe(k).points) {
      if (p < 0) continue;
      EXPECT_FALSE(map.point(p).bad) << "keyframe " << k << " sees erased point " << p;
    }
  }
}

// Keyframe A at the start's place, a chain of drifting keyframes away from it, and K back at the
// place: the loop of the tests below.
struct ReturnAfterDrift {
  Scene s;
  Map map;
  std::vector<int> place;  // the start's points, seen by A and again by K
  int kfA{-1}, kfK{-1};
  SE3 aTruth, kTruth, finalDrift;
};

void buildReturnAfterDrift(ReturnAfterDrift& r) {
  Scene& s = r.s;
  Map& map = r.map;
  // The place of the start, seen by keyframe A (its points mapped at the truth).
  const SE3 startTruth = pose(0, 0, 0);
  const std::vector<int> place = s.block(startTruth, 300);
  std::vector<int> mapPointOf;
  std::vector<int> seen;
  mapPointOf.assign(400, -1);
  const Frame a = s.frame(startTruth, startTruth, place, seen);
  r.kfA = addKeyframe(map, s, a, seen, mapPointOf, SE3::Identity());
  // A chain of keyframes away from it (each sharing a block with the next), drifting more and
  // more: in the end 0.5 m and 6 deg, far more than a pose-proximity search would bridge.
  const SE3 finalDrift = pose(0.5, 0.1, 0.1).inverse();  // a change of the world frame
  std::vector<int> previousBlock;
  for (int i = 1; i <= 10; ++i) {
    const SE3 truth = pose(3.0 + 0.4 * i, 6.0, M_PI);
    const double t = i / 11.0;
    const SE3 drift = expSE3(t * logSE3(finalDrift));
    std::vector<int> ids = s.block(truth, 150);
    mapPointOf.resize(s.points.size(), -1);
    ids.insert(ids.end(), previousBlock.begin(), previousBlock.end());
    const Frame f = s.frame(truth, truth * drift.inverse(), ids, seen);
    addKeyframe(map, s, f, seen, mapPointOf, drift);
    previousBlock.assign(ids.begin(), ids.begin() + 150);
  }
  // K: back at the start's place (0.2 m aside), the place's points seen again but mapped anew
  // at the drifted positions, and the last block shared with the chain.
  const SE3 kTruth = pose(0.2, 0.1, 0.05);
  std::vector<int> ids = place;
  ids.insert(ids.end(), previousBlock.begin(), previousBlock.end());
  std::vector<int> duplicateOf = mapPointOf;
  for (int id : place) duplicateOf[static_cast<std::size_t>(id)] = -1;  // not found by tracking: new points
  const Frame k = s.frame(kTruth, kTruth * finalDrift.inverse(), ids, seen);
  r.kfK = addKeyframe(map, s, k, seen, duplicateOf, finalDrift);
  const Vocabulary voc = trainOn(s);
  for (int kf = 0; kf < map.keyframes(); ++kf)
    voc.transform(map.keyframe(kf).features->descriptors, map.keyframe(kf).bow, &map.keyframe(kf).words);
  r.place = place;
  r.aTruth = startTruth;
  r.kTruth = kTruth;
  r.finalDrift = finalDrift;
}

TEST(LoopClosing, ReturnAfterDriftIsVerifiedCorrectedAndFused) {
  ReturnAfterDrift r;
  buildReturnAfterDrift(r);
  const Scene& s = r.s;
  Map& map = r.map;
  const int kfA = r.kfA, kfK = r.kfK;
  const SE3 kTruth = r.kTruth, finalDrift = r.finalDrift;

  LoopWork w;
  prepareLoop(map, kfK, {kfA}, LoopClosingOptions{}, w);
  runLoop(w, s.cam, kInvSigma2);
  ASSERT_TRUE(w.report.closed) << w.report.wordMatches << " word matches, " << w.report.ransacInliers
                               << " RANSAC inliers";
  EXPECT_EQ(w.report.loopKeyframe, kfA);
  EXPECT_GT(w.report.correctionMetres, 0.4);  // the drift it removed
  EXPECT_FALSE(applyLoop(map, w).empty());

  // The essential graph spreads the drift along the loop (the chain's edges and the loop's
  // share it): K keeps a small part of it, the 0.5 m and 0.1 rad it had are mostly gone.
  const SE3 kBefore = kTruth * finalDrift.inverse(), kAfter = map.keyframe(kfK).Tcw;
  auto metres = [&](const SE3& T) { return (T.inverse().translation() - kTruth.inverse().translation()).norm(); };
  auto radians = [&](const SE3& T) { return Eigen::AngleAxisd(T.linear() * kTruth.linear().transpose()).angle(); };
  EXPECT_LT(metres(kAfter), metres(kBefore) / 4);
  EXPECT_LT(radians(kAfter), radians(kBefore) / 4);
  // The place's duplicates are gone: K sees A's points.
  int fused = 0;
  for (std::size_t kp = 0; kp < map.keyframe(kfK).points.size(); ++kp) {
    const int p = map.keyframe(kfK).points[kp];
    fused += p >= 0 && std::any_of(map.point(p).observations.begin(), map.point(p).observations.end(),
                                   [&](const auto& o) { return o.first == kfA; })
                 ? 1
                 : 0;
  }
  EXPECT_GT(fused, 200);
  expectConsistent(map);
  ASSERT_EQ(map.keyframe(kfK).loops.size(), 1U);
  EXPECT_EQ(map.keyframe(kfK).loops[0], kfA);
  // The loop moved the map: work prepared before it is stale.
  LoopWork again;
  prepareLoop(map, kfK, {kfA}, LoopClosingOptions{}, again);
  runLoop(again, s.cam, kInvSigma2);
  map.newEpoch();
  EXPECT_TRUE(applyLoop(map, again).empty());
}

// The tasks' way: verification on the first part of the copy stops at the verified pose; the
// essential graph added afterwards, the same correction follows as from the whole copy at once.
TEST(LoopClosing, AVerifiedLoopWaitsForTheEssentialGraphAndThenClosesAsInOneStep) {
  ReturnAfterDrift r;
  buildReturnAfterDrift(r);
  LoopWork whole, split;
  prepareLoop(r.map, r.kfK, {r.kfA}, LoopClosingOptions{}, whole);
  runLoop(whole, r.s.cam, kInvSigma2);
  ASSERT_TRUE(whole.report.closed);

  prepareVerification(r.map, r.kfK, {r.kfA}, LoopClosingOptions{}, split);
  EXPECT_TRUE(split.graphKf.empty()) << "the O(map) part is not copied for verification";
  EXPECT_TRUE(split.neighbourhood.empty());
  runLoop(split, r.s.cam, kInvSigma2);
  ASSERT_TRUE(split.verified.has_value());
  EXPECT_FALSE(split.report.closed) << "no correction without the essential graph";
  EXPECT_TRUE(applyLoop(r.map, split).empty()) << "nothing to merge yet";
  const int inliers = split.report.inliers;

  ASSERT_TRUE(prepareCorrection(r.map, LoopClosingOptions{}, split));
  runLoop(split, r.s.cam, kInvSigma2);
  ASSERT_TRUE(split.report.closed);
  EXPECT_EQ(split.report.inliers, inliers) << "verified once, not again";
  EXPECT_EQ(split.report.loopKeyframe, whole.report.loopKeyframe);
  EXPECT_DOUBLE_EQ(split.report.correctionMetres, whole.report.correctionMetres);
  ASSERT_EQ(split.corrections.size(), whole.corrections.size());
  for (std::size_t c = 0; c < whole.corrections.size(); ++c) {
    EXPECT_TRUE(split.corrections[c].optimised.isApprox(whole.corrections[c].optimised, 1e-9)) << c;
  }
  EXPECT_EQ(split.fusion.size(), whole.fusion.size());

  // K culled between the two parts: no correction.
  LoopWork culled;
  prepareVerification(r.map, r.kfK, {r.kfA}, LoopClosingOptions{}, culled);
  runLoop(culled, r.s.cam, kInvSigma2);
  r.map.eraseKeyFrame(r.kfK);
  EXPECT_FALSE(prepareCorrection(r.map, LoopClosingOptions{}, culled));
}

TEST(LoopClosing, AVerifiedPlaceTheOdometrySaysWasNotDrivenToIsRefused) {
  ReturnAfterDrift r;
  buildReturnAfterDrift(r);
  OdometryOptions odometry;  // the camera level, looking along base_link's x
  odometry.Tbc.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  odometry.Tbc.translation() = Vec3(0.20, 0, 0.21);
  const auto baseAt = [&](const SE3& Tcw) { return SE3(Tcw.inverse() * odometry.Tbc.inverse()); };
  KeyFrame& a = r.map.keyframe(r.kfA);
  KeyFrame& k = r.map.keyframe(r.kfK);
  a.hasOdometry = k.hasOdometry = true;
  a.Twb = baseAt(r.aTruth);
  k.driven = 10;  // m and rad between them: the gate is about 0.2 m and 0.3 rad wide
  k.turned = 2 * M_PI;
  const auto loopWith = [&](const SE3& kOdometry, const LoopClosingOptions& o = {}) {
    k.Twb = kOdometry;
    LoopWork w;
    prepareLoop(r.map, r.kfK, {r.kfA}, o, w, &odometry);
    runLoop(w, r.s.cam, kInvSigma2, o);
    return w.report;
  };
  // The odometry drifted 0.3 m over the 10 m: within its model, the loop closes.
  const LoopReport drifted = loopWith(baseAt(pose(0.5, 0.1, 0.05)));
  EXPECT_TRUE(drifted.closed);
  EXPECT_EQ(drifted.refusedByOdometry, 0);
  // The wheels put K 1.2 m from the place the images verified: an alike place elsewhere.
  const LoopReport elsewhere = loopWith(baseAt(pose(1.4, 0.1, 0.05)));
  EXPECT_FALSE(elsewhere.closed);
  EXPECT_EQ(elsewhere.refusedByOdometry, 1);
  EXPECT_GE(elsewhere.inliers, LoopClosingOptions{}.minInliers) << "the images alone verified it";
  // 0.7 m off along one axis: inside the 6-dof chi2 (11.9 of 22.46 at 0.2 m sigma), but 3.4
  // sigma on that axis: refused by the position's own gate (the bookstore's alike shelves).
  const SE3 offOneAxis = baseAt(pose(0.9, 0.1, 0.05));
  LoopClosingOptions chi2Only;
  chi2Only.odometryGateSigmas = 1e9;
  EXPECT_TRUE(loopWith(offOneAxis, chi2Only).closed) << "the chi2 alone lets it pass";
  const LoopReport offAxis = loopWith(offOneAxis);
  EXPECT_FALSE(offAxis.closed);
  EXPECT_EQ(offAxis.refusedByOdometry, 1);
}

TEST(LoopClosing, AnotherPlaceIsRejected) {
  Scene s;
  Map map;
  std::vector<int> seen, mapPointOf(700, -1);
  const int kfA = addKeyframe(map, s, s.frame(pose(0, 0, 0), pose(0, 0, 0), s.block(pose(0, 0, 0), 300), seen), seen,
                              mapPointOf, SE3::Identity());
  const int kfK = addKeyframe(map, s, s.frame(pose(5, 5, 1), pose(5, 5, 1), s.block(pose(5, 5, 1), 300), seen), seen,
                              mapPointOf, SE3::Identity());
  const Vocabulary voc = trainOn(s);
  for (int kf = 0; kf < map.keyframes(); ++kf)
    voc.transform(map.keyframe(kf).features->descriptors, map.keyframe(kf).bow, &map.keyframe(kf).words);
  LoopWork w;
  prepareLoop(map, kfK, {kfA}, LoopClosingOptions{}, w);
  runLoop(w, s.cam, kInvSigma2);
  EXPECT_FALSE(w.report.closed);
  EXPECT_TRUE(applyLoop(map, w).empty());
}

// Four keyframes along a line, each seeing its own block and a shared one, mapped at the truth.
std::vector<SE3> fourKeyframes(Scene& s, Map& map) {
  std::vector<int> seen, mapPointOf;
  std::vector<SE3> truth;
  const std::vector<int> shared = s.block(pose(0.6, 0, 0), 200);  // seen by every keyframe
  for (int i = 0; i < 4; ++i) {
    truth.push_back(pose(0.4 * i, 0, 0.05 * i));
    std::vector<int> ids = s.block(truth.back(), 100);
    ids.insert(ids.end(), shared.begin(), shared.end());
    mapPointOf.resize(s.points.size(), -1);
    addKeyframe(map, s, s.frame(truth.back(), truth.back(), ids, seen), seen, mapPointOf, SE3::Identity());
  }
  return truth;
}

TEST(GlobalBa, SlicesGoOnWithTheSameCopyAndMergeOnce) {
  Scene s;
  Map map;
  const std::vector<SE3> truth = fourKeyframes(s, map);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.02);
  for (int p = 0; p < map.points(); ++p) map.point(p).Xw += Vec3{noise(rng), noise(rng), noise(rng)};
  for (int k = 1; k < map.keyframes(); ++k) map.keyframe(k).Tcw.translation() += Vec3(0.03, 0, 0);
  GlobalBaWork w;
  prepareGlobalBa(map, s.cam, kInvSigma2, w, 5);
  BundleAdjuster adjuster;
  int runs = 0;
  while (!runGlobalBa(w, s.cam, adjuster, 1e-6)) ++runs;  // one iteration per slice
  EXPECT_EQ(w.slices, runs + 1);
  EXPECT_GE(w.slices, 2);
  EXPECT_LE(w.report.iterations, 5);
  EXPECT_EQ(w.report.iterations, w.slices);
  EXPECT_LT(w.report.finalChi2, 0.01 * w.report.initialChi2);
  EXPECT_EQ(applyGlobalBa(map, w).size(), static_cast<std::size_t>(map.keyframes()));
  for (int k = 1; k < map.keyframes(); ++k) {
    EXPECT_LT((map.keyframe(k).Tcw.translation() - truth[static_cast<std::size_t>(k)].translation()).norm(), 0.01)
        << k;  // from 0.03
  }
  // Stopped (shutdown): finished at once, after the one iteration a run always makes.
  GlobalBaWork again;
  prepareGlobalBa(map, s.cam, kInvSigma2, again);
  const std::atomic<bool> stop{true};
  EXPECT_TRUE(runGlobalBa(again, s.cam, adjuster, 0, &stop));
  EXPECT_TRUE(again.report.interrupted);
}

TEST(ObservationFit, TheTruePosesFitExactObservationsAndAShiftedKeyframeDoesNot) {
  Scene s;
  Map map;
  const std::vector<SE3> truth = fourKeyframes(s, map);
  BundleAdjuster adjuster;
  const ObservationFit exact = observationFit(map, s.cam, kInvSigma2, truth, adjuster);
  std::vector<SE3> shifted = truth;
  shifted[3] = pose(0.4 * 3 + 0.05, 0, 0.15);  // 5 cm aside
  const ObservationFit off = observationFit(map, s.cam, kInvSigma2, shifted, adjuster);
  EXPECT_GT(exact.inliers, 700);
  EXPECT_LT(exact.chi2PerObservation, 0.01);  // keypoints rounded to float only
  EXPECT_GT(off.chi2PerObservation + off.outliers, 100 * (exact.chi2PerObservation + exact.outliers) + 0.5);
}

TEST(MapCorrection, KeyframesAndPointsMadeMeanwhileFollowTheirParentsAndReferences) {
  Scene s;
  Map map;
  std::vector<int> seen, mapPointOf(1000, -1);
  std::vector<SE3> truth;
  std::vector<int> previous;
  for (int i = 0; i < 4; ++i) {
    truth.push_back(pose(0.3 * i, 0, 0));
    const std::vector<int> ids = s.block(truth.back(), 60);
    std::vector<int> all = ids;
    all.insert(all.end(), previous.begin(), previous.end());
    addKeyframe(map, s, s.frame(truth.back(), truth.back(), all, seen), seen, mapPointOf, SE3::Identity());
    previous = ids;
  }
  // A copy saw keyframes 0-2 and moved 1 and 2 by the same change of frame W; keyframe 3 (made
  // after the copy) and its points must follow keyframe 2, its parent.
  const SE3 W = pose(0.1, 0.2, 0.05);
  std::vector<KeyFrameCorrection> c;
  for (int k = 0; k < 3; ++k)
    c.push_back({k, map.keyframe(k).Tcw, k == 0 ? map.keyframe(k).Tcw : map.keyframe(k).Tcw * W.inverse()});
  ASSERT_EQ(map.keyframe(3).parent, 2);
  const SE3 before3 = map.keyframe(3).Tcw;
  int pointOf3 = -1;
  for (int p = 0; p < map.points(); ++p) pointOf3 = map.point(p).firstKeyframe == 3 ? p : pointOf3;
  ASSERT_GE(pointOf3, 0);
  const Vec3 X3 = map.point(pointOf3).Xw;
  const auto epoch = map.epoch();
  const std::vector<SE3> before = applyCorrection(map, c);
  EXPECT_TRUE(before[3].isApprox(before3));
  EXPECT_TRUE(map.keyframe(3).Tcw.isApprox(before3 * W.inverse(), 1e-9));
  EXPECT_TRUE(map.point(pointOf3).Xw.isApprox(W * X3, 1e-9));
  EXPECT_TRUE(map.keyframe(0).Tcw.isApprox(truth[0], 1e-12));
  EXPECT_EQ(map.epoch(), epoch + 1);
}

TEST(Map, ReplacePointMovesEveryObservation) {
  Scene s;
  Map map;
  std::vector<int> seen, mapPointOf(200, -1);
  const std::vector<int> ids = s.block(pose(0, 0, 0), 50);
  addKeyframe(map, s, s.frame(pose(0, 0, 0), pose(0, 0, 0), ids, seen), seen, mapPointOf, SE3::Identity());
  std::vector<int> fresh(200, -1);  // the second keyframe maps the same places anew
  addKeyframe(map, s, s.frame(pose(0.1, 0, 0), pose(0.1, 0, 0), ids, seen), seen, fresh, SE3::Identity());
  addKeyframe(map, s, s.frame(pose(0.2, 0, 0), pose(0.2, 0, 0), ids, seen), seen, fresh, SE3::Identity());
  const int from = fresh[static_cast<std::size_t>(ids[0])], to = mapPointOf[static_cast<std::size_t>(ids[0])];
  ASSERT_EQ(map.point(from).observations.size(), 2U);
  const int live = map.livePoints();
  map.replacePoint(from, to);
  EXPECT_EQ(map.livePoints(), live - 1);
  EXPECT_TRUE(map.point(from).bad);
  EXPECT_EQ(map.point(to).observations.size(), 3U);
  EXPECT_GT(map.keyframe(0).covisibility.count(2), 0U);
  expectConsistent(map);
}

TEST(LoopDetector, CandidatesMustBeConsistentOverConsecutiveKeyframes) {
  // Keyframes 0-29 along a route, each with its own words and covisible with its neighbours;
  // keyframes 20-25 look like keyframes 2-7 again (a return). A single look-alike is not a loop.
  Map map;
  KeyFrameDatabase db;
  Frame f;
  f.width = 640;
  f.height = 480;
  auto words = [](int place) {
    BowVector b;
    for (int w = 0; w < 20; ++w) b.words.emplace_back(static_cast<WordId>(place * 100 + w), 0.05F);
    return b;
  };
  LoopDetector detector;
  std::vector<int> found;
  for (int k = 0; k < 30; ++k) {
    const int kf = map.addKeyFrame(f, {});
    if (kf > 0) {  // covisible with the previous keyframe
      map.keyframe(kf).covisibility[kf - 1] = 30;
      map.keyframe(kf - 1).covisibility[kf] = 30;
    }
    const bool returned = k >= 20 && k <= 25, lookAlike = k == 15;
    map.keyframe(kf).bow = words(returned ? k - 18 : lookAlike ? 3 : k);
    const LoopDetection d = detector.detect(map, db, kf);
    if (!d.candidates.empty()) found.push_back(kf);
    db.add(kf, map.keyframe(kf).bow);
  }
  // Returns from keyframe 20: candidates at 20, 21 and 22 overlap (as groups of covisible
  // keyframes), so 22 is the first with a consistent loop; the look-alike at 15 never is.
  ASSERT_FALSE(found.empty());
  EXPECT_EQ(found.front(), 22);
  EXPECT_EQ(std::count(found.begin(), found.end(), 15), 0);
  detector.closed(25);
  EXPECT_TRUE(detector.detect(map, db, 29).candidates.empty());  // within 10 keyframes of the loop
}

}  // namespace
}  // namespace explorb::slam
