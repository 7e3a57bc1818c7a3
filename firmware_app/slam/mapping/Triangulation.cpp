#include "firmware_app/slam/mapping/Triangulation.hpp"

#include <Eigen/SVD>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace explorb::slam {
namespace {

int hamming(const cv::Mat& a, int ra, const cv::Mat& b, int rb) {
  std::uint64_t x[4], y[4];
  std::memcpy(x, a.ptr(ra), 32);
  std::memcpy(y, b.ptr(rb), 32);
  int d = 0;
  for (int k = 0; k < 4; ++k) d += std::popcount(x[k] ^ y[k]);
  return d;
}

double u(const cv::KeyPoint& k) { return static_cast<double>(k.pt.x); }
double v(const cv::KeyPoint& k) { return static_cast<double>(k.pt.y); }
double scale(const std::vector<float>& scales, const cv::KeyPoint& k) {
  return static_cast<double>(scales[static_cast<std::size_t>(k.octave)]);
}

Vec3 normalised(const RgbdCamera& cam, const cv::KeyPoint& k) {
  return {(u(k) - cam.cx) / cam.fx, (v(k) - cam.cy) / cam.fy, 1.0};
}

// Linear triangulation (DLT) from two normalised image points; false at infinity.
bool triangulatePair(const SE3& T1, const Vec3& x1, const SE3& T2, const Vec3& x2, Vec3& X) {
  Eigen::Matrix4d A;
  const Eigen::Matrix<double, 3, 4> P1 = T1.matrix().topRows<3>(), P2 = T2.matrix().topRows<3>();
  A.row(0) = x1.x() * P1.row(2) - P1.row(0);
  A.row(1) = x1.y() * P1.row(2) - P1.row(1);
  A.row(2) = x2.x() * P2.row(2) - P2.row(0);
  A.row(3) = x2.y() * P2.row(2) - P2.row(1);
  const Eigen::Vector4d h = Eigen::JacobiSVD<Eigen::Matrix4d>(A, Eigen::ComputeFullV).matrixV().col(3);
  if (std::fabs(h.w()) < 1e-12) return false;
  X = h.head<3>() / h.w();
  return X.allFinite();
}

// Whether the view sees X at its keypoint `i` within the chi-square bound (3-dof with depth).
bool reprojects(const RgbdCamera& cam, const TriangulationView& view, int i, const Vec3& X,
                const std::vector<float>& scales, double chi2Mono) {
  const Vec3 Xc = view.Tcw * X;
  if (Xc.z() <= 0) return false;
  const Vec3 uvr = cam.project(Xc);
  const cv::KeyPoint& k = view.features->keypoints[static_cast<std::size_t>(i)];
  const double s2 = scale(scales, k) * scale(scales, k);
  const double du = uvr.x() - u(k), dv = uvr.y() - v(k);
  const float d = view.features->depth[static_cast<std::size_t>(i)];
  if (d <= 0) return (du * du + dv * dv) / s2 <= chi2Mono;
  const double dr = uvr.z() - (u(k) - cam.bf / static_cast<double>(d));
  return (du * du + dv * dv + dr * dr) / s2 <= 7.815;
}

// The best free keypoint of `b` for each free keypoint of `a` along its epipolar line (descriptor
// distance and ratio test), each keypoint of `b` kept for the closest: best2[j] = (distance, i).
void epipolarMatches(const TriangulationView& a, const TriangulationView& b, const RgbdCamera& cam,
                     const std::vector<float>& scales, const TriangulationOptions& o,
                     std::vector<std::pair<int, int>>& best2) {
  const Mat3 Kinv = (Mat3() << 1 / cam.fx, 0, -cam.cx / cam.fx, 0, 1 / cam.fy, -cam.cy / cam.fy, 0, 0, 1).finished();
  const Mat3 K = (Mat3() << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1).finished();
  const SE3 T21 = b.Tcw * a.Tcw.inverse();
  const Mat3 F21 = K.transpose().inverse() * hat(T21.translation()) * T21.linear() * Kinv;
  const Vec3 epipole = K * (b.Tcw * a.Tcw.inverse().translation());  // a's centre seen from b
  const bool epipoleInFront = epipole.z() > 0;
  const double eu = epipole.x() / epipole.z(), ev = epipole.y() / epipole.z();
  const Frame& fa = *a.features;
  const Frame& fb = *b.features;
  best2.assign(fb.size(), {std::numeric_limits<int>::max(), -1});
  for (std::size_t i = 0; i < fa.size(); ++i) {
    if (a.free[i] == 0) continue;
    const cv::KeyPoint& p1 = fa.keypoints[i];
    const Vec3 line = F21 * Vec3(u(p1), v(p1), 1.0);
    const double lineNorm2 = line.x() * line.x() + line.y() * line.y();
    if (lineNorm2 < 1e-12) continue;
    int best = o.maxDistance + 1, second = 256, bestJ = -1;
    for (std::size_t j = 0; j < fb.size(); ++j) {
      if (b.free[j] == 0) continue;
      const cv::KeyPoint& p2 = fb.keypoints[j];
      const double s2 = scale(scales, p2) * scale(scales, p2);
      const double num = line.x() * u(p2) + line.y() * v(p2) + line.z();
      if (num * num / lineNorm2 >= 3.84 * s2) continue;
      if (epipoleInFront && fa.depth[i] <= 0 && fb.depth[j] <= 0) {
        const double du = eu - u(p2), dv = ev - v(p2);  // too close to the epipole: no parallax
        if (du * du + dv * dv < 100 * s2) continue;
      }
      const int d = hamming(fa.descriptors, static_cast<int>(i), fb.descriptors, static_cast<int>(j));
      if (d < best) {
        second = best;
        best = d;
        bestJ = static_cast<int>(j);
      } else if (d < second) {
        second = d;
      }
    }
    if (bestJ < 0 || best > o.maxDistance || best > o.ratio * second) continue;
    auto& slot = best2[static_cast<std::size_t>(bestJ)];
    if (best < slot.first) slot = {best, static_cast<int>(i)};
  }
}

// The point of a match: triangulated with enough parallax, else from a depth; checked in both views.
bool pointOf(const TriangulationView& a, int i, const TriangulationView& b, int j, const RgbdCamera& cam,
             const std::vector<float>& scales, const TriangulationOptions& o, Vec3& X) {
  constexpr double kRatioFactor = 1.5 * 1.2;  // ORB-SLAM2: 1.5 x the pyramid's scale factor
  const cv::KeyPoint& p1 = a.features->keypoints[static_cast<std::size_t>(i)];
  const cv::KeyPoint& p2 = b.features->keypoints[static_cast<std::size_t>(j)];
  const Vec3 x1 = normalised(cam, p1), x2 = normalised(cam, p2);
  const Vec3 ray1 = a.Tcw.linear().transpose() * x1, ray2 = b.Tcw.linear().transpose() * x2;
  const double cosParallax = ray1.dot(ray2) / (ray1.norm() * ray2.norm());
  const float d1 = a.features->depth[static_cast<std::size_t>(i)], d2 = b.features->depth[static_cast<std::size_t>(j)];
  if (cosParallax > 0 && cosParallax < o.maxCosParallax) {
    if (!triangulatePair(a.Tcw, x1, b.Tcw, x2, X)) return false;
  } else if (d1 > 0) {
    X = a.Tcw.inverse() * cam.unproject(u(p1), v(p1), static_cast<double>(d1));
  } else if (d2 > 0) {
    X = b.Tcw.inverse() * cam.unproject(u(p2), v(p2), static_cast<double>(d2));
  } else {
    return false;
  }
  if (!reprojects(cam, a, i, X, scales, o.chi2Mono) || !reprojects(cam, b, j, X, scales, o.chi2Mono)) return false;
  const double dist1 = (X - a.Tcw.inverse().translation()).norm(), dist2 = (X - b.Tcw.inverse().translation()).norm();
  if (dist1 <= 0 || dist2 <= 0 || (a.Tcw * X).z() > o.maxPointDepth) return false;
  const double ratioDist = dist2 / dist1, ratioOctave = scale(scales, p1) / scale(scales, p2);
  return ratioDist * kRatioFactor >= ratioOctave && ratioDist <= ratioOctave * kRatioFactor;
}

}  // namespace

void triangulationViews(const Map& map, int keyframe, const TriangulationOptions& o,
                        std::vector<TriangulationView>& views) {
  thread_local std::vector<int> neighbours;
  map.covisible(keyframe, o.neighbours, neighbours);
  views.resize(neighbours.size() + 1);
  for (std::size_t k = 0; k < views.size(); ++k) {
    const KeyFrame& kf = map.keyframe(k == 0 ? keyframe : neighbours[k - 1]);
    TriangulationView& view = views[k];
    view.keyframe = kf.id;
    view.Tcw = kf.Tcw;
    view.features = kf.features;
    view.free.resize(kf.points.size());
    for (std::size_t i = 0; i < kf.points.size(); ++i) view.free[i] = kf.points[i] < 0 ? 1 : 0;
  }
}

void triangulate(std::vector<TriangulationView>& views, const RgbdCamera& cam, const std::vector<float>& scales,
                 const TriangulationOptions& o, std::vector<NewPoint>& out) {
  out.clear();
  if (views.empty()) return;
  thread_local std::vector<std::pair<int, int>> best2;
  TriangulationView& a = views[0];
  const Vec3 Ca = a.Tcw.inverse().translation();
  for (std::size_t k = 1; k < views.size(); ++k) {
    TriangulationView& b = views[k];
    if ((Ca - b.Tcw.inverse().translation()).norm() < o.minBaseline) continue;
    epipolarMatches(a, b, cam, scales, o, best2);
    for (std::size_t j = 0; j < best2.size(); ++j) {
      const int i = best2[j].second;
      Vec3 X;
      if (i < 0 || !pointOf(a, i, b, static_cast<int>(j), cam, scales, o, X)) continue;
      out.push_back({X, i, static_cast<int>(k), static_cast<int>(j)});
      a.free[static_cast<std::size_t>(i)] = 0;
      b.free[j] = 0;
    }
  }
}

int triangulateNewPoints(Map& map, int keyframe, const RgbdCamera& cam, const std::vector<float>& scales,
                         const TriangulationOptions& o) {
  std::vector<TriangulationView> views;
  std::vector<NewPoint> created;
  triangulationViews(map, keyframe, o, views);
  triangulate(views, cam, scales, o, created);
  for (const NewPoint& n : created) {
    const int p = map.addPoint(n.Xw, keyframe, n.kp0);
    map.addObservation(p, views[static_cast<std::size_t>(n.view)].keyframe, n.kp);
  }
  return static_cast<int>(created.size());
}

}  // namespace explorb::slam
