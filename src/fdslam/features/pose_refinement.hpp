#pragma once
// Camera pose from 3D-2D correspondences by robust Gauss-Newton on the reprojection error, with chi-square
// outlier pruning between rounds (the scheme of ORB-SLAM's PoseOptimization, Mur-Artal & Tardos 2017).
#include <vector>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/types.hpp"
#include "fdslam/features/observation_model.hpp"

namespace fdslam::features {

/// A map point (world frame, m) seen at a pixel with a standard deviation (px), and with the keypoint's
/// z-depth (m) when the keyframe has one (<= 0: none).
struct Correspondence {
  Vec3 p_world;
  Vec2 pixel;
  double sigma_px = 1.0;
  double depth = 0.0;
};

struct RefinementConfig {
  int rounds = 4;                  ///< re-classify inliers / outliers this many times
  int iterations = 10;             ///< Gauss-Newton iterations per round
  double chi2_mono = kChi2Mono95;  ///< outlier test on the whitened squared residual, 2 dof
  double chi2_rgbd = kChi2Rgbd95;  ///< the same, 3 dof (pixel + depth)
  /// Of sigma_z, observation_model.hpp Eq. (1). Internal: the back-end sets it from BaConfig, so that
  /// refinement and bundle adjustment weigh depth alike.
  double depth_sigma_factor = kDepthSigmaFactor;
  int min_inliers = 12;  ///< fewer inliers: the refinement is reported as failed
};

struct PoseRefinement {
  Pose T_world_camera = Pose::Identity();
  std::vector<bool> inlier;  ///< per correspondence, after the last round
  int inliers = 0;
  bool ok = false;  ///< enough inliers and a well-conditioned system
};

/// Refines T_world_camera from `guess`. Residual r = [(pi(p_c) - pixel) / sigma_px, (z_c - depth) / sigma_z]
/// with p_c = T_camera_world p_world (the depth row only with a depth) and a Huber kernel (delta =
/// sqrt(chi2)); outliers (|r|^2 > chi2 for its dof) are left out of the next round. Correspondences with the
/// point behind the camera are outliers. Thread-safe.
PoseRefinement refine_pose(const PinholeCamera& camera, const std::vector<Correspondence>& correspondences,
                           const Pose& guess, const RefinementConfig& config = {});

}  // namespace fdslam::features
