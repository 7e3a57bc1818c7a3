#pragma once
// Tracking (SPEC section 3, issue 6): each frame's camera pose against the map. The pose is
// predicted by the wheel odometry when the frame carries it (optim/OdometryPrior.hpp: the
// prediction is also a prior in the pose optimisation and gates its result), else by a
// constant-velocity motion model; map points of the local map (the reference
// keyframe and its most covisible keyframes) are projected and matched by descriptor within a
// window, and motion-only bundle adjustment refines the pose (twice: after the first search and
// after a tighter one with the refined pose). Keyframes follow ORB-SLAM2's RGB-D decision; a new
// keyframe adds map points for its untracked close keypoints; its far ones are triangulated by
// local mapping. A pose that would be a physically impossible step from the last one is rejected
// (it is a wrong solution in a low-texture view, not motion). With odometry, a frame that does
// not track visually keeps the odometry's prediction for up to coastFrames frames (ORB-SLAM3's
// "recently lost", reported as coasting); after that the state is LOST, the frame's pose is still
// the odometry's dead reckoning from the last tracked pose, and every frame is tried from there
// and by relocalisation. Without odometry, LOST frames are tried from the last good pose.
// A view that does not track for a while but has plenty of close depth, with the dead reckoning
// since the last tracked frame still short (OdometryOptions' bridge), is a part of the building the
// map has not seen (reached through a sector without texture or depth: an open floor, a blank
// wall): it becomes a keyframe on the dead reckoning, whose points carry the map on, tied to the
// keyframe before by the odometry in the local BA (RTAB-Map's mapping on wheel odometry where the
// visual odometry fails; ORB-SLAM3 starts a new map there instead).
//
// The tracker owns the map. After a keyframe, its owner takes the keyframe's mapping work
// (prepareMapping), has it run wherever local mapping runs (mapping/LocalMapping.hpp: on the same
// thread offline, on the local-mapping task on the robot) and hands it back (applyMapping); while
// a keyframe's work is out, no new keyframe is made (ORB-SLAM2's "local mapping idle" condition).
//
// When the work comes back, recent points that tracking rarely finds and redundant keyframes are
// culled (mapping/Culling.hpp), and (with a vocabulary) the keyframe is checked for a loop
// (loop/LoopDetector.hpp). A loop's work leaves and comes back the same way (prepareLoop,
// loop/LoopClosing.hpp; once verified, prepareLoopCorrection and out again; then applyLoop),
// then a global BA's (prepareGlobalBa, loop/GlobalBa.hpp, applyGlobalBa); one is out at a time.
#include <vector>

#include "firmware_app/slam/loop/GlobalBa.hpp"
#include "firmware_app/slam/loop/LoopClosing.hpp"
#include "firmware_app/slam/loop/LoopDetector.hpp"
#include "firmware_app/slam/map/Map.hpp"
#include "firmware_app/slam/mapping/Culling.hpp"
#include "firmware_app/slam/mapping/LocalMapping.hpp"
#include "firmware_app/slam/optim/PoseOptimizer.hpp"
#include "firmware_app/slam/optim/OdometryPrior.hpp"

namespace explorb::slam {

enum class TrackingState { NotInitialized, Ok, Lost };
[[nodiscard]] const char* toString(TrackingState s) noexcept;

struct TrackerOptions {
  int initialPoints{300};                   // keypoints with depth needed to start the map
  std::size_t localKeyframes{20};           // covisible keyframes of the reference keyframe in the local map
  double searchRadius{7};                   // px at octave 0, motion-model search (ORB-SLAM2's RGB-D value;
                                            // doubled when few matches)
  double refineRadius{5};                   // px at octave 0, local-map search after the first optimisation
  int maxDistance{100};                     // Hamming, ORB-SLAM2's TH_HIGH
  double ratio{0.9};                        // best / second best within the window
  int minInliers{30};                       // after the local-map optimisation
  double closeDepth{3.0};                   // m: "close" points (ORB-SLAM2's ThDepth x baseline)
  double maxStepRotation{0.17};             // rad per frame: a solution that turns the camera further is
  double maxStepTranslation{0.15};          // wrong (10 deg, 4.5 m/s at 30 Hz), and so is one moving further
  int maxFramesBetweenKeyframes{10};        // ORB-SLAM2 waits fps (30) frames; a keyframe every third
                                            // of a second measured better on 7-Scenes
  std::size_t relocalisationCandidates{5};  // keyframes tried per LOST frame, best words first
  int relocalisationInliers{50};            // after the local map (ORB-SLAM2's value)
  double recoveryRadius{2.0};               // m: SPEC section 5's recovery keyframes
  OdometryOptions odometry;
  LocalMappingOptions mapping;
  CullingOptions culling;
  LoopDetectorOptions loopDetection;
};

struct TrackingResult {
  TrackingState state{TrackingState::NotInitialized};
  int matches{0}, inliers{0};
  bool keyframe{false};
  bool keyframeWaiting{false};  // a keyframe is due but the last one's mapping work is still out
  bool relocalised{false};      // LOST before this frame, found again by place recognition
  bool coasting{false};         // OK on the odometry's prediction alone: the view did not track
  bool rejected{false};         // a visual solution was refused: an impossible step or outside the odometry's gate
  bool bridged{false};          // a keyframe on the dead reckoning: the view did not track but had close depth
};

struct PlaceCounters {
  int loopQueries{0}, loopCandidates{0},  // keyframes looked up, those with a consistent candidate
      loopsClosed{0}, loopsRejected{0}, globalBas{0}, staleWork{0};
  int relocalisationAttempts{0}, relocalisations{0};
  int refusedByOdometry{0};   // relocalisations and loops the images verified and the odometry's gate refused
  double lastDetectionMs{0};  // loop detection of the last mapped keyframe
};

class Tracker {
 public:
  // Without a vocabulary there is no place recognition: no relocalisation, no loops. The
  // vocabulary must outlive the tracker.
  Tracker(const RgbdCamera& cam, std::vector<float> scales, std::vector<float> invSigma2, const TrackerOptions& o = {},
          const Vocabulary* vocabulary = nullptr);

  // Tracks `f`: f.Tcw is its pose when tracked; LOST, the odometry's dead reckoning, or without
  // odometry the last tracked pose. `Twb`:
  // base_link in the odometry frame at f's stamp (planarPose), null when there is none. With
  // result.keyframe, the keyframe's mapping work is due.
  TrackingResult track(Frame& f, const SE3* Twb = nullptr);
  // The newest keyframe's mapping work, into `w` (its buffers are reused); the tracker then waits
  // for it: no keyframe until applyMapping.
  void prepareMapping(MappingWork& w);
  void applyMapping(const MappingWork& w);
  [[nodiscard]] bool mappingOut() const noexcept { return mappingOut_; }
  [[nodiscard]] const LocalMappingReport& lastMapping() const noexcept { return lastMapping_; }

  // Loops: a consistent candidate for the last mapped keyframe, and no loop work out.
  [[nodiscard]] bool loopDue() const noexcept { return !loopCandidates_.empty() && !loopOut_; }
  void prepareLoop(LoopWork& w, const LoopClosingOptions& o = {});  // the first part of the copy (verification)
  // A verified loop's second part (the essential graph, O(map)); false when its keyframe was culled
  // meanwhile (then the loop is over, refused).
  bool prepareLoopCorrection(LoopWork& w, const LoopClosingOptions& o = {});
  // Whether a loop was merged; then a global BA is due.
  bool applyLoop(const LoopWork& w);
  // After a closed loop: the global BA (loop/GlobalBa.hpp), merged once when all its slices are done.
  [[nodiscard]] bool globalBaDue() const noexcept { return globalBaDue_; }
  void prepareGlobalBa(GlobalBaWork& w);                   // the copy here, now
  void globalBaTaken() noexcept { globalBaDue_ = false; }  // the caller copies the map itself (a snapshot)
  bool applyGlobalBa(const GlobalBaWork& w);
  [[nodiscard]] bool loopOut() const noexcept { return loopOut_; }
  [[nodiscard]] const PlaceCounters& placeCounters() const noexcept { return place_; }
  [[nodiscard]] int referenceKeyframe() const noexcept { return referenceKf_; }
  // While LOST: the keyframe to drive to (SPEC section 5's recovery), chosen when tracking was
  // lost: within recoveryRadius of the last tracked camera, the one seeing the most map points;
  // -1 when there is none, or when the last frame had no odometry (no dead reckoning to drive on).
  [[nodiscard]] int recoveryKeyframe() const noexcept {
    return state_ == TrackingState::Lost && framePrior_ != nullptr ? recoveryKf_ : -1;
  }

  [[nodiscard]] const Map& map() const noexcept { return map_; }
  [[nodiscard]] TrackingState state() const noexcept { return state_; }
  [[nodiscard]] const std::vector<float>& scales() const noexcept { return scales_; }
  [[nodiscard]] const std::vector<float>& invSigma2() const noexcept { return invSigma2_; }

 private:
  void initialize(Frame& f);
  void collectLocalPoints();
  // Matches local points into f within `radius` px (octave 0); `countVisible`: the final search of
  // the frame, which counts the points that project into it (for culling).
  int searchByProjection(const Frame& f, double radius, bool countVisible = false);
  // Motion-only BA of the matches (with the frame's odometry prior when `prior`); the inliers.
  int optimize(Frame& f, const PosePrior* prior);
  // Search and optimisation from a predicted pose; the inliers (matches: the search's count).
  int trackFrom(Frame& f, const SE3& predicted, double radius, int& matches);
  // Whether f.Tcw is a physically possible step from the last tracked pose and (with `prior`)
  // within the odometry's gate, from the last tracked pose and from the reference keyframe: the
  // first alone lets a view that slides a little every frame (a shelf of alike books) walk away
  // from the wheels, frame after frame, each step inside the gate.
  [[nodiscard]] bool plausible(const Frame& f, const PosePrior* prior) const;
  // The odometry since the last tracked frame, summed; the frame's prior when there is odometry.
  void takeOdometry(const SE3* Twb);
  void anchorOdometry();
  bool needKeyframe(const Frame& f, int inliers) const;
  // Whether f, which did not track, is to be a keyframe on the dead reckoning (f.Tcw).
  [[nodiscard]] bool bridgeable(const Frame& f) const;
  void insertKeyframe(const Frame& f);
  // Place recognition for a LOST frame (tracking/Relocalisation.cpp); the inliers, 0 = not found.
  int relocalise(Frame& f);
  [[nodiscard]] int nearbyKeyframeWithMostPoints() const;

  RgbdCamera cam_;
  std::vector<float> scales_, invSigma2_;
  TrackerOptions o_;
  Map map_;
  TrackingState state_{TrackingState::NotInitialized};
  SE3 lastTcw_{SE3::Identity()}, velocity_{SE3::Identity()};
  int referenceKf_{-1}, lastKfFrame_{0}, frameIndex_{0}, lastTrackedFrame_{0};
  bool mappingOut_{false};
  // The odometry: at the last tracked frame (the anchor) and the newest frame that had it (haveTwb_:
  // this frame); driven and turned since the anchor.
  SE3 anchorTwb_{SE3::Identity()}, Twb_{SE3::Identity()};
  bool haveAnchor_{false}, odometrySeen_{false}, haveTwb_{false};
  double driven_{0}, turned_{0};
  double drivenTotal_{0}, turnedTotal_{0};  // since tracking started (kept on the keyframes)
  int coasted_{0};                          // frames in a row on the prediction alone
  int recoveryKf_{-1};
  bool rejected_{false};  // this frame's
  PosePrior prior_;
  const PosePrior* framePrior_{nullptr};  // &prior_ when this frame has one
  LocalMappingReport lastMapping_;
  std::vector<int> localPoints_;
  std::vector<int> matched_, keepMatched_;  // map point per keypoint of the current frame, -1 = none
  std::vector<int> matchDistance_;
  std::vector<PoseMatch> poseMatches_;
  std::vector<int> poseMatchKeypoint_;
  std::vector<int> candidates_, localKeyframes_;
  std::vector<int> recentPoints_;  // created in the last few keyframes, on probation (culling)
  int searchStamp_{0};             // collectLocalPoints' de-duplication mark

  const Vocabulary* vocabulary_;
  KeyFrameDatabase database_;
  LoopDetector detector_;
  std::vector<int> loopCandidates_;
  int loopKeyframe_{-1};
  bool loopOut_{false}, globalBaDue_{false};
  PlaceCounters place_;
  BowVector frameBow_;
  FeatureVector frameWords_;
  std::vector<int> pointOfKp_, keyframePoints_;
};

}  // namespace explorb::slam
