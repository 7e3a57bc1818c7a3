#pragma once
// Loop detection by appearance (issue 7; ORB-SLAM2's DetectLoop, Galvez-Lopez & Tardos's
// temporal consistency). For a new keyframe K:
//   1. the lowest word score between K and the keyframes it shares points with is the bar: a
//      place as similar as K's own neighbourhood;
//   2. candidates: indexed keyframes not connected to K by covisibility (and not culled) that share
//      more than 80 % of the best candidate's common words and score at least the bar;
//   3. each candidate's covisibility group (it and its 10 best covisible keyframes) accumulates the
//      scores of its members among the candidates; groups scoring at least 75 % of the best one
//      keep their best member;
//   4. a candidate is kept only when its group (it and its covisible keyframes) shares a keyframe
//      with a group kept for the previous keyframe, `consistency` keyframes in a row.
// Nothing here looks at poses: a loop is found however far the map has drifted.
#include <cstdint>
#include <vector>

#include "firmware_app/slam/map/Map.hpp"
#include "firmware_app/slam/place/KeyFrameDatabase.hpp"

namespace explorb::slam {

struct LoopDetectorOptions {
  int keyframesAfterLoop{10};  // no detection within this many keyframes of the last loop (or the start)
  int consistency{3};          // consecutive keyframes whose candidate groups must overlap
  double commonWords{0.8};     // of the best candidate's common words
  double groupScore{0.75};     // of the best group's accumulated score
  std::size_t groupSize{10};   // covisible keyframes in a candidate's group
};

struct LoopDetection {
  std::vector<int> candidates;  // consistent candidates, best score first
  bool checked{false};          // the keyframe was looked up (not within keyframesAfterLoop of the last loop)
  int queried{0};               // candidates before the consistency test (diagnostics)
  double minScore{0};
};

class LoopDetector {
 public:
  explicit LoopDetector(const LoopDetectorOptions& o = {}) : o_(o) {}
  // Keyframe `kf` (already indexed in `db` or not: it never matches itself).
  LoopDetection detect(const Map& map, const KeyFrameDatabase& db, int kf);
  // A loop was closed at `kf`: detection pauses and the consistency history starts again.
  void closed(int kf);

 private:
  struct Group {
    std::vector<int> keyframes;  // sorted
    int consistency{0};
  };
  LoopDetectorOptions o_;
  std::vector<Group> groups_;
  int lastLoop_{0};
  std::vector<KeyFrameDatabase::Candidate> found_;
};

// The same candidate search for relocalisation (ORB-SLAM2's DetectRelocalizationCandidates): any
// indexed keyframe, best groups first, no consistency over time.
std::vector<int> relocalisationCandidates(const Map& map, const KeyFrameDatabase& db, const BowVector& bow,
                                          const LoopDetectorOptions& o = {});

}  // namespace explorb::slam
