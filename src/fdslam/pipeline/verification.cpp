#include "fdslam/pipeline/verification.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <Eigen/Eigenvalues>

#include "fdslam/core/se3.hpp"
#include "fdslam/core/timer.hpp"
#include "fdslam/pipeline/pipeline_fields.hpp"

namespace fdslam::pipeline {

namespace {

odometry::TrackerConfig with_fixed_normal_gate(odometry::TrackerConfig c) {
  c.widen_normal_gate = false;
  return c;
}

/// Pixel counts of one way of the second look: the view's points against the target (Eqs. 2-4).
struct WayCounts {
  std::size_t valid = 0, overlap = 0, agree = 0;  // Eq. (2)
  std::size_t seen = 0, in_front = 0;             // Eq. (3)
  std::size_t observed = 0, in_free = 0;          // Eq. (4)
};

constexpr int kStep = 2;  // every second pixel in each direction: ~19k points at 320x240, plenty to count

/// A depth edge of `image` at (u, v) (a valid pixel of depth z): a 4-neighbour without depth, or one whose
/// depth differs by more than `jump` (m). Depth sensors put mixed pixels there, between the foreground and
/// the background, where neither side measured a surface; they are left out of Eqs. (3) and (4).
bool depth_edge(const SurfaceImage& image, int u, int v, float z, float jump) {
  constexpr int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
  for (int k = 0; k < 4; ++k) {
    const int x = u + du[k], y = v + dv[k];
    if (x < 0 || y < 0 || x >= image.points.cols || y >= image.points.rows) continue;
    const float zn = image.points.at<cv::Vec3f>(y, x)[2];
    if (!(zn > 0.0f) || std::abs(zn - z) > jump) return true;
  }
  return false;
}

/// The nearest valid depth of the 3x3 pixels around (u, v) of `image` (its points' z), or 0.
float nearest_depth(const SurfaceImage& image, int u, int v) {
  float z_min = 0.0f;
  for (int y = std::max(0, v - 1); y <= std::min(image.points.rows - 1, v + 1); ++y)
    for (int x = std::max(0, u - 1); x <= std::min(image.points.cols - 1, u + 1); ++x) {
      const float z = image.points.at<cv::Vec3f>(y, x)[2];
      if (std::isfinite(z) && z > 0.0f && (z_min == 0.0f || z < z_min)) z_min = z;
    }
  return z_min;
}

/// A sample of the target volume observed as free space: the normalised TSDF saturated (more than the
/// truncation in front of an observed surface).
bool observed_free(const std::optional<map::VoxelSample>& sample) {
  return sample && sample->weight > 0.0f && sample->tsdf >= 0.99f;
}

/// One way: `view` (points in the view camera) against `rendered` (the target ray-cast at T_target_view,
/// the same camera), the target's keyframe image (its camera at the target frame's origin; may be null)
/// and the target volume.
WayCounts count_way(const SurfaceImage& view, const SurfaceImage& rendered, const SurfaceImage* keyframe,
                    const map::TsdfVolume& volume, const Pose& T_target_view, const VerificationConfig& c,
                    double cos_gate) {
  WayCounts n;
  const Eigen::Matrix3f R = T_target_view.rotation().cast<float>();
  const Eigen::Vector3f t = T_target_view.translation().cast<float>();
  const float agree_distance = static_cast<float>(c.agree_distance);
  for (int v = 0; v < view.points.rows; v += kStep) {
    for (int u = 0; u < view.points.cols; u += kStep) {
      const cv::Vec3f& pv = view.points.at<cv::Vec3f>(v, u);
      if (std::isnan(pv[0])) continue;
      ++n.valid;
      const Eigen::Vector3f p(pv[0], pv[1], pv[2]);
      const cv::Vec3f& pr = rendered.points.at<cv::Vec3f>(v, u);
      if (!std::isnan(pr[0])) {
        ++n.overlap;
        const cv::Vec3f& nr = rendered.normals.at<cv::Vec3f>(v, u);
        const cv::Vec3f& nv = view.normals.at<cv::Vec3f>(v, u);
        const float distance = std::abs((pv - pr).dot(nr));
        if (distance < agree_distance && nv.dot(nr) >= cos_gate) ++n.agree;
      }
      const float view_margin = c.free_space_margin_at(p.z());  // margin(z_v)
      // An edge is a jump of margin(z_v), not the pyramid's one-surface test (kernels::depth_jump_threshold,
      // 3 sigma of the noise): what is left out is what a one-pixel slip could turn into a violation.
      if (depth_edge(view, u, v, p.z(), view_margin)) continue;  // counted in Eq. (2) only
      const Eigen::Vector3f Rp = R * p, q = Rp + t;              // q in the target frame
      if (keyframe && q.z() > 0.0f) {
        const Vec2 uv = keyframe->camera.project(q.cast<double>());
        const int ku = static_cast<int>(std::lround(uv.x())), kv = static_cast<int>(std::lround(uv.y()));
        if (ku >= 0 && kv >= 0 && ku < keyframe->points.cols && kv < keyframe->points.rows) {
          if (const float z = nearest_depth(*keyframe, ku, kv); z > 0.0f) {
            ++n.seen;
            n.in_front += q.z() < z - c.free_space_margin_at(z) ? 1 : 0;
          }
        }
      }
      if (const auto sample = volume.sample(q); sample && sample->weight > 0.0f) {
        ++n.observed;
        n.in_free += observed_free(sample) && observed_free(volume.sample(q + Rp.normalized() * view_margin));
      }
    }
  }
  return n;
}

/// a / b, or -1 when b is too small to say (fewer than 200 of the ~19k counted points).
double fraction(std::size_t a, std::size_t b) {
  return b >= 200 ? static_cast<double>(a) / static_cast<double>(b) : -1.0;
}

/// The worse of two fractions where "worse" is larger (violations) or smaller (agreement, overlap).
double worse(double a, double b, bool larger_is_worse) {
  if (a < 0.0) return b;
  if (b < 0.0) return a;
  return larger_is_worse ? std::max(a, b) : std::min(a, b);
}

/// 1 / sqrt(lambda_min) of the Schur complement of block `keep` (0: translation, 3: rotation) of the 6x6
/// information; infinity when it is singular.
double worst_sigma(const Eigen::Matrix<double, 6, 6>& H, int keep) {
  const int other = 3 - keep;
  const Eigen::Matrix3d A = H.block<3, 3>(keep, keep), B = H.block<3, 3>(keep, other),
                        D = H.block<3, 3>(other, other);
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(D);
  if (!lu.isInvertible()) return std::numeric_limits<double>::infinity();
  const Eigen::Matrix3d S = A - B * lu.solve(B.transpose());
  const double lambda = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (S + S.transpose()),
                                                                       Eigen::EigenvaluesOnly)
                            .eigenvalues()(0);
  return lambda > 0.0 ? 1.0 / std::sqrt(lambda) : std::numeric_limits<double>::infinity();
}

}  // namespace

std::string AlignmentCheck::why_not() const {
  if (accepted) return {};
  if (!tracked) return "not tracked (" + odometry::to_string(reason) + ")";
  if (!scores.failed.empty()) return scores.failed;
  return "small overlap";
}

void MotionLimits::validate(const std::string& what) const {
  validate_fields(what, *this);
}

void VerificationConfig::validate() const {
  validate_fields("verification", *this);
}

AlignmentVerifier::AlignmentVerifier(const odometry::TrackerConfig& tracker,
                                     const PinholeCamera& model_camera, const VerificationConfig& config)
    : tracker_(with_fixed_normal_gate(tracker)), model_camera_(model_camera), config_(config) {
  config_.validate();
}

AlignmentCheck AlignmentVerifier::verify_alignment(const map::VolumeHandle& target,
                                                   const Pose& T_target_guess,
                                                   const odometry::FramePyramid& view, SurfaceImage& scratch,
                                                   const CounterEvidence& other) const {
  const Stopwatch clock;
  target.pin()->raycast(model_camera_, T_target_guess, scratch);
  const odometry::TrackingResult r = tracker_.track(scratch, view, Pose::Identity());
  AlignmentCheck check;
  check.tracked = r.ok();
  check.reason = r.reason;
  check.inlier_fraction = r.inlier_fraction;
  check.T_target_view = compose(T_target_guess, r.T_model_camera);  // Eq. (1)
  check.accepted = check.tracked && r.inlier_fraction >= config_.min_inlier_fraction;  // (a)
  if (check.accepted) {
    check.scores = second_look(target, check.T_target_view, view, r.information, scratch, other);  // (b)
    if (config_.second_look && !check.scores.failed.empty()) check.accepted = false;
  }
  check.ms = clock.elapsed_ms();
  return check;
}

AlignmentScores AlignmentVerifier::second_look(const map::VolumeHandle& target, const Pose& T_target_view,
                                               const odometry::FramePyramid& view,
                                               const Eigen::Matrix<double, 6, 6>& information,
                                               SurfaceImage& scratch, const CounterEvidence& other) const {
  const double cos_gate = std::cos(tracker_.config().max_normal_angle_deg * std::numbers::pi / 180.0);
  AlignmentScores s;
  const auto target_volume = target.pin();
  target_volume->raycast(model_camera_, T_target_view, scratch);
  odometry::FramePyramid target_keyframe;
  if (other.target_keyframe) target_keyframe = other.target_keyframe();
  const SurfaceImage* keyframe = target_keyframe.levels.empty() ? nullptr : &target_keyframe.levels.front();
  const WayCounts a = count_way(view.levels.front(), scratch, keyframe, *target_volume, T_target_view,
                                config_, cos_gate);
  s.directions = 1;
  s.overlap = fraction(a.overlap, a.valid);
  s.agreement = fraction(a.agree, a.overlap);
  s.free_space_violation = fraction(a.in_front, a.seen);
  s.volume_violation = fraction(a.in_free, a.observed);
  if (other.view_volume && keyframe) {  // the other way: the target's keyframe against the view's sub-map
    const auto view_volume = other.view_volume->pin();
    const Pose T_view_target = T_target_view.inverse();
    SurfaceImage rendered;
    view_volume->raycast(model_camera_, T_view_target, rendered);
    const WayCounts b = count_way(*keyframe, rendered, &view.levels.front(), *view_volume, T_view_target,
                                  config_, cos_gate);
    s.directions = 2;
    s.overlap = worse(s.overlap, fraction(b.overlap, b.valid), false);
    s.agreement = worse(s.agreement, fraction(b.agree, b.overlap), false);
    s.free_space_violation = worse(s.free_space_violation, fraction(b.in_front, b.seen), true);
    s.volume_violation = worse(s.volume_violation, fraction(b.in_free, b.observed), true);
  }
  s.sigma_translation = worst_sigma(information, 0);
  s.sigma_rotation_deg = worst_sigma(information, 3) * 180.0 / std::numbers::pi;
  const VerificationConfig& c = config_;
  if (keyframe && s.free_space_violation < 0.0)
    s.failed = "not seen by the keyframe";
  else if (s.agreement >= 0.0 && s.agreement < c.min_agreement)
    s.failed = "surface disagrees";
  else if (s.free_space_violation > c.max_free_space_violation)
    s.failed = "surface in the keyframe's free space";
  else if (s.volume_violation > c.max_volume_violation)
    s.failed = "surface in the sub-map's free space";
  else if (!(s.sigma_translation <= c.max_sigma_translation) || !(s.sigma_rotation_deg <= c.max_sigma_rotation_deg))
    s.failed = "degenerate";
  return s;
}

std::string AlignmentVerifier::unlinked_failure(const AlignmentScores& s) const {
  if (!config_.second_look) return {};
  if (s.free_space_violation < 0.0 && s.volume_violation < 0.0) return "no free-space evidence (unlinked)";
  const double f = config_.unlinked_factor;
  if (s.free_space_violation > f * config_.max_free_space_violation ||
      s.volume_violation > f * config_.max_volume_violation)
    return "free-space violation over the unlinked limit";
  return {};
}

bool AlignmentVerifier::agree(const Pose& T_a_b_1, const Pose& T_b_a_2) const {
  return within(T_a_b_1 * T_b_a_2, config_.agree_translation, config_.agree_rotation_deg);
}

odometry::FramePyramid AlignmentVerifier::keyframe_pyramid(const Keyframe& keyframe,
                                                           const PinholeCamera& camera) const {
  const KeyframeImages::Images images = keyframe.images->get();
  return odometry::build_pyramid(images.depth, images.colour, camera, tracker_.config().levels,
                                 cv::Size(model_camera_.width, model_camera_.height));
}

}  // namespace fdslam::pipeline
