#pragma once
// Loop closing (issue 7; SPEC section 3: one task per keyframe, budget 2 s), ORB-SLAM2's recipe
// with SE(3) instead of Sim(3) (depth makes the scale known):
//   verification: for each consistent candidate (LoopDetector), matching by words between the
//     candidate's map points and the keyframe K's keypoints; RANSAC on the 3-D-3-D pairs (K's
//     keypoint depths against the candidate's points) for K's pose in the candidate's frame; more
//     matches by projecting the candidate's neighbourhood (its points and its covisible
//     keyframes') with that pose; motion-only BA; accepted with enough inliers;
//   correction: K and its covisible keyframes move rigidly to the verified pose, then the
//     essential graph (spanning tree, strong covisibility, loop edges, and the new loop's edges
//     between K's neighbourhood and the candidate's) is optimised over SE(3) with the candidate
//     fixed, spreading the drift along the loop;
//   odometry (issue 9): where both keyframes carry the wheel odometry, a verified pose whose motion
//     from the candidate disagrees with the odometry's beyond its gate is refused: repeated
//     shelves and doors make places that look alike, the wheels know the robot did not jump;
//   fusion: the candidate's neighbourhood's points projected into K's neighbourhood at the
//     corrected poses; where a keypoint matches, its point and the loop's are one (ORB-SLAM2's
//     SearchAndFuse), so the global BA that follows sees the loop through shared points.
// As local mapping, it is message passing: the map's owner copies what the loop needs
// (prepareLoop), the loop task works on the copy (runLoop) and the owner merges the result
// (applyLoop: poses by map/MapCorrection, then K's duplicated points fused into the loop's).
// The copy comes in two parts: what verification needs is the candidates' neighbourhoods
// (prepareVerification); the essential graph and K's neighbourhood are O(map) and needed only
// when a candidate is verified (prepareCorrection). In the bookstore every one of 1,200 candidates
// was refused, and the whole copy for each was 6 % of tracking's thread's CPU samples (perf, live,
// 1,400 keyframes); a verified loop goes back to the owner for the second part, then on.
#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "firmware_app/slam/geometry/RigidAlignment.hpp"
#include "firmware_app/slam/loop/WordMatching.hpp"
#include "firmware_app/slam/map/MapCorrection.hpp"
#include "firmware_app/slam/optim/OdometryPrior.hpp"
#include "firmware_app/slam/optim/PoseGraphOptimizer.hpp"

namespace explorb::slam {

struct LoopClosingOptions {
  WordMatchOptions words;
  int minWordMatches{20};
  RigidRansacOptions ransac{300, 0.99, 20, 1, 0.1};  // inliers not all on one plane (the floor)
  double projectionRadius{15};                       // px, guided matching with the RANSAC pose
  double fusionRadius{6};                            // px, fusion into K's neighbourhood at the corrected poses
  int projectionDistance{50};                        // Hamming, ORB-SLAM2's TH_LOW
  int minInliers{40};                                // after the motion-only BA (ORB-SLAM2: 40 projected matches)
  int strongCovisibility{100};                       // shared points of an essential-graph covisibility edge
  std::size_t loopNeighbours{5};                     // of the candidate, joined to K's neighbourhood by loop edges
  std::size_t groupSize{10};                         // covisible keyframes of the candidate whose points are projected
  double odometryGateChi2{22.46};                    // the verified motion against the odometry's (6 dof, 99.9 %)
  // And the verified position alone within this many of the odometry's sigmas: the chi2 spreads
  // its 99.9 % over six axes, and in the bookstore an alike shelf 2.4 m off along one axis passed
  // it at 0.62 m (2 % of 31 m driven between the two keyframes).
  double odometryGateSigmas{3.0};
  PoseGraphOptions poseGraph;
};

struct LoopReport {
  int candidates{0};
  int wordMatches{0}, ransacInliers{0}, inliers{0};  // of the best candidate tried
  bool closed{false};
  int refusedByOdometry{0};  // candidates verified by the images whose motion the odometry refused
  int keyframe{-1}, loopKeyframe{-1};
  double correctionMetres{0}, correctionRadians{0};  // how far the loop moved K: the drift it removed
  int fused{0};
  double verifyMs{0}, optimiseMs{0};
  PoseGraphReport poseGraph;
};

struct LoopView {
  int keyframe{-1};
  SE3 Tcw{SE3::Identity()};
  std::shared_ptr<const Frame> features;
  FeatureVector words;
  std::vector<int> points;               // map point per keypoint, -1 = none
  std::vector<int> neighbours;           // its best covisible keyframes
  std::optional<OdometryStep> odometry;  // a candidate's: the odometry's motion from it to the current keyframe
};

struct LoopWork {
  std::uint64_t epoch{0};
  LoopView current;
  std::vector<LoopView> candidates;
  // The map points of the candidates' neighbourhoods (id, position, descriptor row).
  std::vector<int> localIds;
  std::vector<Vec3> localXw;
  cv::Mat localDescriptors;
  // The essential graph as it was: keyframes, their poses, edges (keyframe ids).
  std::vector<int> graphKf;
  std::vector<SE3> graphTcw;
  std::vector<std::pair<int, int>> graphEdges;
  std::vector<int> connected;           // K and every keyframe covisible with it
  std::vector<LoopView> neighbourhood;  // their views (K first)
  // The result: the verified candidate (kept for the correction), then the correction.
  struct Verified {
    std::size_t candidate{0};                  // in `candidates`
    SE3 Tcw{SE3::Identity()};                  // K's pose from the candidate's points
    std::vector<std::pair<int, int>> matches;  // (keypoint of K, map point)
  };
  std::optional<Verified> verified;
  LoopReport report;
  struct Fusion {
    int keyframe, keypoint, point;  // the keypoint sees the loop's map point
  };
  std::vector<Fusion> fusion;
  std::vector<KeyFrameCorrection> corrections;
};

// Both parts of the copy. `odometry`: the wheel odometry's model, to gate the candidates with
// (none: no gate).
void prepareLoop(const Map& map, int keyframe, const std::vector<int>& candidates, const LoopClosingOptions& o,
                 LoopWork& w, const OdometryOptions* odometry = nullptr);
// The first part: K's and the candidates' views and the points of the candidates' neighbourhoods.
void prepareVerification(const Map& map, int keyframe, const std::vector<int>& candidates, const LoopClosingOptions& o,
                         LoopWork& w, const OdometryOptions* odometry = nullptr);
// The second part, after verification: the essential graph, K's covisible keyframes and their
// views. False when K was culled since the first.
bool prepareCorrection(const Map& map, const LoopClosingOptions& o, LoopWork& w);
// Verification (unless w.verified is set already), then the correction when the second part of the
// copy is there; without it a verified loop stops with w.verified set and report.closed false.
void runLoop(LoopWork& w, const RgbdCamera& cam, const std::vector<float>& invSigma2, const LoopClosingOptions& o = {});
// Merges a closed loop; returns the keyframes' poses before the merge (MapCorrection), empty when
// nothing was merged (no loop, or the map moved under another correction since the copy).
std::vector<SE3> applyLoop(Map& map, const LoopWork& w);

}  // namespace explorb::slam
