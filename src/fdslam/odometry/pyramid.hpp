#pragma once
// Image pyramids of surfaces for coarse-to-fine tracking: the frame's (from depth + colour) and the model's
// (from a ray-cast SurfaceImage). Level 0 is the finest; each level halves width and height, with the camera
// PinholeCamera::scaled(0.5) of the level above (pixel centres consistent: output pixel u' covers input
// pixels 2u' and 2u'+1).
#include <vector>

#include <opencv2/core.hpp>

#include "fdslam/core/camera.hpp"
#include "fdslam/core/surface_image.hpp"

namespace fdslam::odometry {

/// Surfaces of one frame at each level, finest first. Each level's points and normals are computed from
/// that level's (depth-aware downsampled) depth; a pixel is valid only when both its point and its normal
/// are.
struct FramePyramid {
  std::vector<SurfaceImage> levels;
};

/// Builds the frame pyramid from depth (CV_32FC1, metres, 0 or NaN = invalid) and colour (CV_8UC3 RGB, or
/// empty: no intensity, photometric term off) seen by `camera` (its size must be the images' size).
///
/// `base_size`: size of level 0. Empty (default) = the input size. Otherwise the input is first halved
/// (depth-aware) until it has this size, which must be the input size / 2^k: use the model's ray-cast size
/// (e.g. 320x240 for 640x480 frames) so level l of the frame and of the model match and no work is spent
/// on frame pixels finer than the model. Then `levels` (>= 1) levels are built from there.
/// Throws InputError for mismatched sizes or types, a base size that is not a power-of-two reduction, or an
/// odd size that cannot be halved.
FramePyramid build_pyramid(const cv::Mat& depth_m, const cv::Mat& rgb, const PinholeCamera& camera,
                           int levels, cv::Size base_size = {});

/// Half-resolution copy of a surface: per 2x2 block, points, normals (renormalised) and intensity are
/// averaged over the pixels whose depth is consistent with the block's median depth (no foreground /
/// background mixing). Throws InputError for an odd size or images that disagree with the camera.
SurfaceImage downsample(const SurfaceImage& surface);

/// `surface` and `levels - 1` downsampled copies, finest first.
std::vector<SurfaceImage> build_model_pyramid(const SurfaceImage& surface, int levels);

/// Throws InputError naming `what` when the surface's images are missing, of the wrong type, or of a size
/// other than its camera's (intensity may be empty).
void validate_surface(const SurfaceImage& surface, const char* what);

}  // namespace fdslam::odometry
