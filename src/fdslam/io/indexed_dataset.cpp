#include "fdslam/io/indexed_dataset.hpp"

#include <cassert>
#include <cmath>
#include <filesystem>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "fdslam/core/error.hpp"
#include "fdslam/io/image_io.hpp"
#include "fdslam/io/undistort.hpp"

namespace fdslam::io {
namespace {

std::string size_text(const cv::Size& s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

/// Frames with zero valid depth are legal here (a blank frame can happen); the caller decides what to do.
class IndexedDataset final : public Dataset {
 public:
  explicit IndexedDataset(IndexedDatasetSpec spec)
      : spec_(std::move(spec)), undistorter_(spec_.camera, spec_.distortion) {
    for (const auto& f : spec_.frames) has_ground_truth_ = has_ground_truth_ || f.T_world_camera.has_value();
  }

  Layout layout() const override { return spec_.layout; }
  std::size_t size() const override { return spec_.frames.size(); }
  PinholeCamera camera() const override { return spec_.camera; }
  double depth_scale() const override { return spec_.depth_scale; }
  /// True when at least one frame has a pose.
  bool has_ground_truth() const override { return has_ground_truth_; }
  bool colour_registered() const override { return spec_.colour_registered; }
  Distortion distortion() const override { return spec_.distortion; }
  double depth_correction() const override { return spec_.depth_correction; }
  std::string camera_source() const override { return spec_.camera_source; }
  std::string root() const override { return spec_.root; }
  std::vector<std::string> warnings() const override { return spec_.warnings; }
  RgbdFrame frame(std::size_t i) const override;
  double timestamp(std::size_t i) const override {
    assert(i < spec_.frames.size());
    return spec_.frames[i].timestamp;
  }
  std::optional<Pose> ground_truth(std::size_t i) const override {
    assert(i < spec_.frames.size());
    return spec_.frames[i].T_world_camera;
  }

 private:
  IndexedDatasetSpec spec_;
  Undistorter undistorter_;
  bool has_ground_truth_ = false;
};

RgbdFrame IndexedDataset::frame(std::size_t i) const {
  assert(i < spec_.frames.size());
  const FrameRecord& record = spec_.frames[i];
  RgbdFrame out;
  out.index = i;
  out.timestamp = record.timestamp;
  out.colour_path = record.colour_path;
  out.depth_path = record.depth_path;
  out.T_world_camera = record.T_world_camera;
  out.depth = read_depth(record.depth_path, spec_.depth_scale);
  const cv::Size expected(spec_.camera.width, spec_.camera.height);
  if (out.depth.size() != expected)
    throw InputError(record.depth_path + ": depth image is " + size_text(out.depth.size()) +
                     " but the first frame's is " + size_text(expected));
  out.colour = read_colour(record.colour_path);
  if (out.colour.size() != expected) {
    if (!spec_.resize_colour_to_depth)
      throw InputError(record.colour_path + ": colour image is " + size_text(out.colour.size()) +
                       " but its depth image " + record.depth_path + " is " + size_text(expected));
    cv::Mat resized;
    cv::resize(out.colour, resized, expected, 0.0, 0.0, cv::INTER_AREA);
    out.colour = resized;
  }
  out.depth = undistorter_.depth(out.depth);
  out.colour = undistorter_.colour(out.colour);
  if (spec_.depth_correction != 1.0) out.depth *= spec_.depth_correction;
  return out;
}

}  // namespace

void validate_config(const DatasetConfig& config) {
  if (config.depth_scale && !(std::isfinite(*config.depth_scale) && *config.depth_scale > 0.0))
    throw InputError("depth scale " + std::to_string(*config.depth_scale) + " must be a positive number");
  if (config.depth_correction && !(std::isfinite(*config.depth_correction) && *config.depth_correction > 0.0))
    throw InputError("depth correction " + std::to_string(*config.depth_correction) +
                     " must be a positive number");
  if (config.distortion) config.distortion->validate("distortion override");
  if (!(std::isfinite(config.max_time_difference) && config.max_time_difference > 0.0))
    throw InputError("maximum time difference " + std::to_string(config.max_time_difference) +
                     " s must be a positive number");
}

void require_image_file(const std::string& path, const std::string& context) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(context + ": image file " + path + " not found");
}

std::unique_ptr<Dataset> make_indexed_dataset(IndexedDatasetSpec spec, const DatasetConfig& config) {
  assert(!spec.frames.empty());
  validate_config(config);
  if (config.depth_scale) spec.depth_scale = *config.depth_scale;
  if (config.colour_registered) spec.colour_registered = *config.colour_registered;
  if (config.intrinsics) {
    spec.camera = *config.intrinsics;
    spec.camera_source = "intrinsics override";
  }
  if (config.distortion) spec.distortion = *config.distortion;
  if (config.depth_correction) spec.depth_correction = *config.depth_correction;
  spec.distortion.validate(spec.camera_source);
  const cv::Mat first_depth = read_depth(spec.frames.front().depth_path, spec.depth_scale);
  if (spec.camera_fixes_size && !config.intrinsics &&
      (first_depth.cols != spec.camera.width || first_depth.rows != spec.camera.height))
    throw InputError(spec.frames.front().depth_path + ": depth image is " + size_text(first_depth.size()) +
                     ", but the " + spec.camera_source + " is for " + std::to_string(spec.camera.width) +
                     "x" + std::to_string(spec.camera.height) +
                     " images (choose another with --camera-preset)");
  spec.camera.width = first_depth.cols;
  spec.camera.height = first_depth.rows;
  spec.camera.validate(spec.camera_source);
  return std::make_unique<IndexedDataset>(std::move(spec));
}

}  // namespace fdslam::io
