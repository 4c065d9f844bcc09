#pragma once
// Training and evaluation data for the place-recognition descriptors (FD-SLAM's recipe): every
// `frames_per_fragment` consecutive frames of a sequence with ground truth are fused into a small TSDF in the
// frame of their first camera, its zero-level cloud is kept with the fragment's ground-truth pose, and every
// two fragments of a sequence get their co-visibility (covisibility.hpp) both ways, from which the training
// draws positives (shares view) and negatives.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "fdslam/core/types.hpp"
#include "fdslam/eval/covisibility.hpp"
#include "fdslam/io/dataset.hpp"
#include "fdslam/map/tsdf_config.hpp"
#include "fdslam/place/point_cloud.hpp"
#include "fdslam/training/training.hpp"

namespace fdslam::eval {

/// The fragments' volumes are TsdfVolumes of a given TsdfConfig (fdslam's: pipeline.tsdf); their overlaps
/// use a given CovisibilityConfig (fdslam's: the relocalisation benchmark's, eval.reloc.covisibility).
struct FragmentConfig {
  std::size_t frames_per_fragment = 50;  ///< frames fused per fragment (FD-SLAM: 50)
  place::CloudConfig cloud;              ///< the fragments' clouds

  /// Throws InputError naming `what` and the field for values that cannot work.
  void validate(const std::string& what) const;
};

struct Fragment {
  std::string sequence;         ///< the sequence's name (as given)
  std::size_t first_frame = 0;  ///< frames [first_frame, last_frame] fused
  std::size_t last_frame = 0;
  std::size_t middle_frame = 0;  ///< the frame its co-visibility is computed from
  Pose T_world_fragment;         ///< ground truth of the first frame: the cloud's frame
  std::string cloud_file;        ///< relative to the data set's folder (binary PLY: points, colours, normals)
  std::size_t points = 0;
};

/// Overlap of two fragments of one sequence (indices into the fragment list, a < b): the co-visible fraction
/// of a's middle frame seen from b's, and of b's seen from a's.
struct FragmentOverlap {
  std::size_t a = 0, b = 0;
  double a_in_b = 0.0, b_in_a = 0.0;
};

struct FragmentDataset {
  std::vector<Fragment> fragments;
  std::vector<FragmentOverlap> overlaps;  ///< every pair of fragments of the same sequence
  std::vector<std::string> skipped;       ///< fragments left out, each with the reason
};

/// Called with (sequence name, fragments done, fragments in that sequence).
using FragmentProgress = std::function<void(const std::string&, std::size_t, std::size_t)>;

/// Adds `dataset`'s fragments (named `name`) to `out`, writing their clouds under out_dir/clouds/. Frames
/// without ground truth end a fragment early; fragments whose cloud is too small are skipped with a reason.
/// Throws InputError when the data set has no ground truth or a file cannot be written.
struct FragmentSettings {
  FragmentConfig fragments;
  map::TsdfConfig tsdf;
  CovisibilityConfig covisibility;
};
void add_fragments(const io::Dataset& dataset, const std::string& name, const std::string& out_dir,
                   const FragmentSettings& settings, FragmentDataset& out,
                   const FragmentProgress& progress = {});

/// Writes out_dir/index.json: the settings, the fragments and the overlaps. Throws InputError on write
/// errors.
void write_index(const std::string& out_dir, const FragmentSettings& settings, const FragmentDataset& data);

/// Reads data sets written by write_index (each a folder with index.json and clouds/) into one training
/// set: clouds with their poses, sequences numbered across all folders, and the overlaps. Throws InputError
/// naming the file for a missing or malformed index or cloud, or a cloud without colours.
place::TrainingSet load_training_set(const std::vector<std::string>& folders);

}  // namespace fdslam::eval
