#include <gtest/gtest.h>

#include "fdslam/pipeline/dataset_fit.hpp"

namespace fdslam::pipeline {
namespace {

/// A data set with no frames, colour registered to depth or not.
class EmptyDataset : public io::Dataset {
 public:
  explicit EmptyDataset(bool registered) : registered_(registered) {}
  io::Layout layout() const override { return io::Layout::SevenScenes; }
  std::size_t size() const override { return 0; }
  PinholeCamera camera() const override { return {}; }
  double depth_scale() const override { return 1000.0; }
  bool has_ground_truth() const override { return false; }
  bool colour_registered() const override { return registered_; }
  RgbdFrame frame(std::size_t) const override { return {}; }
  std::string root() const override { return "data/kitchen"; }

 private:
  bool registered_;
};

TEST(DatasetFit, ColourNotRegisteredToDepthDropsThePhotometricTermAndSaysSo) {
  const PipelineConfig asked;
  ASSERT_GT(asked.tracker.photometric_weight, 0.0);
  const DatasetFit registered = fit_to_dataset(asked, EmptyDataset(true));
  EXPECT_EQ(registered.config.tracker.photometric_weight, asked.tracker.photometric_weight);
  EXPECT_TRUE(registered.info.empty() && registered.warning.empty());

  const DatasetFit fit = fit_to_dataset(asked, EmptyDataset(false));
  EXPECT_EQ(fit.config.tracker.photometric_weight, 0.0);
  EXPECT_EQ(fit.config.tracker.geometric_weight, asked.tracker.geometric_weight);
  EXPECT_NE(fit.info.find("data/kitchen: colour is not registered to depth (7scenes layout)"),
            std::string::npos)
      << fit.info;
  EXPECT_TRUE(fit.warning.empty());
}

TEST(DatasetFit, PhotometricOnlyTrackingIsKeptWithAWarning) {
  PipelineConfig asked;
  asked.tracker.geometric_weight = 0.0;
  const DatasetFit fit = fit_to_dataset(asked, EmptyDataset(false));
  EXPECT_EQ(fit.config.tracker.photometric_weight, asked.tracker.photometric_weight);
  EXPECT_TRUE(fit.info.empty());
  EXPECT_NE(fit.warning.find("tracking is photometric only"), std::string::npos) << fit.warning;
}

}  // namespace
}  // namespace fdslam::pipeline
