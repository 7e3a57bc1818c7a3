#pragma once
// Levenberg-Marquardt's constants, one definition for the bundle adjuster (BaSystem,
// BundleAdjuster) and the pose-graph optimizer.
namespace explorb::slam::marquardt {

// Marquardt's damping H_ii += lambda * max(H_ii, kMinDiagonal): scaled by the diagonal, floored so
// that a parameter the system barely sees is still damped.
inline constexpr double kMinDiagonal = 1e-6;
// Increases of lambda within one iteration before a step that lowers the cost counts as not found.
inline constexpr int kMaxTries = 10;

}  // namespace explorb::slam::marquardt
