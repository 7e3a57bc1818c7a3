// ORB extraction; see OrbExtractor.hpp. The per-keypoint maths is in Rbrief.cpp, the spreading in
// Quadtree.cpp; this file holds the pyramid and the per-cell detection.
#include "firmware_app/slam/features/OrbExtractor.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "firmware_app/slam/features/Quadtree.hpp"
#include "firmware_app/slam/features/ScalePyramid.hpp"
#include "firmware_app/slam/features/Rbrief.hpp"

namespace explorb::slam {
namespace {

constexpr int kFastRadius = 3;  // the Bresenham circle of FAST-9/16: no corner within 3 px of an ROI border
// cv::FAST reserves room for this many corners in its output vector on every call; a vector that
// already has the capacity is not reallocated.
constexpr std::size_t kFastReserve = 10000;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("OrbExtractor: " + what);
}

void validate(const OrbOptions& o, int width, int height) {
  require(o.features > 0, "features must be > 0");
  require(o.scaleFactor > 1.0F && o.scaleFactor < 4.0F, "scaleFactor must be in (1, 4)");
  require(o.levels >= 1 && o.levels <= 32, "levels must be in [1, 32]");
  require(o.fastThreshold >= 1 && o.fastThreshold <= 254, "fastThreshold must be in [1, 254]");
  require(o.fastMinThreshold >= 1 && o.fastMinThreshold <= o.fastThreshold,
          "fastMinThreshold must be in [1, fastThreshold]");
  require(o.cellSize >= 8, "cellSize must be >= 8");
  require(o.edgeThreshold > kDescriptorRadius, "edgeThreshold must be > " + std::to_string(kDescriptorRadius));
  require(o.patchSize >= 3 && o.patchSize % 2 == 1 && o.patchSize / 2 < o.edgeThreshold,
          "patchSize must be odd, >= 3 and < 2 * edgeThreshold");
  require(width > 2 * o.edgeThreshold && height > 2 * o.edgeThreshold,
          "image " + std::to_string(width) + "x" + std::to_string(height) + " too small for edgeThreshold " +
              std::to_string(o.edgeThreshold));
}

// ORB-SLAM2's split of the features over the levels: a geometric series with ratio 1 / scaleFactor
// (each level gets as many as its area share suggests, scaled by 1 / s rather than 1 / s^2), rounded,
// the last level taking the remainder.
std::vector<int> geometricSplit(const OrbOptions& o) {
  std::vector<int> perLevel;
  perLevel.reserve(static_cast<std::size_t>(o.levels));
  const float factor = 1.0F / o.scaleFactor;
  float desired =
      static_cast<float>(o.features) * (1.0F - factor) / (1.0F - std::pow(factor, static_cast<float>(o.levels)));
  int sum = 0;
  for (int l = 0; l + 1 < o.levels; ++l) {
    perLevel.push_back(static_cast<int>(std::lround(desired)));
    sum += perLevel.back();
    desired *= factor;
  }
  perLevel.push_back(std::max(o.features - sum, 0));
  return perLevel;
}

// Detection cells over a level's detection area: as few as possible while none exceeds cellSize
// (the last row and column may be narrower).
struct CellGrid {
  cv::Rect area;
  int cols{0}, rows{0}, cellW{0}, cellH{0};
};

CellGrid makeGrid(cv::Size level, int edge, int cellSize) {
  CellGrid g;
  g.area = cv::Rect(edge, edge, std::max(level.width - 2 * edge, 0), std::max(level.height - 2 * edge, 0));
  if (g.area.width == 0 || g.area.height == 0) return g;
  g.cols = (g.area.width + cellSize - 1) / cellSize;
  g.rows = (g.area.height + cellSize - 1) / cellSize;
  g.cellW = (g.area.width + g.cols - 1) / g.cols;
  g.cellH = (g.area.height + g.rows - 1) / g.rows;
  return g;
}

// Most corners FAST with non-maximum suppression can return over the area: kept corners are never
// 8-neighbours, so a w x h area holds at most ceil(w/2) * ceil(h/2).
std::size_t maxCorners(const CellGrid& g) {
  return static_cast<std::size_t>((g.area.width + 1) / 2) * static_cast<std::size_t>((g.area.height + 1) / 2);
}

}  // namespace

void OrbOptions::print(std::ostream& os) const {
  os << "orb: features " << features << ", scale factor " << scaleFactor << ", levels " << levels << ", FAST "
     << fastThreshold << " (fallback " << fastMinThreshold << "), cells " << cellSize << " px, edge " << edgeThreshold
     << " px, patch " << patchSize << " px\n";
}

struct OrbExtractor::State {
  struct Level {
    cv::Mat image;     // the level, resized from the previous one
    cv::Mat smoothed;  // 7x7 Gaussian (sigma 2) of image: what the descriptor compares
    CellGrid grid;
    std::vector<cv::KeyPoint> keypoints;  // after spreading, level coordinates
  };

  OrbOptions options;
  cv::Size size;
  std::vector<float> scales, invSigma2;
  std::vector<int> perLevel;
  std::vector<Level> levels;
  std::vector<cv::KeyPoint> candidates;     // one level's corners before spreading
  std::vector<cv::KeyPoint> fastCorners;    // cv::FAST's output for one level
  std::vector<std::uint8_t> cellHasStrong;  // per cell: holds a corner at fastThreshold
  QuadtreeDistributor quadtree;
  CircularPatch patch;

  State(const OrbOptions& o, int width, int height, std::size_t candidateCapacity)
      : options(o),
        size(width, height),
        quadtree(candidateCapacity, static_cast<std::size_t>(o.features)),
        patch(o.patchSize / 2) {}

  void detect(Level& level);
};

// FAST per cell with a fallback threshold, done as one FAST pass per level: cv::FAST at the fallback
// threshold over the whole detection area, then, in every cell holding a corner with a score of at
// least fastThreshold, only those corners are kept. This is the same set as running FAST at
// fastThreshold per cell and again at fastMinThreshold where a cell had none: the FAST score is the
// largest threshold at which the point is still a corner, so "corner at 20" is "score >= 20", and
// non-maximum suppression only lets a neighbour with a higher score remove a corner, which is then a
// corner at 20 as well. One call per level instead of one or two per cell: cv::FAST costs about 7
// operator-new allocations per call in OpenCV 4.6 (10,000 per frame per cell, 56 per frame this way),
// and neighbours across cell borders now take part in the suppression.
void OrbExtractor::State::detect(Level& level) {
  candidates.clear();
  const CellGrid& g = level.grid;
  if (g.cols == 0 || g.rows == 0) return;
  // FAST finds nothing within kFastRadius of its ROI's border: grow the ROI by that much, so the
  // corners found are exactly those of the area (which lies edgeThreshold >= 19 px inside the level).
  const cv::Rect roi(g.area.x - kFastRadius, g.area.y - kFastRadius, g.area.width + 2 * kFastRadius,
                     g.area.height + 2 * kFastRadius);
  cv::FAST(level.image(roi), fastCorners, options.fastMinThreshold, true);

  const auto cellOf = [&](const cv::KeyPoint& k) {
    const int x = static_cast<int>(k.pt.x) + roi.x - g.area.x;
    const int y = static_cast<int>(k.pt.y) + roi.y - g.area.y;
    return std::min(y / g.cellH, g.rows - 1) * g.cols + std::min(x / g.cellW, g.cols - 1);
  };
  const auto strong = static_cast<float>(options.fastThreshold);
  cellHasStrong.assign(static_cast<std::size_t>(g.rows * g.cols), 0);
  for (const cv::KeyPoint& k : fastCorners)
    if (k.response >= strong) cellHasStrong[static_cast<std::size_t>(cellOf(k))] = 1;
  for (cv::KeyPoint& k : fastCorners) {
    if (k.response < strong && cellHasStrong[static_cast<std::size_t>(cellOf(k))] != 0) continue;
    k.pt.x += static_cast<float>(roi.x);
    k.pt.y += static_cast<float>(roi.y);
    candidates.push_back(k);
  }
}

OrbExtractor::OrbExtractor(const OrbOptions& options, int width, int height) {
  validate(options, width, height);
  std::vector<State::Level> levels(static_cast<std::size_t>(options.levels));
  ScalePyramid pyramid = scalePyramid(options);
  const std::vector<float>& scales = pyramid.scales;
  std::size_t candidateCapacity = 0;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const cv::Size s(static_cast<int>(std::lround(static_cast<float>(width) / scales[l])),
                     static_cast<int>(std::lround(static_cast<float>(height) / scales[l])));
    levels[l].image.create(s, CV_8UC1);
    levels[l].smoothed.create(s, CV_8UC1);
    levels[l].grid = makeGrid(s, options.edgeThreshold, options.cellSize);
    candidateCapacity = std::max(candidateCapacity, maxCorners(levels[l].grid));
  }
  state_ = std::make_unique<State>(options, width, height, candidateCapacity);
  state_->scales = std::move(pyramid.scales);
  state_->invSigma2 = std::move(pyramid.invSigma2);
  state_->perLevel = geometricSplit(options);
  for (std::size_t l = 0; l < levels.size(); ++l)
    levels[l].keypoints.reserve(static_cast<std::size_t>(state_->perLevel[l]) + 4);  // + the quadtree's overshoot
  state_->levels = std::move(levels);
  state_->candidates.reserve(candidateCapacity);
  state_->fastCorners.reserve(std::max(candidateCapacity, kFastReserve));
  state_->cellHasStrong.reserve(static_cast<std::size_t>(state_->levels[0].grid.rows * state_->levels[0].grid.cols));
}

OrbExtractor::~OrbExtractor() = default;
OrbExtractor::OrbExtractor(OrbExtractor&&) noexcept = default;
OrbExtractor& OrbExtractor::operator=(OrbExtractor&&) noexcept = default;

void OrbExtractor::extract(const cv::Mat& gray, std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors) {
  State& st = *state_;
  if (gray.type() != CV_8UC1 || gray.cols != st.size.width || gray.rows != st.size.height) {
    std::ostringstream msg;
    msg << "OrbExtractor::extract: expected a " << st.size.width << "x" << st.size.height << " CV_8UC1 image, got "
        << gray.cols << "x" << gray.rows << " of type " << cv::typeToString(gray.type());
    throw std::invalid_argument(msg.str());
  }

  // Pyramid: each level bilinearly resized from the previous one (into the preallocated Mats).
  gray.copyTo(st.levels[0].image);
  for (std::size_t l = 1; l < st.levels.size(); ++l)
    cv::resize(st.levels[l - 1].image, st.levels[l].image, st.levels[l].image.size(), 0, 0, cv::INTER_LINEAR);

  std::size_t total = 0;
  for (std::size_t l = 0; l < st.levels.size(); ++l) {
    State::Level& level = st.levels[l];
    st.detect(level);
    st.quadtree.distribute(st.candidates, cv::Rect2f(level.grid.area), st.perLevel[l], level.keypoints);
    for (cv::KeyPoint& k : level.keypoints) k.angle = st.patch.orientationDeg(level.image, cv::Point(k.pt));
    total += level.keypoints.size();
  }

  // Descriptors: one row per keypoint. reserve() + resize() keep the Mat's buffer across calls
  // (a Mat only reallocates when it grows beyond what it holds).
  const int rows = static_cast<int>(total);
  if (descriptors.cols != kDescriptorBytes || descriptors.type() != CV_8UC1 || !descriptors.isContinuous() ||
      descriptors.dims != 2) {
    descriptors.create(std::max(rows, 1), kDescriptorBytes, CV_8UC1);
  }
  descriptors.reserve(static_cast<std::size_t>(st.options.features));
  descriptors.resize(static_cast<std::size_t>(rows));

  keypoints.clear();
  keypoints.reserve(static_cast<std::size_t>(st.options.features));
  int row = 0;
  for (std::size_t l = 0; l < st.levels.size(); ++l) {
    State::Level& level = st.levels[l];
    if (level.keypoints.empty()) continue;
    cv::GaussianBlur(level.image, level.smoothed, cv::Size(7, 7), 2.0, 2.0, cv::BORDER_REFLECT_101);
    const float scale = st.scales[l];
    for (const cv::KeyPoint& k : level.keypoints) {
      computeRbrief(level.smoothed, cv::Point(k.pt), k.angle, descriptors.ptr<std::uint8_t>(row++));
      keypoints.emplace_back(k.pt * scale, static_cast<float>(st.options.patchSize) * scale, k.angle, k.response,
                             static_cast<int>(l));
    }
  }
}

const std::vector<float>& OrbExtractor::scales() const { return state_->scales; }
const std::vector<float>& OrbExtractor::invSigma2() const { return state_->invSigma2; }
const std::vector<int>& OrbExtractor::featuresPerLevel() const { return state_->perLevel; }
const OrbOptions& OrbExtractor::options() const { return state_->options; }

}  // namespace explorb::slam
