#include "sim_bridge/simulator/app/TumRecorder.hpp"

#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>
#include <cmath>

#include "sim_bridge/simulator/app/ImageFiles.hpp"

namespace explorb::sim {
namespace {

// The camera's optical frame (z forward, x right, y down) in the world, for a base at `base`.
Eigen::Isometry3d cameraPose(const BasePose& base, const CameraModel& cam) {
  Eigen::Matrix3d baseToOptical;  // columns: the optical axes in the base frame
  baseToOptical.col(0) = Eigen::Vector3d(0, -1, 0);
  baseToOptical.col(1) = Eigen::Vector3d(0, 0, -1);
  baseToOptical.col(2) = Eigen::Vector3d(1, 0, 0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(base.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * baseToOptical;
  T.translation() = Eigen::Vector3d(base.x + cam.mountForward * std::cos(base.yaw),
                                    base.y + cam.mountForward * std::sin(base.yaw), cam.mountHeight);
  return T;
}

std::string stampText(rt::Nanos t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", rt::toSeconds(t));
  return buf;
}

}  // namespace

std::variant<std::unique_ptr<TumRecorder>, std::string> TumRecorder::open(const std::filesystem::path& dir,
                                                                          const CameraModel& camera) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec)) return dir.string() + " exists already (choose a new --out folder)";
  std::filesystem::path partial = dir;
  partial += ".partial";
  std::filesystem::remove_all(partial, ec);  // what an interrupted earlier drive left
  if (!std::filesystem::create_directories(partial / "rgb", ec) ||
      !std::filesystem::create_directories(partial / "depth", ec)) {
    return "cannot create " + partial.string() + ": " + ec.message();
  }
  std::unique_ptr<TumRecorder> r(new TumRecorder(dir, partial, camera));
  if (!r->error_.empty()) return r->error_;
  return r;
}

TumRecorder::TumRecorder(std::filesystem::path dir, std::filesystem::path partial, const CameraModel& camera)
    : dir_(std::move(dir)), partial_(std::move(partial)), camera_(camera) {
  auto create = [&](const char* name, const char* header) {
    File f(std::fopen((partial_ / name).c_str(), "w"));
    if (f == nullptr)
      error_ = "cannot create " + (partial_ / name).string();
    else
      std::fputs(header, f.get());
    return f;
  };
  rgb_ = create("rgb.txt", "# color images\n# rendered by explorb-sim drive\n# timestamp filename\n");
  depth_ = create("depth.txt",
                  "# depth maps (16-bit PNG, value / 5000 = m, 0 = invalid)\n# rendered by explorb-sim drive\n# "
                  "timestamp filename\n");
  associations_ = create("associations.txt", "");
  groundTruth_ = create("groundtruth.txt",
                        "# ground truth trajectory (camera optical frame to world, exact)\n# rendered by explorb-sim "
                        "drive\n# timestamp tx ty tz qx qy qz qw\n");
  if (File k = create("camera-intrinsics.txt", "")) {
    std::fprintf(k.get(), "%.8e\t%.8e\t%.8e\n%.8e\t%.8e\t%.8e\n%.8e\t%.8e\t%.8e\n", camera.fx, 0.0, camera.cx, 0.0,
                 camera.fy, camera.cy, 0.0, 0.0, 1.0);
  }
}

TumRecorder::~TumRecorder() {
  if (!finished_) {  // abandoned: leave nothing half-written behind
    rgb_.reset();
    depth_.reset();
    associations_.reset();
    groundTruth_.reset();
    std::error_code ec;
    std::filesystem::remove_all(partial_, ec);
  }
}

bool TumRecorder::add(rt::Nanos stamp, const RgbdImage& image, const BasePose& base) {
  if (!error_.empty()) return false;
  const std::string t = stampText(stamp);
  const std::string rgbName = "rgb/" + t + ".png", depthName = "depth/" + t + ".png";
  cv::Mat bgr, depth;
  cv::cvtColor(image.color, bgr, cv::COLOR_RGB2BGR);
  image.depth.convertTo(depth, CV_16UC1, kTumDepthFactor / 1000.0);  // mm -> 1/5000 m (saturating)
  if (!writePngAtomically(partial_ / rgbName, bgr) || !writePngAtomically(partial_ / depthName, depth)) {
    error_ = "cannot write " + (partial_ / rgbName).string();
    return false;
  }
  const Eigen::Isometry3d T = cameraPose(base, camera_);
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d p = T.translation();
  std::fprintf(rgb_.get(), "%s %s\n", t.c_str(), rgbName.c_str());
  std::fprintf(depth_.get(), "%s %s\n", t.c_str(), depthName.c_str());
  std::fprintf(associations_.get(), "%s %s %s %s\n", t.c_str(), rgbName.c_str(), t.c_str(), depthName.c_str());
  std::fprintf(groundTruth_.get(), "%s %.6f %.6f %.6f %.7f %.7f %.7f %.7f\n", t.c_str(), p.x(), p.y(), p.z(), q.x(),
               q.y(), q.z(), q.w());
  ++frames_;
  return true;
}

std::string TumRecorder::finish() {
  if (!error_.empty()) return error_;
  for (File* f : {&rgb_, &depth_, &associations_, &groundTruth_}) {
    if (std::fflush(f->get()) != 0 || std::fclose(f->release()) != 0)
      error_ = "cannot write the lists in " + partial_.string();
  }
  if (!error_.empty()) return error_;
  std::error_code ec;
  std::filesystem::rename(partial_, dir_, ec);
  if (ec) return error_ = "cannot move " + partial_.string() + " to " + dir_.string() + ": " + ec.message();
  finished_ = true;
  return {};
}

}  // namespace explorb::sim
