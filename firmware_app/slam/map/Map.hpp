#pragma once
// The sparse map: keyframes (pose, keypoints, the map point seen at each) and map points (world
// position, a descriptor, the keyframes that observe them), with covisibility weights (shared
// points) between keyframes. Elements are referred to by index, never by pointer, and owned here
// only; a keyframe's features never change after insertion and are shared read-only (the local-
// mapping task works on them without a copy). The map belongs to the tracking task: other tasks
// get copies of what they need (mapping/MappingWork) and send their results back; the version
// counter tells snapshot readers that something changed.
#include <opencv2/core.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "firmware_app/slam/frame/Frame.hpp"
#include "firmware_app/slam/place/Vocabulary.hpp"

namespace explorb::slam {

struct MapPoint {
  Vec3 Xw{0, 0, 0};
  cv::Mat descriptor;                             // 1 x 32
  std::vector<std::pair<int, int>> observations;  // (keyframe, keypoint)
  int octave{0};                                  // of the first observation: predicts the search scale
  Vec3 normal{0, 0, 1};                           // mean viewing direction (point minus camera centre)
  double minDistance{0}, maxDistance{0};          // m: where ORB's pyramid can still see it
  bool bad{false};
  int firstKeyframe{0};      // the keyframe it was created in
  int visible{1}, found{1};  // frames it projected into / was matched in (culling)
  int lastSearchFrame{-1};   // tracking's de-duplication mark
};

struct KeyFrame {
  int id{0};
  double stamp{0};
  SE3 Tcw{SE3::Identity()};
  std::shared_ptr<const Frame> features;  // keypoints, descriptors, depth, grid: immutable
  std::vector<int> points;                // map point per keypoint, -1 = none
  std::map<int, int> covisibility;        // other keyframe -> shared map points
  int parent{-1};                         // spanning tree: the keyframe it shared most points with when made
  std::vector<int> loops;                 // keyframes it closed a loop with (edges of the essential graph)
  BowVector bow;                          // its words (place recognition), empty without a vocabulary
  FeatureVector words;                    // its keypoints by vocabulary node (matching by words)
  bool bad{false};                        // culled as redundant: no observations, out of every graph
  // The wheel odometry when it was made (optim/OdometryPrior.hpp), when the frame had it: base_link
  // in the odometry frame, and the path length and rotation driven since tracking started.
  bool hasOdometry{false};
  SE3 Twb{SE3::Identity()};
  double driven{0}, turned{0};
};

class Map {
 public:
  // The pyramid the keypoints came from: the scale ranges of the map points follow from it.
  explicit Map(double scaleFactor = 1.2, int levels = 8) : scaleFactor_(scaleFactor), levels_(levels) {}
  // A keyframe from a tracked frame; `matched` gives the map point of each keypoint (-1 = none).
  int addKeyFrame(const Frame& f, const std::vector<int>& matched);
  int addPoint(const Vec3& Xw, int keyframe, int keypoint);
  void addObservation(int point, int keyframe, int keypoint);
  // Removes what `keyframe` saw of `point` (a rejected observation); a point seen by no keyframe
  // any more is marked bad.
  void eraseObservation(int point, int keyframe);
  // Recomputes the point's normal and scale range (after its position or observations changed).
  void updateNormalAndRange(int point);
  // The pyramid level at which a point `distance` m away is expected (ORB-SLAM2's PredictScale).
  [[nodiscard]] int predictLevel(const MapPoint& p, double distance) const;
  // A point judged wrong: every observation removed, marked bad.
  void erasePoint(int point);
  // Loop fusion: `from` and `to` are the same point seen twice; every keyframe that saw `from`
  // sees `to` instead (unless it sees `to` already), and `from` is erased.
  void replacePoint(int from, int to);
  void addLoopEdge(int a, int b);
  // A redundant keyframe: every observation removed, its children in the spanning tree handed to
  // its parent, marked bad. Never keyframe 0 (it holds the gauge).
  void eraseKeyFrame(int keyframe);

  [[nodiscard]] KeyFrame& keyframe(int id) { return keyframes_[static_cast<std::size_t>(id)]; }
  [[nodiscard]] const KeyFrame& keyframe(int id) const { return keyframes_[static_cast<std::size_t>(id)]; }
  [[nodiscard]] MapPoint& point(int id) { return points_[static_cast<std::size_t>(id)]; }
  [[nodiscard]] const MapPoint& point(int id) const { return points_[static_cast<std::size_t>(id)]; }
  [[nodiscard]] int keyframes() const noexcept { return static_cast<int>(keyframes_.size()); }
  [[nodiscard]] int points() const noexcept { return static_cast<int>(points_.size()); }  // ids, bad ones included
  [[nodiscard]] int livePoints() const noexcept { return livePoints_; }                   // not bad
  // Up to n keyframes sharing the most points with `kf`, best first, into `out` (no allocation
  // once `out` and this thread's scratch have grown to the map's covisibility).
  void covisible(int kf, std::size_t n, std::vector<int>& out) const;
  [[nodiscard]] std::vector<int> covisible(int kf, std::size_t n) const {
    std::vector<int> out;
    covisible(kf, n, out);
    return out;
  }
  [[nodiscard]] std::uint64_t version() const noexcept { return version_; }
  // Counts the map-wide corrections (a loop closed, a global BA merged): work prepared under an
  // older epoch (a local-mapping window) describes a map that has moved since and is not merged.
  [[nodiscard]] std::uint64_t epoch() const noexcept { return epoch_; }
  void newEpoch() noexcept {
    ++epoch_;
    ++version_;
  }
  // The spanning tree's children of `kf`.
  [[nodiscard]] std::vector<int> children(int kf) const;

 private:
  std::vector<KeyFrame> keyframes_;
  std::vector<MapPoint> points_;
  void markBad(MapPoint& p);

  std::uint64_t version_{0}, epoch_{0};
  int livePoints_{0};
  double scaleFactor_;
  int levels_;
};

}  // namespace explorb::slam
