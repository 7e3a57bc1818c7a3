#pragma once
// The ORB scale pyramid every user of an observation's octave shares: level l is scaleFactor^l
// times coarser, and an observation there has the information 1 / scale^2 (ORB-SLAM2's
// mvInvLevelSigma2). The extractor builds its images with it; tracking, local mapping, loop
// closing and graph extraction weigh observations with it. Made once from slam.orb.* (the
// composition root) and handed to each.
#include <cmath>
#include <vector>

#include "firmware_app/slam/features/OrbExtractor.hpp"

namespace explorb::slam {

struct ScalePyramid {
  std::vector<float> scales;     // scaleFactor^level
  std::vector<float> invSigma2;  // 1 / scale^2
};

[[nodiscard]] inline ScalePyramid scalePyramid(const OrbOptions& o) {
  ScalePyramid p;
  for (int l = 0; l < o.levels; ++l) {
    p.scales.push_back(std::pow(o.scaleFactor, static_cast<float>(l)));
    p.invSigma2.push_back(1.0F / (p.scales.back() * p.scales.back()));
  }
  return p;
}

}  // namespace explorb::slam
