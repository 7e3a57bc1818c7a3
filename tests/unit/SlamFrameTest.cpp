// The frame's keypoint grid (FeatureGrid, CSR): near() returns the same indices in the same order
// as the former grid of one vector per cell (kept here as the reference) on random keypoints and
// queries, keypoints on and outside the image border land in the edge cells, an empty or never
// built grid finds nothing, copies search alike, and rebuilding within capacity allocates nothing.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "firmware_app/slam/frame/Frame.hpp"
#include "tests/support/AllocCounter.hpp"

namespace explorb::slam {
namespace {

// The grid as it was before CSR: a vector of keypoint indices per cell.
class ReferenceGrid {
 public:
  static constexpr int kCols = 64, kRows = 48;
  void build(const std::vector<cv::KeyPoint>& kps, int width, int height) {
    cellW_ = static_cast<double>(width) / kCols;
    cellH_ = static_cast<double>(height) / kRows;
    for (auto& c : cells_) c.clear();
    for (std::size_t i = 0; i < kps.size(); ++i) {
      const int cx = std::clamp(static_cast<int>(static_cast<double>(kps[i].pt.x) / cellW_), 0, kCols - 1);
      const int cy = std::clamp(static_cast<int>(static_cast<double>(kps[i].pt.y) / cellH_), 0, kRows - 1);
      cells_[static_cast<std::size_t>(cy * kCols + cx)].push_back(static_cast<int>(i));
    }
  }
  void near(const std::vector<cv::KeyPoint>& kps, double u, double v, double radius, int minLevel, int maxLevel,
            std::vector<int>& out) const {
    out.clear();
    const int x0 = std::max(0, static_cast<int>(std::floor((u - radius) / cellW_)));
    const int x1 = std::min(kCols - 1, static_cast<int>(std::floor((u + radius) / cellW_)));
    const int y0 = std::max(0, static_cast<int>(std::floor((v - radius) / cellH_)));
    const int y1 = std::min(kRows - 1, static_cast<int>(std::floor((v + radius) / cellH_)));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        for (int i : cells_[static_cast<std::size_t>(y * kCols + x)]) {
          const cv::KeyPoint& k = kps[static_cast<std::size_t>(i)];
          if ((minLevel >= 0 && k.octave < minLevel) || (maxLevel >= 0 && k.octave > maxLevel)) continue;
          const double du = static_cast<double>(k.pt.x) - u, dv = static_cast<double>(k.pt.y) - v;
          if (du * du + dv * dv <= radius * radius) out.push_back(i);
        }
      }
    }
  }

 private:
  double cellW_{1}, cellH_{1};
  std::array<std::vector<int>, kCols * kRows> cells_;
};

constexpr int kW = 640, kH = 480;

cv::KeyPoint keypoint(float x, float y, int octave) { return {x, y, 31.0F, -1.0F, 0.0F, octave}; }

std::vector<cv::KeyPoint> randomKeypoints(std::mt19937& rng, std::size_t n, int width = kW, int height = kH) {
  std::uniform_real_distribution<float> ux(0.0F, static_cast<float>(width)), uy(0.0F, static_cast<float>(height));
  std::uniform_int_distribution<int> octave(0, 7);
  std::vector<cv::KeyPoint> kps;
  kps.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float x = ux(rng), y = uy(rng);
    kps.push_back(keypoint(x, y, octave(rng)));
  }
  return kps;
}

// `queries` random queries (centres partly outside the image, radius 0-100 px, level bounds -1..7
// including min > max) give the same indices, in the same order, from both grids.
void expectSameAsReference(const FeatureGrid& grid, const ReferenceGrid& ref, const std::vector<cv::KeyPoint>& kps,
                           std::mt19937& rng, int queries, int width = kW, int height = kH) {
  std::uniform_real_distribution<double> uu(-60.0, width + 60.0), uv(-60.0, height + 60.0), ur(0.0, 100.0);
  std::uniform_int_distribution<int> level(-1, 7), coin(0, 9);
  std::vector<int> got, want;
  std::size_t found = 0;
  for (int q = 0; q < queries; ++q) {
    const double u = uu(rng), v = uv(rng);
    const double r = coin(rng) == 0 ? 0.0 : ur(rng);
    const int minLevel = level(rng), maxLevel = level(rng);
    grid.near(kps, u, v, r, minLevel, maxLevel, got);
    ref.near(kps, u, v, r, minLevel, maxLevel, want);
    ASSERT_EQ(got, want) << "query " << q << ": u " << u << " v " << v << " r " << r << " levels [" << minLevel << ", "
                         << maxLevel << "], " << kps.size() << " keypoints";
    found += got.size();
  }
  if (kps.size() >= 100) {
    EXPECT_GT(found, 0U) << "the queries never found anything: the comparison proves nothing";
  }
}

TEST(FeatureGrid, MatchesTheVectorPerCellGridOnRandomKeypoints) {
  std::mt19937 rng(7);
  FeatureGrid grid;  // one grid rebuilt with more and fewer keypoints: reused buffers must not leak old cells
  for (const std::size_t n : {1000U, 1U, 50U, 3000U, 200U, 1000U}) {
    const std::vector<cv::KeyPoint> kps = randomKeypoints(rng, n);
    ReferenceGrid ref;
    grid.build(kps, kW, kH);
    ref.build(kps, kW, kH);
    expectSameAsReference(grid, ref, kps, rng, 3000);
  }
}

TEST(FeatureGrid, MatchesTheReferenceOnClusteredKeypointsAndOtherImageSizes) {
  std::mt19937 rng(11);
  FeatureGrid grid;
  // Many keypoints per cell (ascending order within a cell matters), and sizes not divisible by the grid.
  for (const auto& [w, h] : {std::pair{640, 480}, std::pair{320, 240}, std::pair{1000, 37}, std::pair{50, 50}}) {
    std::vector<cv::KeyPoint> kps = randomKeypoints(rng, 1500, w, h);
    std::uniform_real_distribution<float> jitter(-4.0F, 4.0F);
    for (std::size_t i = 0; i < kps.size(); i += 3) kps[i].pt = kps[0].pt + cv::Point2f{jitter(rng), jitter(rng)};
    ReferenceGrid ref;
    grid.build(kps, w, h);
    ref.build(kps, w, h);
    expectSameAsReference(grid, ref, kps, rng, 2000, w, h);
  }
}

TEST(FeatureGrid, KeypointsOnAndOutsideTheBorderGoToTheEdgeCells) {
  const std::vector<cv::KeyPoint> kps = {
      keypoint(0.0F, 0.0F, 0),        // 0: corner
      keypoint(639.99F, 479.99F, 1),  // 1: last pixel
      keypoint(640.0F, 480.0F, 2),    // 2: on the far border (would be column 64, row 48)
      keypoint(-5.0F, -5.0F, 3),      // 3: outside, top left
      keypoint(700.0F, 100.0F, 4),    // 4: outside, right
      keypoint(100.0F, 1000.0F, 5),   // 5: outside, below
      keypoint(10.0F, 10.0F, 6),      // 6: exactly on a cell corner (cells are 10 x 10 px)
      keypoint(9.999F, 9.999F, 7),    // 7: just before it
  };
  FeatureGrid grid;
  ReferenceGrid ref;
  grid.build(kps, kW, kH);
  ref.build(kps, kW, kH);
  std::vector<int> out;

  // Top-left cell (0, 0) holds 0, 3 and 7 in ascending order; 6 is in cell (1, 1), after it row-major.
  grid.near(kps, 0.0, 0.0, 20.0, -1, -1, out);
  EXPECT_EQ(out, (std::vector<int>{0, 3, 7, 6}));
  // Keypoint 3 lies outside but is found from a window reaching the edge cell ...
  grid.near(kps, -1.0, -1.0, 6.0, 3, 3, out);
  EXPECT_EQ(out, (std::vector<int>{3}));
  // ... not from a window entirely outside the image, as before.
  grid.near(kps, -5.0, -5.0, 1.0, -1, -1, out);
  EXPECT_TRUE(out.empty());
  // Bottom-right cell: 1 and 2 (clamped from column 64 / row 48).
  grid.near(kps, 640.0, 480.0, 1.0, -1, -1, out);
  EXPECT_EQ(out, (std::vector<int>{1, 2}));
  // Right edge column holds 4; below-edge row holds 5.
  grid.near(kps, 700.0, 100.0, 70.0, 4, 4, out);
  EXPECT_EQ(out, (std::vector<int>{4}));
  grid.near(kps, 100.0, 1000.0, 530.0, -1, 5, out);
  EXPECT_EQ(out, (std::vector<int>{5}));
  // A zero radius finds a keypoint exactly at the centre.
  grid.near(kps, 10.0, 10.0, 0.0, -1, -1, out);
  EXPECT_EQ(out, (std::vector<int>{6}));

  std::mt19937 rng(5);
  expectSameAsReference(grid, ref, kps, rng, 3000);
}

TEST(FeatureGrid, EmptyAndNeverBuiltGridsFindNothing) {
  std::vector<int> out = {1, 2, 3};
  const std::vector<cv::KeyPoint> none;
  const FeatureGrid neverBuilt;
  neverBuilt.near(none, 320.0, 240.0, 1000.0, -1, -1, out);
  EXPECT_TRUE(out.empty());

  FeatureGrid grid;
  grid.build(none, kW, kH);
  out = {1, 2, 3};
  grid.near(none, 320.0, 240.0, 1000.0, -1, -1, out);
  EXPECT_TRUE(out.empty());

  // Emptied after having held keypoints.
  std::mt19937 rng(3);
  const std::vector<cv::KeyPoint> kps = randomKeypoints(rng, 500);
  grid.build(kps, kW, kH);
  grid.near(kps, 320.0, 240.0, 1000.0, -1, -1, out);
  EXPECT_EQ(out.size(), kps.size());
  grid.build(none, kW, kH);
  grid.near(none, 320.0, 240.0, 1000.0, -1, -1, out);
  EXPECT_TRUE(out.empty());
}

// A KeyFrame keeps a copy of its Frame, grid included.
TEST(FeatureGrid, ACopySearchesLikeTheOriginal) {
  std::mt19937 rng(9);
  const std::vector<cv::KeyPoint> kps = randomKeypoints(rng, 1000);
  FeatureGrid grid;
  grid.build(kps, kW, kH);
  ReferenceGrid ref;
  ref.build(kps, kW, kH);
  const FeatureGrid copy = grid;
  grid.build({}, kW, kH);  // the original moves on to another frame
  expectSameAsReference(copy, ref, kps, rng, 1000);
}

TEST(FeatureGrid, IsSmall) {
  // Two flat vectors and the cell size, not 64 x 48 vectors inline (73,744 bytes before CSR).
  EXPECT_LE(sizeof(FeatureGrid), 2 * sizeof(std::vector<int>) + 2 * sizeof(double));
}

// After a first build() with 1000 keypoints, rebuilding with up to 1000 allocates nothing; neither
// does near() into an output vector with room.
TEST(FeatureGrid, RebuildingWithinCapacityAllocatesNothing) {
  std::mt19937 rng(13);
  std::vector<std::vector<cv::KeyPoint>> frames;
  for (const std::size_t n : {1000U, 1000U, 999U, 500U, 0U, 1U, 1000U}) frames.push_back(randomKeypoints(rng, n));
  std::vector<int> out;
  out.reserve(1000);

  FeatureGrid grid;
  {
    const test::AllocationScope first;
    grid.build(frames[0], kW, kH);
    EXPECT_GT(first.count(), 0U) << "the counter does not see the first build's buffers";
  }
  for (std::size_t f = 1; f < frames.size(); ++f) {
    const test::AllocationScope scope;
    grid.build(frames[f], kW, kH);
    for (int q = 0; q < 200; ++q) grid.near(frames[f], 3.2 * q, 2.4 * q, 30.0, q % 3 - 1, q % 8, out);
    EXPECT_EQ(scope.count(), 0U) << "build() + near() with " << frames[f].size() << " keypoints after a first of 1000";
  }
}

}  // namespace
}  // namespace explorb::slam
