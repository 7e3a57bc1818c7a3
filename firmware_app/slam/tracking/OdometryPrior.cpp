#include "firmware_app/slam/tracking/OdometryPrior.hpp"

namespace explorb::slam {

SE3 planarPose(double x, double y, double yaw) noexcept {
  SE3 T = SE3::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  T.translation() = Vec3(x, y, 0);
  return T;
}

PosePrior odometryPrior(const SE3& lastTcw, const SE3& lastTwb, const SE3& Twb, double driven, double turned,
                        const OdometryOptions& o) noexcept {
  const SE3 Tcb = o.Tbc.inverse();
  // The camera's motion from the last tracked frame to this one, in the last camera's frame.
  const SE3 step = Tcb * lastTwb.inverse() * Twb * o.Tbc;
  PosePrior p;
  p.Tcw = orthonormalised(step.inverse() * lastTcw);
  // The base's covariance in base_link, twist order (omega, v): roll, pitch, yaw, x, y, z.
  const double st = o.sigmaTranslation + o.translationRate * driven;
  const double sr = o.sigmaRotation + o.rotationRate * turned;
  Vec6 sigma;
  sigma << o.sigmaPlane, o.sigmaPlane, sr, st, st, o.sigmaPlane;
  const Mat6 informationBase = sigma.cwiseAbs2().cwiseInverse().asDiagonal();
  // A base perturbation Twb exp(xi_b) is the camera's exp(-Ad_Tcb xi_b) Tcw, so
  // Sigma_c = Ad_Tcb Sigma_b Ad_Tcb^T and its inverse is Ad_Tbc^T Sigma_b^-1 Ad_Tbc.
  const Mat6 A = adjointSE3(o.Tbc);
  p.information = A.transpose() * informationBase * A;
  return p;
}

}  // namespace explorb::slam
