#pragma once
// The noise model of a keypoint observation, shared by pose refinement (pose_refinement.hpp) and bundle
// adjustment (backend/bundle_adjustment.hpp), so that both weigh and reject observations alike.
//
//   sigma_z = kDepthSigmaFactor * z^2 * sigma_px                                                       (1)
//
// (m, z in m, sigma_px the keypoint's octave sigma). The Kinect v1's random depth error is 1.42e-3 z^2
// (Khoshelham and Elberink, Sensors 2012; the same model as sim::NoiseModel); the factor is twice that, for
// depth-colour misregistration and corners that sit on depth edges. The growth with sigma_px follows
// ORB-SLAM2, whose RGB-D "right coordinate" u_r = u - bf / z carries the keypoint's octave sigma: (1) is that
// residual with bf = 1 / kDepthSigmaFactor (345 px m), written in depth.

namespace fdslam::features {

inline constexpr double kDepthSigmaFactor = 0.0029;  ///< of Eq. (1)
/// 95 % quantiles of chi-square: the outlier tests on whitened squared residuals.
inline constexpr double kChi2Mono95 = 5.991;  ///< 2 dof (pixel)
inline constexpr double kChi2Rgbd95 = 7.815;  ///< 3 dof (pixel + depth)
/// Huber thresholds on the whitened residual norm: the square roots of the above, to 4 decimals.
inline constexpr double kHuberMono95 = 2.4477;
inline constexpr double kHuberRgbd95 = 2.7955;
static_assert(kHuberMono95 * kHuberMono95 - kChi2Mono95 < 1e-3 &&
              kChi2Mono95 - kHuberMono95 * kHuberMono95 < 1e-3);
static_assert(kHuberRgbd95 * kHuberRgbd95 - kChi2Rgbd95 < 1e-3 &&
              kChi2Rgbd95 - kHuberRgbd95 * kHuberRgbd95 < 1e-3);

}  // namespace fdslam::features
