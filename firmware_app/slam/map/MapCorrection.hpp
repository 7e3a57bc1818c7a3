#pragma once
// Merging a map-wide correction (loop closing's pose-graph optimisation, a global bundle
// adjustment) that another task computed on a copy of the map, while tracking and local mapping
// went on (ORB-SLAM2 merges its global BA the same way):
//   - a keyframe in the copy moves by what the copy changed: T_new = T_now T_then^-1 T_opt, so an
//     adjustment local mapping made in the meantime is kept;
//   - a keyframe made since (not in the copy), and a culled one, follows its parent in the
//     spanning tree (parents are older, so one pass in id order is enough);
//   - a point takes the position the copy gives it, else follows its reference keyframe (the one
//     it was made in): X_new = T_ref,new^-1 T_ref,old X;
//   - then the map starts a new epoch: work prepared before it is not merged (Map::epoch).
#include <vector>

#include "firmware_app/slam/map/Map.hpp"

namespace explorb::slam {

struct KeyFrameCorrection {
  int keyframe{0};
  SE3 then{SE3::Identity()};  // its pose when the copy was made
  SE3 optimised{SE3::Identity()};
};

struct PointCorrection {
  int point{0};
  Vec3 Xw{0, 0, 0};
};

// Returns every keyframe's pose before the merge (by id), for the owner's own poses (the last
// tracked frame follows its reference keyframe the same way).
std::vector<SE3> applyCorrection(Map& map, const std::vector<KeyFrameCorrection>& keyframes,
                                 const std::vector<PointCorrection>& points = {});

// How a pose T (world to camera) attached to keyframe `kf` moves with it after a merge.
[[nodiscard]] SE3 followKeyframe(const SE3& T, const std::vector<SE3>& before, const Map& map, int kf);

}  // namespace explorb::slam
