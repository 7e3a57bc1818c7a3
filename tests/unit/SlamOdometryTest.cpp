// Wheel odometry in tracking (issue 9): the prediction through the camera mount, the prior's
// information (its chi-square is 1 at one sigma, and a yaw error moves the camera sideways by the
// mount's lever arm), the prior holding the directions the matches cannot see, and the tracker on
// a synthetic scene: a view that does not track coasts on the odometry and then goes LOST with the
// dead reckoning as its pose, tracking comes back where the odometry says, and a visual solution
// that disagrees with the odometry is refused, and so is a relocalisation to a place the dead
// reckoning cannot have reached (each with its control without odometry); an unmapped view reached
// through a blank one is bridged on the dead reckoning (its control with the bridge off); and the
// keyframes keep their odometry, which ties consecutive ones in the local BA's window, also across
// a bridge.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "firmware_app/slam/tracking/Tracker.hpp"

namespace explorb::slam {
namespace {

const std::vector<float> kScales = {1.0F, 1.2F, 1.44F, 1.728F, 2.0736F, 2.48832F, 2.985984F, 3.5831808F};
const std::vector<float> kInvSigma2 = {1.0F, 0.694F, 0.482F, 0.335F, 0.233F, 0.162F, 0.112F, 0.078F};

// The optical frame level, 0.20 m ahead of and 0.21 m above base_link (SPEC section 6).
SE3 mount() {
  SE3 Tbc = SE3::Identity();
  Tbc.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Tbc.translation() = Vec3(0.20, 0, 0.21);
  return Tbc;
}

OdometryOptions options() {
  OdometryOptions o;
  o.Tbc = mount();
  return o;
}

// The camera in the world of the first camera (the tracker's), for the base at Twb (odometry
// frame, the base at its origin when the first frame was taken).
SE3 cameraTcw(const SE3& Twb) {
  const SE3 Tbc = mount();
  return (Tbc.inverse() * Twb * Tbc).inverse();
}

TEST(OdometryPrior, PredictsTheCameraThroughTheMount) {
  const SE3 Twb0 = planarPose(1.0, -0.5, 0.3), Twb1 = planarPose(1.1, -0.45, 0.42);
  const PosePrior p = odometryPrior(cameraTcw(Twb0), Twb0, Twb1, 0.11, 0.12, options());
  EXPECT_TRUE(p.Tcw.matrix().isApprox(cameraTcw(Twb1).matrix(), 1e-9));
  EXPECT_NEAR(priorChi2(p, p.Tcw), 0, 1e-12);
}

TEST(OdometryPrior, ChiSquareIsOneAtOneSigmaOfTheBaseAndHeightIsHeldTight) {
  const OdometryOptions o = options();
  const SE3 Twb0 = planarPose(0, 0, 0), Twb1 = planarPose(0.1, 0, 0);
  const PosePrior p = odometryPrior(cameraTcw(Twb0), Twb0, Twb1, 0.1, 0, o);
  const double st = o.sigmaTranslation + o.translationRate * 0.1;
  // The base one sigma further forward: the camera one sigma further along its optical axis.
  EXPECT_NEAR(priorChi2(p, cameraTcw(planarPose(0.1 + st, 0, 0))), 1.0, 1e-6);
  EXPECT_NEAR(priorChi2(p, cameraTcw(planarPose(0.1, st, 0))), 1.0, 1e-6);
  // One sigma of yaw about the axle is one sigma in chi-square, though the camera 0.2 m ahead of
  // it moved sideways too.
  EXPECT_NEAR(priorChi2(p, cameraTcw(planarPose(0.1, 0, o.sigmaRotation))), 1.0, 1e-6);
  // Height is held tight: 3 cm up is far outside a flat floor's prior.
  SE3 lifted = Twb1;
  lifted.translation().z() = 0.03;
  EXPECT_GT(priorChi2(p, cameraTcw(lifted)), o.gateChi2);
}

TEST(PoseOptimizer, ThePriorHoldsWhatTheMatchesCannotSee) {
  // Noisy mono matches of points 200 m away fix the rotation but hardly the translation.
  const RgbdCamera cam;
  const SE3 truth = cameraTcw(planarPose(0.3, 0.1, 0.2));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> noise(0, 0.5);
  std::vector<PoseMatch> matches;
  for (int i = 0; i < 80; ++i) {
    const Vec3 Xc{u(rng) * 120, u(rng) * 90, 200};
    PoseMatch m;
    m.Xw = truth.inverse() * Xc;
    m.obs.z = cam.project(Xc) + Vec3{noise(rng), noise(rng), 0};
    matches.push_back(m);
  }
  PosePrior prior;
  prior.Tcw = truth;
  prior.information = odometryPrior(truth, SE3::Identity(), SE3::Identity(), 0, 0, options()).information;
  const SE3 start = expSE3((Vec6() << 0.01, -0.01, 0.005, 0.05, -0.04, 0.06).finished()) * truth;
  const PoseResult with = optimizePose(cam, start, matches, {}, &prior);
  const SE3 err = with.Tcw * truth.inverse();
  EXPECT_LT(err.translation().norm(), 0.002);
  EXPECT_LT(Eigen::AngleAxisd(err.linear()).angle(), 2e-4);
  // Control: without the prior the noise moves the translation by metres.
  const PoseResult without = optimizePose(cam, start, matches);
  EXPECT_GT((without.Tcw * truth.inverse()).translation().norm(), 0.1);
}

// A box of points around a corridor, each with its own random descriptor; frames see them with depth.
struct Scene {
  RgbdCamera cam;
  std::vector<Vec3> points;  // in the first camera's frame
  cv::Mat descriptors;

  explicit Scene(unsigned seed = 11) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> x(-4.0, 4.0), y(-1.0, 1.2), z(1.5, 5.0);
    std::uniform_int_distribution<int> byte(0, 255);
    for (int i = 0; i < 2500; ++i) {
      points.push_back(Vec3{x(rng), y(rng), z(rng)});
      cv::Mat d(1, 32, CV_8UC1);
      for (int c = 0; c < 32; ++c) d.at<std::uint8_t>(0, c) = static_cast<std::uint8_t>(byte(rng));
      descriptors.push_back(d);
    }
  }
  // What a camera at Tcw sees (nothing when `blank`: a white wall).
  Frame frame(const SE3& Tcw, double stamp, bool blank = false) const {
    Frame f;
    f.width = 640;
    f.height = 480;
    f.stamp = stamp;
    f.descriptors = cv::Mat(0, 32, CV_8UC1);
    for (std::size_t i = 0; i < points.size() && !blank; ++i) {
      const Vec3 Xc = Tcw * points[i];
      if (Xc.z() < 0.5) continue;
      const Vec3 uvr = cam.project(Xc);
      if (uvr.x() < 0 || uvr.y() < 0 || uvr.x() >= 640 || uvr.y() >= 480) continue;
      // Closer than from the first camera (where the map saw it at octave 0): a coarser octave.
      const int octave =
          std::clamp(static_cast<int>(std::lround(std::log(points[i].norm() / Xc.z()) / std::log(1.2))), 0, 7);
      f.keypoints.emplace_back(static_cast<float>(uvr.x()), static_cast<float>(uvr.y()), 31.0F, -1.0F, 0.0F, octave);
      f.depth.push_back(static_cast<float>(Xc.z()));
      f.descriptors.push_back(descriptors.row(static_cast<int>(i)));
    }
    f.grid.build(f.keypoints, f.width, f.height);
    return f;
  }
};

// The base drives a left arc: 1 cm and 0.5 deg per frame (0.3 m/s, 15 deg/s).
SE3 baseAt(int frame) {
  const double v = 0.01, w = 0.0087, R = v / w, yaw = w * frame;
  return planarPose(R * std::sin(yaw), R * (1 - std::cos(yaw)), yaw);
}

double error(const Frame& f, int frame) { return (f.Tcw * cameraTcw(baseAt(frame)).inverse()).translation().norm(); }

struct Drive {
  std::vector<TrackingResult> results;
  std::vector<double> errors;
  PlaceCounters place;
};

struct DriveOptions {
  bool placeRecognition{false};  // a vocabulary of the scene's descriptors (relocalisation on)
  int unmappedFrom{1 << 30};     // from this frame on the view is of other points: a part not mapped
  bool bridge{true};             // OdometryOptions' bridge on
};

// Frames 0..n-1; `blank(k)`: frame k sees nothing; `seenFrom(k)`: where frame k's view is really
// taken (the truth unless a test fakes a wrong view).
template <class Blank, class View>
Drive drive(bool withOdometry, int n, Blank blank, View seenFrom, const DriveOptions& d = {}) {
  const Scene s, unmapped(12);
  TrackerOptions o;
  o.odometry = options();
  if (!d.bridge) o.odometry.bridgePoints = 0;
  const bool placeRecognition = d.placeRecognition;
  std::optional<Vocabulary> vocabulary;  // trained only when asked: slow in the sanitizer builds
  if (placeRecognition) {
    std::vector<cv::Mat> images;
    for (int r = 0; r < s.descriptors.rows; r += 50) images.push_back(s.descriptors.rowRange(r, r + 50));
    vocabulary = Vocabulary::train(images, 8, 3);
  }
  Tracker tracker(s.cam, kScales, kInvSigma2, o, vocabulary ? &*vocabulary : nullptr);
  Drive run;
  for (int k = 0; k < n; ++k) {
    Frame f = (k >= d.unmappedFrom ? unmapped : s).frame(seenFrom(k), k / 30.0, blank(k));
    const SE3 Twb = baseAt(k);
    run.results.push_back(tracker.track(f, withOdometry ? &Twb : nullptr));
    run.errors.push_back(error(f, k));
  }
  run.place = tracker.placeCounters();
  return run;
}

TEST(TrackerOdometry, ABlankViewCoastsThenIsLostOnDeadReckoningAndTrackingComesBack) {
  const auto blank = [](int k) { return k >= 10 && k < 60; };  // 50 frames of white wall
  const auto truth = [](int k) { return cameraTcw(baseAt(k)); };
  const Drive with = drive(true, 70, blank, truth);
  for (int k = 1; k < 10; ++k) ASSERT_EQ(with.results[static_cast<std::size_t>(k)].state, TrackingState::Ok) << k;
  for (int k = 10; k < 40; ++k) {
    const TrackingResult& r = with.results[static_cast<std::size_t>(k)];
    EXPECT_EQ(r.state, TrackingState::Ok) << k;
    EXPECT_TRUE(r.coasting) << k;
    EXPECT_FALSE(r.keyframe) << k;
  }
  for (int k = 40; k < 60; ++k) EXPECT_EQ(with.results[static_cast<std::size_t>(k)].state, TrackingState::Lost) << k;
  EXPECT_LT(with.errors[55], 0.002) << "LOST, the pose is the odometry's dead reckoning";
  for (int k = 60; k < 70; ++k) {
    EXPECT_EQ(with.results[static_cast<std::size_t>(k)].state, TrackingState::Ok) << k;
    EXPECT_FALSE(with.results[static_cast<std::size_t>(k)].coasting) << k;
    EXPECT_LT(with.errors[static_cast<std::size_t>(k)], 0.005) << k;
  }
  // Control: without odometry the blank view is LOST at once and 50 cm and 25 deg later the map is
  // not found again from the last pose (no vocabulary, so no relocalisation either).
  const Drive without = drive(false, 70, blank, truth);
  EXPECT_EQ(without.results[10].state, TrackingState::Lost);
  EXPECT_EQ(without.results[65].state, TrackingState::Lost);
}

TEST(TrackerOdometry, AViewThatJumpsAgainstTheOdometryIsRefused) {
  // From frame 20 on, the view is taken 6 cm to the left of where the base is: what an aliased
  // floor does to a visual solution. Every match agrees with the wrong pose.
  const auto never = [](int) { return false; };
  const auto shifted = [](int k) {
    SE3 Twb = baseAt(k);
    if (k >= 20 && k < 25) Twb.translation().y() += 0.06;
    return cameraTcw(Twb);
  };
  const Drive with = drive(true, 30, never, shifted);
  for (int k = 20; k < 25; ++k) {
    const TrackingResult& r = with.results[static_cast<std::size_t>(k)];
    EXPECT_TRUE(r.rejected) << k;
    EXPECT_TRUE(r.coasting) << k;
    EXPECT_LT(with.errors[static_cast<std::size_t>(k)], 0.002) << k << ": the odometry's pose, not the view's";
  }
  EXPECT_FALSE(with.results[26].coasting);
  EXPECT_LT(with.errors[27], 0.002);
  // Control: without odometry the jump is a possible step and is taken.
  const Drive without = drive(false, 30, never, shifted);
  EXPECT_EQ(without.results[20].state, TrackingState::Ok);
  EXPECT_FALSE(without.results[20].rejected);
  EXPECT_GT(without.errors[20], 0.05);
}

TEST(TrackerOdometry, AViewThatSlidesAwayFromTheOdometryFrameByFrameIsRefused) {
  // From frame 20 on, the view turns 1 deg a frame further from the base's heading than the
  // wheels: each frame's step is within the odometry's gate from the frame before (3 sigma of
  // its 5 mrad floor), the sum since the reference keyframe is not from the third frame on.
  const auto never = [](int) { return false; };
  const auto sliding = [](int k) {
    return cameraTcw(baseAt(k) * planarPose(0, 0, -0.0175 * std::clamp(k - 19, 0, 10)));
  };
  const Drive with = drive(true, 30, never, sliding);
  int refused = 0;
  for (int k = 22; k < 30; ++k) {  // the third frame of the slide on: 3 deg off since the keyframe
    const TrackingResult& r = with.results[static_cast<std::size_t>(k)];
    refused += r.rejected ? 1 : 0;
    EXPECT_TRUE(r.coasting) << k;
    EXPECT_LT(with.errors[static_cast<std::size_t>(k)], 0.012) << k << ": the odometry's pose, not the view's";
  }
  EXPECT_GE(refused, 3) << "refused until the view is out of the search window";
  // Control: without odometry the view takes the pose with it, 10 deg off in the end.
  const Drive without = drive(false, 30, never, sliding);
  EXPECT_EQ(without.results[29].state, TrackingState::Ok);
  EXPECT_FALSE(without.results[29].rejected);
  EXPECT_GT(without.errors[29], 0.03);
}

TEST(TrackerOdometry, ARelocalisationToAPlaceTheDeadReckoningCannotHaveReachedIsRefused) {
  // After 50 frames of white wall the view is the first frame's again, 0.6 m and 30 deg behind
  // where the wheels took the base: a place that looks the same, the aisle before.
  const auto blank = [](int k) { return k >= 10 && k < 60; };
  const auto aliased = [](int k) { return cameraTcw(baseAt(k >= 60 ? 0 : k)); };
  // The bridge is off: it would take the view as a part not mapped yet, on the dead reckoning,
  // which is right in a real aisle but here would hide the refusal behind it.
  const Drive with = drive(true, 66, blank, aliased, {.placeRecognition = true, .bridge = false});
  for (int k = 60; k < 66; ++k) {
    EXPECT_EQ(with.results[static_cast<std::size_t>(k)].state, TrackingState::Lost) << k;
    EXPECT_LT(with.errors[static_cast<std::size_t>(k)], 0.002) << k << ": the dead reckoning, not the place";
  }
  EXPECT_EQ(with.place.relocalisations, 0);
  EXPECT_GT(with.place.refusedByOdometry, 0) << with.place.relocalisationAttempts << " attempts";
  // Control: without odometry the LOST pose is the last tracked one, 10 cm from the place, and
  // the place is taken.
  const Drive without = drive(false, 66, blank, aliased, {.placeRecognition = true});
  EXPECT_TRUE(without.results[60].relocalised);
  EXPECT_EQ(without.place.relocalisations, 1);
  EXPECT_EQ(without.place.refusedByOdometry, 0);
}

TEST(TrackerOdometry, AnUnmappedViewReachedThroughABlankOneIsBridgedOnTheDeadReckoning) {
  // 20 frames of white wall, then a part of the scene the map has never seen (other points): after
  // 10 frames coasting the first view with depth becomes a keyframe on the odometry's pose, and
  // tracking goes on from its points.
  const auto blank = [](int k) { return k >= 10 && k < 30; };
  const auto truth = [](int k) { return cameraTcw(baseAt(k)); };
  const Drive with = drive(true, 45, blank, truth, {.unmappedFrom = 30});
  for (int k = 10; k < 30; ++k)
    EXPECT_FALSE(with.results[static_cast<std::size_t>(k)].bridged) << k << ": no depth, no bridge";
  const TrackingResult& bridged = with.results[30];
  EXPECT_TRUE(bridged.bridged);
  EXPECT_TRUE(bridged.keyframe);
  EXPECT_EQ(bridged.state, TrackingState::Ok);
  EXPECT_LT(with.errors[30], 0.002) << "on the dead reckoning";
  for (int k = 31; k < 45; ++k) {
    const TrackingResult& r = with.results[static_cast<std::size_t>(k)];
    EXPECT_EQ(r.state, TrackingState::Ok) << k;
    EXPECT_FALSE(r.coasting) << k << ": tracked on the bridge's points";
    EXPECT_FALSE(r.bridged) << k;
    EXPECT_GE(r.inliers, 30) << k;
    EXPECT_LT(with.errors[static_cast<std::size_t>(k)], 0.005) << k;
  }
  // Control: with the bridge off the unmapped view never tracks: LOST once coasting runs out.
  const Drive off = drive(true, 45, blank, truth, {.unmappedFrom = 30, .bridge = false});
  EXPECT_TRUE(off.results[35].coasting);
  for (int k = 40; k < 45; ++k) EXPECT_EQ(off.results[static_cast<std::size_t>(k)].state, TrackingState::Lost) << k;
}

TEST(TrackerOdometry, ABridgedKeyframeIsTiedToTheKeyframeBeforeItHeldFixedInItsLocalBa) {
  const Scene s, unmapped(12);
  TrackerOptions o;
  o.odometry = options();
  Tracker tracker(s.cam, kScales, kInvSigma2, o);
  TrackingResult last;
  for (int k = 0; k <= 30; ++k) {
    Frame f = (k >= 30 ? unmapped : s).frame(cameraTcw(baseAt(k)), k / 30.0, k >= 10 && k < 30);
    const SE3 Twb = baseAt(k);
    last = tracker.track(f, &Twb);
  }
  ASSERT_TRUE(last.bridged);
  const int bridge = tracker.map().keyframes() - 1;
  MappingWork w;
  tracker.prepareMapping(w);
  ASSERT_EQ(w.camKf[0], bridge);
  const auto term = std::find_if(w.odometry.begin(), w.odometry.end(), [](const PoseGraphEdge& e) { return e.j == 0; });
  ASSERT_NE(term, w.odometry.end()) << "the bridge shares no point with the map, only the odometry";
  const auto i = static_cast<std::size_t>(term->i);
  EXPECT_EQ(w.camKf[i], bridge - 1);
  EXPECT_TRUE(w.cams[i].fixed);
}

TEST(TrackerOdometry, KeyframesKeepTheirOdometryAndTheLocalBaWindowTiesConsecutiveOnes) {
  const Scene s;
  TrackerOptions o;
  o.odometry = options();
  Tracker tracker(s.cam, kScales, kInvSigma2, o);
  for (int k = 0; k < 25; ++k) {
    Frame f = s.frame(cameraTcw(baseAt(k)), k / 30.0);
    const SE3 Twb = baseAt(k);
    (void)tracker.track(f, &Twb);
  }
  const Map& map = tracker.map();
  ASSERT_GE(map.keyframes(), 3);
  for (int k = 0; k < map.keyframes(); ++k) EXPECT_TRUE(map.keyframe(k).hasOdometry) << k;
  MappingWork w;
  tracker.prepareMapping(w);
  ASSERT_FALSE(w.odometry.empty());
  EXPECT_EQ(w.report.odometryTerms, static_cast<int>(w.odometry.size()));
  for (const PoseGraphEdge& e : w.odometry) {
    const int ki = w.camKf[static_cast<std::size_t>(e.i)], kj = w.camKf[static_cast<std::size_t>(e.j)];
    EXPECT_EQ(kj, ki + 1) << "consecutive keyframes";
    // The measured motion is the true one between them (the odometry here is exact).
    const SE3 truth = map.keyframe(ki).Tcw * map.keyframe(kj).Tcw.inverse();
    EXPECT_LT((e.Tij.inverse() * truth).translation().norm(), 1e-3);
  }
}

}  // namespace
}  // namespace explorb::slam
