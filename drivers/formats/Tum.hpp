#pragma once
// The TUM RGB-D benchmark's file formats: a dataset folder (rgb.txt and depth.txt, or
// associations.txt; 16-bit depth PNGs with value / depthFactor = metres; camera-intrinsics.txt as
// a 3x3 matrix, as in ../shared/data/rgbd and explorb-sim drive's output) and trajectories
// ("timestamp tx ty tz qx qy qz qw": the camera in the world). Errors name the file, the line and
// what was expected.
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace explorb::formats::tum {

struct Intrinsics {
  double fx{0}, fy{0}, cx{0}, cy{0};
};

struct Frame {
  double rgbStamp{0}, depthStamp{0};  // s
  std::string rgbPath, depthPath;     // absolute, or relative to the working folder
};

struct Dataset {
  std::string dir;
  std::vector<Frame> frames;             // in time order
  std::optional<Intrinsics> intrinsics;  // from camera-intrinsics.txt when present
  double depthFactor{5000};              // depth PNG value per metre (TUM)
};

// Pairs rgb.txt and depth.txt by nearest stamp (each image used once, |dt| <= maxDifference s),
// unless associations.txt is there.
std::variant<Dataset, std::string> loadDataset(const std::string& dir, double maxDifference = 0.02);

struct StampedPose {
  double stamp{0};
  Eigen::Isometry3d pose{Eigen::Isometry3d::Identity()};  // camera to world
};

std::variant<std::vector<StampedPose>, std::string> readTrajectory(const std::string& path);
// Written atomically (AtomicFile.hpp): complete or absent. Empty string on success. `what` names
// the frames in the header comment.
std::string writeTrajectory(const std::string& path, const std::vector<StampedPose>& poses,
                            const char* what = "camera to world");

}  // namespace explorb::formats::tum
