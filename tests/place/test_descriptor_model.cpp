#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fdslam/core/error.hpp"
#include "fdslam/core/se3.hpp"
#include "fdslam/place/descriptor_model.hpp"
#include "fdslam/place/internal/descriptor_net.hpp"
#include "place/place_test_util.hpp"
#include "test_data.hpp"

namespace fdslam::place {
namespace {

using map::testing::AnalyticScene;

/// The sphere-and-plane scene's cloud with varying colour: ~1000 points.
ColouredCloud scene_cloud() {
  CloudConfig config;
  config.max_points = 1024;
  config.min_leaf = 0.01;
  const auto volume =
      testing::fused_scene(AnalyticScene{}, {Vec3(0.0, 0.0, 0.0), Vec3(0.2, 0.05, 0.0)}, true);
  return extract_cloud(volume, config).cloud;
}

NetConfig small_net() {
  NetConfig c;
  c.keypoints = 64;
  c.nms_radius = 0.05f;
  return c;
}

TEST(DescriptorModel, OutputsHaveTheirShapesAndUnitLength) {
  const ColouredCloud cloud = scene_cloud();
  ASSERT_GT(cloud.size(), 500u);
  const DescriptorModel model(small_net());
  const CloudDescriptors d = model.describe(cloud);
  ASSERT_EQ(d.keypoints.size(), 64u);
  EXPECT_EQ(d.local.rows(), 64);
  EXPECT_EQ(d.local.cols(), 128);
  EXPECT_EQ(d.saliency.size(), 64u);
  ASSERT_EQ(d.global.size(), 256);
  EXPECT_NEAR(d.global.norm(), 1.0f, 1e-5f);
  for (int i = 0; i < d.local.rows(); ++i) EXPECT_NEAR(d.local.row(i).norm(), 1.0f, 1e-5f);
  for (std::size_t i = 0; i < d.saliency.size(); ++i) {
    EXPECT_GT(d.saliency[i], 0.0f);
    EXPECT_LT(d.saliency[i], 1.0f);
    if (i > 0) {
      EXPECT_LE(d.saliency[i], d.saliency[i - 1]);
    }
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE((d.keypoints[i] - d.keypoints[j]).norm(), 0.05f);
  }
  // The default network: about 1.3 M weights (5.3 MB as float32; a shipped model may take 10 MB).
  EXPECT_LT(DescriptorModel().parameter_count(), 2'500'000u);
}

// The network sees points relative to their centroid, so a translation changes its input only by float
// rounding (~5e-7 m here). On the leaf lattice many neighbours are equally far and many untrained saliencies
// nearly equal, so rounding reorders some of them: the keypoints and the descriptor move a little.
TEST(DescriptorModel, TranslatingTheCloudChangesAlmostNothing) {
  const ColouredCloud cloud = scene_cloud();
  const DescriptorModel model(small_net());
  Pose T = Pose::Identity();
  T.translation() = Vec3(3.0, -2.0, 5.0);
  const CloudDescriptors a = model.describe(cloud), b = model.describe(transformed(cloud, T));
  EXPECT_LT((a.global - b.global).norm(), 0.02f);  // measured 0.003; unit vectors, so at most 2
  std::size_t same = 0;
  for (const Vec3f& p : a.keypoints)
    for (const Vec3f& q : b.keypoints) same += (p + Vec3f(3.0f, -2.0f, 5.0f) - q).norm() < 1e-3f;
  EXPECT_GE(same, a.keypoints.size() * 3 / 4) << "of " << a.keypoints.size();
}

TEST(DescriptorModel, SavedAndLoadedGivesTheSameOutputs) {
  fdslam::testing::TempDir tmp;
  const ColouredCloud cloud = scene_cloud();
  const DescriptorModel model(small_net(), 42);
  model.save(tmp / "m.pt");
  const DescriptorModel loaded = DescriptorModel::load(tmp / "m.pt");
  EXPECT_EQ(loaded.config(), model.config());
  const CloudDescriptors a = model.describe(cloud), b = loaded.describe(cloud);
  EXPECT_EQ(a.global, b.global);
  EXPECT_EQ(a.local, b.local);
  // Another seed is another network.
  EXPECT_GT((DescriptorModel(small_net(), 43).describe(cloud).global - a.global).norm(), 1e-3f);
}

TEST(DescriptorModel, BadModelFilesAreNamedWithTheirProblem) {
  fdslam::testing::TempDir tmp;
  const auto message = [](const std::string& path) {
    try {
      DescriptorModel::load(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(tmp / "none.pt").find("not found"), std::string::npos);

  DescriptorModel(small_net()).save(tmp / "m.pt");
  const auto size = std::filesystem::file_size(tmp / "m.pt");
  std::filesystem::copy_file(tmp / "m.pt", tmp / "cut.pt");
  std::filesystem::resize_file(tmp / "cut.pt", size / 2);
  EXPECT_NE(message(tmp / "cut.pt").find("cut.pt: not a readable model file"), std::string::npos)
      << message(tmp / "cut.pt");

  // Another format version, and a tensor whose shape does not match the configuration.
  const auto rewrite = [&](const std::string& out, std::int64_t version, bool bad_shape) {
    torch::serialize::OutputArchive a;
    a.write(internal::kVersionKey, torch::tensor({version}, torch::kInt64));
    const internal::DescriptorNet net(small_net());
    a.write(internal::kConfigKey, internal::config_tensor(small_net()));
    for (const auto& p : net->named_parameters())
      a.write(internal::archive_key(p.key()),
              bad_shape && p.key() == "local.head.weight" ? torch::zeros({64, 128}) : p.value());
    for (const auto& b : net->named_buffers()) a.write(internal::archive_key(b.key()), b.value(), true);
    a.save_to(out);
  };
  rewrite(tmp / "v9.pt", 9, false);
  EXPECT_NE(message(tmp / "v9.pt").find("format version 9, this build reads version 2"), std::string::npos)
      << message(tmp / "v9.pt");
  rewrite(tmp / "shape.pt", 2, true);
  EXPECT_NE(message(tmp / "shape.pt")
                .find("'local.head.weight' has shape (64, 128), the network expects (128, 128)"),
            std::string::npos)
      << message(tmp / "shape.pt");
  rewrite(tmp / "ok.pt", 2, false);
  EXPECT_EQ(message(tmp / "ok.pt"), "no error");

  std::ofstream(tmp / "text.pt") << "not a model\n";
  EXPECT_NE(message(tmp / "text.pt").find("not a readable model file"), std::string::npos);
}

// The measured alternatives (docs/records/place/README.md): the seed's 1x1 local branch and a global branch over
// every point. Each keeps the outputs' shapes, has its own tensors, and survives a save and load.
TEST(DescriptorModel, TheVariantsBuildDescribeAndRoundTrip) {
  fdslam::testing::TempDir tmp;
  const ColouredCloud cloud = scene_cloud();
  NetConfig pointwise = small_net(), every = small_net();
  pointwise.neighbourhood_local = false;
  every.global_on_keypoints = false;
  for (const NetConfig& c : {pointwise, every}) {
    const DescriptorModel model(c, 5);
    const CloudDescriptors d = model.describe(cloud);
    ASSERT_EQ(d.keypoints.size(), 64u);
    ASSERT_EQ(d.global.size(), 256);
    EXPECT_NEAR(d.global.norm(), 1.0f, 1e-5f);
    for (int i = 0; i < d.local.rows(); ++i) EXPECT_NEAR(d.local.row(i).norm(), 1.0f, 1e-5f);
    model.save(tmp / "v.pt");
    const DescriptorModel loaded = DescriptorModel::load(tmp / "v.pt");
    EXPECT_EQ(loaded.config(), c);
    EXPECT_EQ(loaded.describe(cloud).global, d.global);
  }
  // The 1x1 branch has no flex-convolution; its descriptor of a point ignores the neighbours.
  EXPECT_LT(DescriptorModel(pointwise).parameter_count(), DescriptorModel(small_net()).parameter_count());
  // Same weights (seed 5), other points into the global branch: another global descriptor.
  const CloudDescriptors a = DescriptorModel(small_net(), 5).describe(cloud),
                         b = DescriptorModel(every, 5).describe(cloud);
  EXPECT_EQ(a.local, b.local);
  EXPECT_GT((a.global - b.global).norm(), 1e-3f);
}

// A file written before the variant switches holds a 10-entry configuration: it reads as the defaults.
TEST(DescriptorModel, ReadsTheConfigurationOfOlderFiles) {
  fdslam::testing::TempDir tmp;
  const internal::DescriptorNet net(small_net());
  torch::serialize::OutputArchive a;
  a.write(internal::kVersionKey, torch::tensor({DescriptorModel::kFormatVersion}, torch::kInt64));
  a.write(internal::kConfigKey, internal::config_tensor(small_net()).narrow(0, 0, 10).clone());
  for (const auto& p : net->named_parameters()) a.write(internal::archive_key(p.key()), p.value());
  for (const auto& b : net->named_buffers()) a.write(internal::archive_key(b.key()), b.value(), true);
  a.save_to(tmp / "old.pt");
  EXPECT_EQ(DescriptorModel::load(tmp / "old.pt").config(), small_net());
}

TEST(DescriptorModel, RejectsCloudsSmallerThanTheNeighbourhood) {
  ColouredCloud c;
  for (int i = 0; i < 5; ++i) {
    c.points.push_back(Vec3f(float(i), 0, 0));
    c.colours.push_back(Vec3f::Zero());
    c.normals.push_back(Vec3f::UnitZ());
  }
  EXPECT_THROW(DescriptorModel(small_net()).describe(c), InputError);
}

}  // namespace
}  // namespace fdslam::place
