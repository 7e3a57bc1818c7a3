#include "firmware_app/slam/optim/OdometryPrior.hpp"

namespace explorb::slam {

SE3 planarPose(double x, double y, double yaw) noexcept {
  SE3 T = SE3::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  T.translation() = Vec3(x, y, 0);
  return T;
}

OdometryStep odometryStep(const SE3& Twb_i, const SE3& Twb_j, double driven, double turned,
                          const OdometryOptions& o) noexcept {
  OdometryStep s;
  s.Tij = orthonormalised(o.Tbc.inverse() * Twb_i.inverse() * Twb_j * o.Tbc);
  // The base's covariance in base_link, twist order (omega, v): roll, pitch, yaw, x, y, z.
  const double st = o.sigmaTranslation + o.translationRate * driven;
  const double sr = o.sigmaRotation + o.rotationRate * turned;
  Vec6 sigma;
  sigma << o.sigmaPlane, o.sigmaPlane, sr, st, st, o.sigmaPlane;
  const Mat6 informationBase = sigma.cwiseAbs2().cwiseInverse().asDiagonal();
  // A base perturbation Twb exp(xi_b) is the camera's exp(-Ad_Tcb xi_b) Tcw, so
  // Sigma_c = Ad_Tcb Sigma_b Ad_Tcb^T and its inverse is Ad_Tbc^T Sigma_b^-1 Ad_Tbc.
  const Mat6 A = adjointSE3(o.Tbc);
  s.information = A.transpose() * informationBase * A;
  s.sigmaTranslation = st;
  return s;
}

PosePrior odometryPrior(const SE3& lastTcw, const SE3& lastTwb, const SE3& Twb, double driven, double turned,
                        const OdometryOptions& o) noexcept {
  const OdometryStep s = odometryStep(lastTwb, Twb, driven, turned, o);
  return {orthonormalised(s.Tij.inverse() * lastTcw), s.information};
}

}  // namespace explorb::slam
