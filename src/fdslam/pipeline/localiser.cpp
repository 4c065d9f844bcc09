#include "fdslam/pipeline/localiser.hpp"

#include <cmath>
#include <limits>
#include <optional>

#include "fdslam/core/se3.hpp"
#include "fdslam/core/timer.hpp"

namespace fdslam::pipeline {

void Localiser::process(const RgbdFrame& frame, FrameRecord& record, Frontend& frontend, Atlas& atlas,
                        Relocaliser& relocaliser) const {
  Stopwatch stage;
  std::optional<Pose> T_world_camera;
  std::size_t submap = frontend.model_submap();
  // The previous frame has a pose: the model is ray-cast there, and this one is tracked from the motion
  // guess.
  if (!atlas.frames().empty() && atlas.frames().back().submap >= 0) {
    const Pose T_world_model = frontend.T_world_model(atlas);
    const odometry::TrackingResult result =
        frontend.track_model(T_world_model.inverse() * atlas.predict_T_world_camera());
    keep_figures(result, record);
    if (result.ok()) {
      T_world_camera = compose(T_world_model, result.T_model_camera);
    } else {
      record.lost = true;
      record.lost_reason = result.reason;
    }
  }
  if (!T_world_camera && record.lost_reason != odometry::LostReason::NoDepth && !frame.colour.empty()) {
    if (const std::optional<Relocalisation> r =
            relocaliser.relocalise(frame, frontend, atlas, atlas.loaded_submaps())) {
      submap = std::size_t(r->submap);
      T_world_camera = compose(atlas.submap(submap).T_world_submap, r->T_submap_camera);
      atlas.add_relocalisation(
          {frame.index, r->submap, r->submap, r->feature_inliers, r->inlier_fraction, r->T_submap_camera,
           r->scores});
    }
  }
  record.timing.tracking = stage.elapsed_ms();
  if (!T_world_camera) {
    record.submap = -1;  // no pose
    record.lost = true;
    if (record.lost_reason == odometry::LostReason::None)
      record.lost_reason = odometry::LostReason::NotLocalised;
    return;
  }
  stage.reset();
  raycast_model(frontend, atlas, submap, *T_world_camera, frame.depth);
  record.timing.raycast = stage.elapsed_ms();
  record.submap = atlas.submap(frontend.model_submap()).id;
  record.T_submap_camera = frontend.T_submap_model();
}

void Localiser::raycast_model(Frontend& frontend, const Atlas& atlas, std::size_t current,
                              const Pose& T_world_camera, const cv::Mat& depth) const {
  frontend.raycast_model(atlas, current, T_world_camera);
  if (frontend.model_covers(depth)) return;
  // The sub-map whose keyframe is nearest, in units of the sub-map thresholds.
  std::size_t nearest = current;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < atlas.loaded_submaps(); ++j) {
    const Pose T_keyframe_camera = atlas.submap(j).T_world_submap.inverse() * T_world_camera;
    const double d = T_keyframe_camera.translation().norm() / submaps_.max_translation +
                     rotation_angle(T_keyframe_camera.linear()) * 180.0 / M_PI / submaps_.max_rotation_deg;
    if (d < best) best = d, nearest = j;
  }
  if (nearest == current) return;
  const std::size_t covered = frontend.model_valid_pixels();
  frontend.raycast_model(atlas, nearest, T_world_camera);
  if (frontend.model_valid_pixels() < covered) frontend.raycast_model(atlas, current, T_world_camera);
}

}  // namespace fdslam::pipeline
