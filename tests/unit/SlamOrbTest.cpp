// ORB extractor of the SLAM front end (issue 6), on real Kinect frames (Microsoft 7-Scenes, under
// shared/data/rgbd/7scenes-50; skipped, naming the path, without them) and on synthetic images:
// count, spread, the per-level geometric series, frame-to-frame matching, orientation under a 30 degree
// rotation, the FAST 20 -> 7 fallback on low texture, determinism, input checks, allocations per frame
// after warm-up, agreement with OpenCV's ORB descriptor, and a comparison with cv::ORB's own detector.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware_app/slam/features/OrbExtractor.hpp"
#include "tests/support/AllocCounter.hpp"

namespace explorb::slam {
namespace {

std::string framesDir() {
  const char* env = std::getenv("EXPLORB_DATA_DIR");
  const std::string data =
      env != nullptr && *env != '\0' ? std::string(env) : std::string(EXPLORB_SOURCE_DIR) + "/../shared/data";
  return data + "/rgbd/7scenes-50/rgb";
}

// The 7-Scenes frames in time order (file names are timestamps), empty when missing.
const std::vector<cv::Mat>& frames() {
  static const std::vector<cv::Mat> loaded = [] {
    std::vector<cv::Mat> out;
    if (!std::filesystem::is_directory(framesDir())) return out;
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(framesDir()))
      if (e.path().extension() == ".png") files.push_back(e.path());
    std::sort(files.begin(), files.end(),
              [](const auto& a, const auto& b) { return std::stod(a.stem().string()) < std::stod(b.stem().string()); });
    for (const auto& f : files) out.push_back(cv::imread(f.string(), cv::IMREAD_GRAYSCALE));
    return out;
  }();
  return loaded;
}

#define REQUIRE_FRAMES(n) \
  if (frames().size() < (n)) GTEST_SKIP() << "needs " << (n) << " 7-Scenes frames under " << framesDir()

struct Features {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

Features extract(OrbExtractor& orb, const cv::Mat& gray) {
  Features f;
  orb.extract(gray, f.keypoints, f.descriptors);
  return f;
}

// Fraction of the cell x cell squares of a w x h image holding at least one keypoint.
double spread(const std::vector<cv::KeyPoint>& kps, int w, int h, int cell) {
  const int cols = (w + cell - 1) / cell;
  const int rows = (h + cell - 1) / cell;
  std::vector<int> hit(static_cast<std::size_t>(cols * rows), 0);
  for (const auto& k : kps)
    hit[static_cast<std::size_t>(std::min(rows - 1, static_cast<int>(k.pt.y) / cell) * cols +
                                 std::min(cols - 1, static_cast<int>(k.pt.x) / cell))] = 1;
  return static_cast<double>(std::count(hit.begin(), hit.end(), 1)) / static_cast<double>(hit.size());
}

// Mutual nearest neighbours in Hamming distance below maxDistance.
std::vector<cv::DMatch> mutualMatches(const cv::Mat& a, const cv::Mat& b, float maxDistance) {
  std::vector<cv::DMatch> matches;
  cv::BFMatcher(cv::NORM_HAMMING, true).match(a, b, matches);
  std::erase_if(matches, [&](const cv::DMatch& m) { return m.distance >= maxDistance; });
  return matches;
}

// A textured synthetic scene: random rectangles and ellipses of random grey levels.
cv::Mat syntheticScene() {
  cv::Mat img(480, 640, CV_8UC1, cv::Scalar(128));
  cv::RNG rng(12345);
  for (int i = 0; i < 400; ++i) {
    const cv::Point c(rng.uniform(0, 640), rng.uniform(0, 480));
    const cv::Scalar grey(rng.uniform(0, 256));
    if (i % 2 == 0)
      cv::rectangle(img, cv::Rect(c.x, c.y, rng.uniform(5, 40), rng.uniform(5, 40)), grey, cv::FILLED);
    else
      cv::ellipse(img, c, cv::Size(rng.uniform(3, 25), rng.uniform(3, 25)), rng.uniform(0, 180), 0, 360, grey,
                  cv::FILLED);
  }
  cv::GaussianBlur(img, img, cv::Size(3, 3), 0.8);
  return img;
}

TEST(SlamOrb, ScalesAndInformationWeightsPerOctave) {
  OrbExtractor orb(OrbOptions{}, 640, 480);
  ASSERT_EQ(orb.scales().size(), 8U);
  ASSERT_EQ(orb.invSigma2().size(), 8U);
  for (int l = 0; l < 8; ++l) {
    const double s = std::pow(1.2, l);
    EXPECT_NEAR(orb.scales()[static_cast<std::size_t>(l)], s, 1e-4 * s);
    EXPECT_NEAR(orb.invSigma2()[static_cast<std::size_t>(l)], 1.0 / (s * s), 1e-5);
  }
  // ORB-SLAM2's nDesiredFeaturesPerScale: N (1 - 1/s) / (1 - (1/s)^levels), times 1/s per level.
  const double first = 1000.0 * (1.0 - 1.0 / 1.2) / (1.0 - std::pow(1.0 / 1.2, 8));
  int sum = 0;
  for (int l = 0; l < 8; ++l) {
    const int n = orb.featuresPerLevel()[static_cast<std::size_t>(l)];
    if (l < 7) {
      EXPECT_EQ(n, static_cast<int>(std::lround(first * std::pow(1.0 / 1.2, l)))) << "level " << l;
    }
    sum += n;
  }
  EXPECT_EQ(sum, 1000);
  EXPECT_EQ(orb.featuresPerLevel()[0], 217);
  std::ostringstream printed;
  orb.options().print(printed);
  EXPECT_NE(printed.str().find("features 1000"), std::string::npos) << printed.str();
}

TEST(SlamOrb, RealFrameHasAbout1000KeypointsWith32ByteDescriptors) {
  REQUIRE_FRAMES(1U);
  OrbExtractor orb(OrbOptions{}, 640, 480);
  const Features f = extract(orb, frames()[0]);
  std::printf("keypoints on 7-Scenes frame 0: %zu\n", f.keypoints.size());
  EXPECT_NEAR(static_cast<double>(f.keypoints.size()), 1000.0, 50.0);
  EXPECT_EQ(f.descriptors.rows, static_cast<int>(f.keypoints.size()));
  EXPECT_EQ(f.descriptors.cols, 32);
  EXPECT_EQ(f.descriptors.type(), CV_8UC1);
  for (const auto& k : f.keypoints) {
    ASSERT_GE(k.octave, 0);
    ASSERT_LT(k.octave, 8);
    const float s = orb.scales()[static_cast<std::size_t>(k.octave)];
    EXPECT_FLOAT_EQ(k.size, 31.0F * s);
    // edgeThreshold 19 at the keypoint's own level, in level-0 pixels.
    EXPECT_GE(k.pt.x, 19.0F * s - 0.5F);
    EXPECT_GE(k.pt.y, 19.0F * s - 0.5F);
    EXPECT_LT(k.pt.x, 640.0F - 19.0F * s + 0.5F);
    EXPECT_LT(k.pt.y, 480.0F - 19.0F * s + 0.5F);
    EXPECT_GE(k.angle, 0.0F);
    EXPECT_LT(k.angle, 360.0F);
    EXPECT_GT(k.response, 0.0F);
  }
}

TEST(SlamOrb, KeypointsCoverEveryTexturedCellOfA4x4Grid) {
  REQUIRE_FRAMES(1U);
  OrbExtractor orb(OrbOptions{}, 640, 480);
  for (const std::size_t i : {std::size_t{0}, frames().size() / 2, frames().size() - 1}) {
    const cv::Mat& gray = frames()[i];
    const Features f = extract(orb, gray);
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        const cv::Rect cell(c * 160, r * 120, 160, 120);
        std::vector<cv::KeyPoint> corners;
        cv::FAST(gray(cell), corners, 20, true);
        const bool textured = corners.size() >= 20;
        const auto inCell = std::count_if(f.keypoints.begin(), f.keypoints.end(),
                                          [&](const cv::KeyPoint& k) { return cell.contains(cv::Point(k.pt)); });
        if (textured) {
          EXPECT_GE(inCell, 10) << "frame " << i << " cell (" << r << ", " << c << ") has " << corners.size()
                                << " FAST corners";
        }
        // Not clustered: no 1/16 of the image holds more than a quarter of the keypoints.
        EXPECT_LE(static_cast<double>(inCell), 0.25 * static_cast<double>(f.keypoints.size()));
      }
    }
  }
}

TEST(SlamOrb, PerLevelCountsFollowTheGeometricSeries) {
  REQUIRE_FRAMES(1U);
  OrbExtractor orb(OrbOptions{}, 640, 480);
  const Features f = extract(orb, frames()[0]);
  std::vector<int> perLevel(8, 0);
  for (const auto& k : f.keypoints) perLevel[static_cast<std::size_t>(k.octave)]++;
  for (int l = 0; l < 8; ++l) {
    const int want = orb.featuresPerLevel()[static_cast<std::size_t>(l)];
    std::printf("level %d: %d keypoints (target %d)\n", l, perLevel[static_cast<std::size_t>(l)], want);
    EXPECT_NEAR(perLevel[static_cast<std::size_t>(l)], want, std::max(3.0, 0.1 * want)) << "level " << l;
  }
}

TEST(SlamOrb, ConsecutiveFramesMatchMostKeypoints) {
  REQUIRE_FRAMES(2U);
  OrbExtractor orb(OrbOptions{}, 640, 480);
  const Features a = extract(orb, frames()[0]);
  const Features b = extract(orb, frames()[1]);
  const auto matches = mutualMatches(a.descriptors, b.descriptors, 50.0F);
  const auto consistent = std::count_if(matches.begin(), matches.end(), [&](const cv::DMatch& m) {
    return cv::norm(a.keypoints[static_cast<std::size_t>(m.queryIdx)].pt -
                    b.keypoints[static_cast<std::size_t>(m.trainIdx)].pt) < 20.0;
  });
  const double rate = static_cast<double>(consistent) / static_cast<double>(a.keypoints.size());
  std::printf("frames 0 -> 1: %zu mutual matches < 50, %ld within 20 px: %.1f %% of %zu keypoints\n", matches.size(),
              static_cast<long>(consistent), 100.0 * rate, a.keypoints.size());
  EXPECT_GE(rate, 0.45) << "50.7 % when written";
}

TEST(SlamOrb, OrientationFollowsA30DegreeRotation) {
  const cv::Mat img = syntheticScene();
  const cv::Point2f centre(319.5F, 239.5F);
  const cv::Mat rot = cv::getRotationMatrix2D(centre, 30.0, 1.0);  // counter-clockwise on screen
  cv::Mat rotated;
  cv::warpAffine(img, rotated, rot, img.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT_101);
  OrbExtractor orb(OrbOptions{}, 640, 480);
  const Features a = extract(orb, img);
  const Features b = extract(orb, rotated);
  std::vector<double> errors;
  for (const cv::DMatch& m : mutualMatches(a.descriptors, b.descriptors, 64.0F)) {
    const cv::KeyPoint& ka = a.keypoints[static_cast<std::size_t>(m.queryIdx)];
    const cv::KeyPoint& kb = b.keypoints[static_cast<std::size_t>(m.trainIdx)];
    const double x = ka.pt.x;
    const double y = ka.pt.y;
    const cv::Point2d mapped(rot.at<double>(0, 0) * x + rot.at<double>(0, 1) * y + rot.at<double>(0, 2),
                             rot.at<double>(1, 0) * x + rot.at<double>(1, 1) * y + rot.at<double>(1, 2));
    const double tolerance = 3.0 * static_cast<double>(orb.scales()[static_cast<std::size_t>(ka.octave)]);
    if (cv::norm(mapped - cv::Point2d(kb.pt)) > tolerance) continue;
    // With y pointing down, an on-screen counter-clockwise turn of 30 degrees lowers cv::KeyPoint::angle by 30.
    double err = static_cast<double>(kb.angle - ka.angle) + 30.0;
    err = std::remainder(err, 360.0);
    errors.push_back(std::abs(err));
  }
  ASSERT_GE(errors.size(), 100U) << "too few geometrically consistent matches under rotation";
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2];
  const auto within10 = std::count_if(errors.begin(), errors.end(), [](double e) { return e < 10.0; });
  std::printf("rotation 30 deg: %zu consistent matches, median |angle error| %.2f deg, %.1f %% within 10 deg\n",
              errors.size(), median, 100.0 * static_cast<double>(within10) / static_cast<double>(errors.size()));
  EXPECT_LT(median, 3.0);
  EXPECT_GE(static_cast<double>(within10), 0.9 * static_cast<double>(errors.size()));
}

TEST(SlamOrb, LowTextureImageStillGetsKeypointsThanksToTheFallbackThreshold) {
  // A smooth gradient with faint shapes (12 grey levels of contrast): no FAST corner at 20, some at 7.
  cv::Mat img(480, 640, CV_8UC1);
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) img.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(60 + x / 6 + y / 12);
  cv::RNG rng(7);
  for (int i = 0; i < 12; ++i) {
    const cv::Rect r(rng.uniform(40, 560), rng.uniform(40, 400), rng.uniform(20, 60), rng.uniform(20, 60));
    img(r) += cv::Scalar(12);
  }
  OrbOptions withFallback;
  OrbOptions without;
  without.fastMinThreshold = without.fastThreshold;
  OrbExtractor a(withFallback, 640, 480);
  OrbExtractor b(without, 640, 480);
  const Features fa = extract(a, img);
  const Features fb = extract(b, img);
  std::printf("low texture: %zu keypoints with the fallback to 7, %zu without\n", fa.keypoints.size(),
              fb.keypoints.size());
  EXPECT_GE(fa.keypoints.size(), 20U);
  EXPECT_GT(fa.keypoints.size(), fb.keypoints.size());
  EXPECT_EQ(fa.descriptors.rows, static_cast<int>(fa.keypoints.size()));
}

// The extractor runs cv::FAST once per level at the fallback threshold and keeps, in cells with a
// strong corner, only the corners scoring >= fastThreshold. That relies on this OpenCV behaviour: the
// corners of FAST at 20 (with non-maximum suppression) are exactly those of FAST at 7 scoring >= 20.
TEST(SlamOrb, FastAt20IsFastAt7WithScoreAtLeast20) {
  const cv::Mat img = frames().empty() ? syntheticScene() : frames()[0];
  std::vector<cv::KeyPoint> at20, at7;
  cv::FAST(img, at20, 20, true);
  cv::FAST(img, at7, 7, true);
  std::erase_if(at7, [](const cv::KeyPoint& k) { return k.response < 20.0F; });
  ASSERT_GT(at20.size(), 100U);
  ASSERT_EQ(at7.size(), at20.size());
  for (std::size_t i = 0; i < at20.size(); ++i) EXPECT_EQ(at7[i].pt, at20[i].pt) << i;
}

TEST(SlamOrb, DeterministicAcrossRunsAndInstances) {
  const cv::Mat img = frames().empty() ? syntheticScene() : frames()[0];
  OrbExtractor orb(OrbOptions{}, 640, 480);
  OrbExtractor other(OrbOptions{}, 640, 480);
  const Features a = extract(orb, img);
  if (frames().size() > 1) (void)extract(orb, frames()[1]);  // a different frame in between
  const Features b = extract(orb, img);
  const Features c = extract(other, img);
  for (const Features* f : {&b, &c}) {
    ASSERT_EQ(f->keypoints.size(), a.keypoints.size());
    for (std::size_t i = 0; i < a.keypoints.size(); ++i) {
      EXPECT_EQ(f->keypoints[i].pt, a.keypoints[i].pt) << i;
      EXPECT_EQ(f->keypoints[i].angle, a.keypoints[i].angle) << i;
      EXPECT_EQ(f->keypoints[i].octave, a.keypoints[i].octave) << i;
      EXPECT_EQ(f->keypoints[i].response, a.keypoints[i].response) << i;
    }
    EXPECT_EQ(cv::norm(f->descriptors, a.descriptors, cv::NORM_HAMMING), 0.0);
  }
}

TEST(SlamOrb, WrongImageSizeOrTypeThrowsNamingTheExpectedOne) {
  OrbExtractor orb(OrbOptions{}, 640, 480);
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  for (const cv::Mat& bad :
       {cv::Mat(240, 320, CV_8UC1, cv::Scalar(0)), cv::Mat(480, 640, CV_8UC3, cv::Scalar(0)), cv::Mat()}) {
    try {
      orb.extract(bad, kps, desc);
      ADD_FAILURE() << "no exception for " << bad.cols << "x" << bad.rows;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("640x480 CV_8UC1"), std::string::npos) << e.what();
    }
  }
  OrbOptions bad;
  bad.edgeThreshold = 10;  // the descriptor reaches 18 px
  EXPECT_THROW(OrbExtractor(bad, 640, 480), std::invalid_argument);
  bad = OrbOptions{};
  bad.fastMinThreshold = 30;
  EXPECT_THROW(OrbExtractor(bad, 640, 480), std::invalid_argument);
  EXPECT_THROW(OrbExtractor(OrbOptions{}, 30, 30), std::invalid_argument);
}

// What a frame costs on the heap once the buffers are warm. Counted: C++ operator new on this thread.
// Not counted: cv::fastMalloc (posix_memalign) used by cv::Mat data and cv::AutoBuffer inside OpenCV,
// and anything OpenCV's worker threads do. The remaining operator-new allocations come from inside
// cv::resize / cv::GaussianBlur (filter engine objects, parallel_for_ jobs); the extractor's own
// buffers (pyramid, cell and candidate vectors, quadtree nodes, output vector and descriptor Mat) are
// all reused.
// Measured with OpenCV 4.6 (Debian 12): 139-146 per frame = cv::FAST ~7 per call x 8 levels, cv::GaussianBlur
// ~9 per call x 8 levels (it builds a filter engine each time), cv::resize ~4 per call x 7 levels.
// None is the extractor's own; the count varies a little from run to run with OpenCV's parallel_for_
// bookkeeping, so the bound has headroom.
constexpr std::uint64_t kAllocationBoundPerFrame = 200;

TEST(SlamOrb, AllocationsPerFrameAfterWarmUpAreBounded) {
  REQUIRE_FRAMES(8U);
  OrbExtractor orb(OrbOptions{}, 640, 480);
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  orb.extract(frames()[0], kps, desc);
  orb.extract(frames()[1], kps, desc);
  const std::uint8_t* descData = desc.data;
  constexpr int kFrames = 6;
  explorb::test::AllocationScope scope;
  for (int i = 2; i < 2 + kFrames; ++i) orb.extract(frames()[static_cast<std::size_t>(i)], kps, desc);
  const auto count = scope.count();
  std::printf("operator new calls after warm-up: %llu over %d frames (%.1f per frame)\n",
              static_cast<unsigned long long>(count), kFrames, static_cast<double>(count) / kFrames);
  EXPECT_EQ(desc.data, descData) << "the descriptor Mat was reallocated";
  EXPECT_LE(count, static_cast<std::uint64_t>(kFrames) * kAllocationBoundPerFrame);
}

// cv::ORB::compute with the keypoints we give it (OpenCV 4.6, nlevels 1, level 0 keypoints): it keeps
// every keypoint (ours lie >= edgeThreshold from the border, which is the border it filters by), keeps
// their position and our angle (it does not recompute orientation), and its descriptor equals ours
// (up to a bit or two, see below). We still compute descriptors ourselves: compute() rebuilds and blurs its own padded
// pyramid on every call (allocating), drops keypoints closer than edgeThreshold to the level-0 border (in level-0
// pixels, so coarse-level keypoints near the border would go) and regroups keypoints by octave.
TEST(SlamOrb, DescriptorsEqualOpenCvOrbComputeOnTheSameKeypoints) {
  const cv::Mat img = frames().empty() ? syntheticScene() : frames()[0];
  OrbExtractor orb(OrbOptions{}, 640, 480);
  const Features f = extract(orb, img);
  std::vector<cv::KeyPoint> level0;
  std::vector<int> rows;
  for (std::size_t i = 0; i < f.keypoints.size(); ++i)
    if (f.keypoints[i].octave == 0) {
      level0.push_back(f.keypoints[i]);
      rows.push_back(static_cast<int>(i));
    }
  ASSERT_GT(level0.size(), 100U);
  std::vector<cv::KeyPoint> given = level0;
  cv::Mat theirs;
  cv::ORB::create(1000, 1.2F, 1, 19, 0, 2, cv::ORB::FAST_SCORE, 31, 20)->compute(img, given, theirs);
  ASSERT_EQ(given.size(), level0.size()) << "cv::ORB::compute dropped keypoints";
  int equalRows = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < level0.size(); ++i) {
    EXPECT_EQ(given[i].pt, level0[i].pt);
    EXPECT_EQ(given[i].angle, level0[i].angle) << "cv::ORB::compute changed the orientation";
    const double d = cv::norm(theirs.row(static_cast<int>(i)), f.descriptors.row(rows[i]), cv::NORM_HAMMING);
    if (d == 0.0) ++equalRows;
    worst = std::max(worst, d);
  }
  std::printf("descriptors equal to cv::ORB::compute: %d of %zu, largest difference %.0f bits\n", equalRows,
              level0.size(), worst);
  // Not bit-exact: OpenCV blurs its padded pyramid in place through an ROI, a GaussianBlur code path
  // that rounds about 1 % of pixels differently (by 1 grey level) than blurring the level on its own;
  // a comparison between two nearly equal pixels can flip. Same pattern, same rotation: a few bits.
  EXPECT_GE(equalRows, static_cast<int>(0.75 * static_cast<double>(level0.size())));
  EXPECT_LE(worst, 4.0);
}

TEST(SlamOrb, SpreadAndTimeComparedWithOpenCvOrb) {
  REQUIRE_FRAMES(10U);
  OrbExtractor orb(OrbOptions{}, 640, 480);
  const cv::Ptr<cv::ORB> cvOrb = cv::ORB::create(1000, 1.2F, 8, 19, 0, 2, cv::ORB::HARRIS_SCORE, 31, 20);
  std::vector<cv::KeyPoint> ours, theirs;
  cv::Mat dOurs, dTheirs;
  orb.extract(frames()[0], ours, dOurs);
  cvOrb->detectAndCompute(frames()[0], cv::noArray(), theirs, dTheirs);
  double spreadOurs = 0, spreadTheirs = 0, msOurs = 0, msTheirs = 0;
  double countOurs = 0, countTheirs = 0;
  constexpr int kFrames = 10;
  using Clock = std::chrono::steady_clock;
  for (int i = 0; i < kFrames; ++i) {
    const cv::Mat& gray = frames()[static_cast<std::size_t>(i)];
    auto t0 = Clock::now();
    orb.extract(gray, ours, dOurs);
    auto t1 = Clock::now();
    cvOrb->detectAndCompute(gray, cv::noArray(), theirs, dTheirs);
    auto t2 = Clock::now();
    msOurs += std::chrono::duration<double, std::milli>(t1 - t0).count();
    msTheirs += std::chrono::duration<double, std::milli>(t2 - t1).count();
    spreadOurs += spread(ours, 640, 480, 30);
    spreadTheirs += spread(theirs, 640, 480, 30);
    countOurs += static_cast<double>(ours.size());
    countTheirs += static_cast<double>(theirs.size());
  }
  std::printf(
      "over %d frames: ours %.0f keypoints, %.1f %% of 30 px cells, %.2f ms/frame; cv::ORB %.0f keypoints, "
      "%.1f %% of cells, %.2f ms/frame (rough timing, shared machine)\n",
      kFrames, countOurs / kFrames, 100.0 * spreadOurs / kFrames, msOurs / kFrames, countTheirs / kFrames,
      100.0 * spreadTheirs / kFrames, msTheirs / kFrames);
  EXPECT_GT(spreadOurs, spreadTheirs);
}

}  // namespace
}  // namespace explorb::slam
