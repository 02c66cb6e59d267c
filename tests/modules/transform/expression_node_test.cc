// Tests of transform.expression with a bundle trained by `exvis train` on the real RAVDESS
// happy pairs: the transform in the bundle's reference pose, the head motion kept, modes, and
// bundles that do not fit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>

#include <Eigen/Geometry>

#include "base/file_util.h"
#include "base/npy.h"
#include "base/sequence.h"
#include "formats/openface_csv.h"
#include "formats/rigid_align.h"
#include "models/bundle/bundle.h"
#include "models/expression/expression_model.h"
#include "tests/modules/support/graphs.h"
#include "tests/support/test_data.h"

namespace exvis::transform {
namespace {

namespace fs = std::filesystem;

class ExpressionNodeTest : public ::testing::Test {
 protected:
  // One bundle for the whole suite: trained once, by the exvis program, into a temporary folder.
  static void SetUpTestSuite() {
    if (!exvis::testing::shared_data_dir()) return;
    dir_ = new exvis::testing::TempDir();
    bundle_ = dir_->path() / "happy.bundle";
    const std::string command = std::string(EXVIS_BINARY) + " train '" + EXVIS_SOURCE_DIR +
                                "/configs/ravdess_actor01.yaml' -e happy -o '" + bundle_.string() +
                                "' > '" + (dir_->path() / "train.log").string() + "' 2>&1";
    trained_ = std::system(command.c_str()) == 0;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    data_ = exvis::testing::shared_data_dir();
    if (!data_) GTEST_SKIP() << exvis::testing::missing_data_message();
    StatusOr<std::string> log = read_file(dir_->path() / "train.log");
    ASSERT_TRUE(trained_) << "exvis train failed: " << (log.ok() ? *log : "");
  }

  fs::path take(const std::string& name) const {
    return *data_ / "ravdess" / "actor01" / (name + ".csv");
  }
  std::string graph(const fs::path& csv, const std::string& params,
                    const std::optional<fs::path>& bundle = std::nullopt) const {
    return "nodes:\n"
           "  - {id: neutral, type: source.openface_csv, params: {path: " + csv.string() + "}}\n"
           "  - id: happy\n"
           "    type: transform.expression\n"
           "    inputs: {sequence: neutral.sequence}\n"
           "    params: {bundle: " + bundle.value_or(bundle_).string() + params + "}\n";
  }

  static exvis::testing::TempDir* dir_;
  static fs::path bundle_;
  static bool trained_;
  std::optional<fs::path> data_;
};

exvis::testing::TempDir* ExpressionNodeTest::dir_ = nullptr;
fs::path ExpressionNodeTest::bundle_;
bool ExpressionNodeTest::trained_ = false;

Eigen::Matrix3Xd stable_points(const Frames& frames, int t) {
  Eigen::Matrix3Xd p(3, static_cast<Eigen::Index>(formats::kOpenFaceStablePoints.size()));
  for (size_t k = 0; k < formats::kOpenFaceStablePoints.size(); ++k) {
    const int i = formats::kOpenFaceStablePoints[k];
    p.col(static_cast<Eigen::Index>(k)) = frames.row(t).segment(3 * i, 3).transpose().cast<double>();
  }
  return p;
}

double angle_degrees(const Eigen::Matrix3d& rotation) {
  return Eigen::AngleAxisd(rotation).angle() * 180.0 / M_PI;
}

TEST(ExpressionNode, Contract) {
  pipeline::Registry registry = exvis::testing::linked_registry();
  const pipeline::NodeInfo* info = registry.find("transform.expression");
  ASSERT_NE(info, nullptr);
  const pipeline::Contract& c = info->contract;
  ASSERT_EQ(c.inputs().size(), 1u);
  EXPECT_EQ(c.inputs()[0].type.name, "sequence");
  ASSERT_EQ(c.outputs().size(), 2u);
  EXPECT_EQ(c.outputs()[0].name, "sequence");
  EXPECT_EQ(c.outputs()[1].name, "bundle");
  EXPECT_EQ(c.outputs()[1].type.name, "expression_bundle");
  EXPECT_TRUE(c.params()[static_cast<size_t>(c.find_param("bundle"))].required);
  EXPECT_EQ(c.params()[static_cast<size_t>(c.find_param("mode"))].summary(),
            "one of default|paper|level|offset|level-dyn, default default");
  EXPECT_EQ(c.params()[static_cast<size_t>(c.find_param("reconstruction"))].summary(),
            "one of residual|model, default residual");
}

// The node's output is the bundle's transform done in the bundle's reference pose and moved
// back frame by frame; the head motion of the input survives, the face changes.
TEST_F(ExpressionNodeTest, TransformsInTheReferencePoseAndKeepsTheHeadMotion) {
  exvis::testing::TempDir dir;
  pipeline::Registry registry = exvis::testing::linked_registry();
  const fs::path csv = take("01-01-01-01-02-01-01");
  StatusOr<pipeline::Outputs> outputs = exvis::testing::run_yaml(dir / "graph.yaml", graph(csv, ""), registry);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  const auto input = outputs->get<Sequence>("neutral.sequence");
  const auto output = outputs->get<Sequence>("happy.sequence");
  ASSERT_NE(output, nullptr);
  ASSERT_EQ(output->num_frames(), input->num_frames());
  ASSERT_EQ(output->frames.cols(), 204);
  EXPECT_EQ(output->frame_rate, input->frame_rate);

  // The same through the libraries, with the inverse fit written out: p = R^T (q - c) / s.
  StatusOr<bundle::Bundle> bundle = bundle::load_bundle(bundle_);
  ASSERT_TRUE(bundle.ok()) << bundle.status().message();
  ASSERT_FALSE(bundle->alignment.empty());  // landmark bundles carry a reference pose
  EXPECT_EQ(bundle->default_mode, expression::TransformMode::kLevel);
  formats::RigidAlignOptions options;
  options.fit_points = bundle->alignment.fit_points;
  options.with_scale = bundle->alignment.with_scale;
  StatusOr<formats::RigidAlignment> aligned =
      formats::align_to_reference(input->frames, bundle->alignment.reference, options);
  ASSERT_TRUE(aligned.ok());
  StatusOr<Frames> transformed = expression::transform_frames(bundle->model, aligned->frames,
                                                              expression::TransformMode::kLevel);
  ASSERT_TRUE(transformed.ok());
  Frames expected(transformed->rows(), transformed->cols());
  for (Eigen::Index t = 0; t < expected.rows(); ++t) {
    const formats::RigidTransform& fit = aligned->transforms[static_cast<size_t>(t)];
    for (Eigen::Index i = 0; i < 68; ++i) {
      const Eigen::Vector3d q = transformed->row(t).segment(3 * i, 3).transpose().cast<double>();
      expected.row(t).segment(3 * i, 3) =
          (fit.rotation.transpose() * (q - fit.translation) / fit.scale).transpose().cast<float>();
    }
  }
  EXPECT_LT((output->frames - expected).cwiseAbs().maxCoeff(), 1e-3);  // mm

  // Head motion: the input turns by several degrees over the take (its fits to the reference
  // differ), the output sits on the input's pose in every frame.
  double head_turn = 0.0;
  for (const formats::RigidTransform& fit : aligned->transforms) {
    head_turn = std::max(head_turn, angle_degrees(fit.rotation * aligned->transforms[0].rotation.transpose()));
  }
  EXPECT_GT(head_turn, 2.0);
  for (int t = 0; t < output->num_frames(); ++t) {
    StatusOr<formats::RigidTransform> fit = formats::fit_rigid_transform(
        stable_points(output->frames, t), stable_points(input->frames, t), false, "frame");
    ASSERT_TRUE(fit.ok());
    EXPECT_LT(angle_degrees(fit->rotation), 1.0) << "frame " << t;
    EXPECT_LT(fit->translation.norm(), 2.0) << "frame " << t;  // mm
  }
  // The face did change: the mouth corners (48, 54) move by millimetres on average.
  double moved = 0.0;
  for (int t = 0; t < output->num_frames(); ++t) {
    for (int i : {48, 54}) {
      moved += (output->frames.row(t).segment(3 * i, 3) - input->frames.row(t).segment(3 * i, 3)).norm();
    }
  }
  EXPECT_GT(moved / (2.0 * output->num_frames()), 1.0);
}

TEST_F(ExpressionNodeTest, DefaultModeIsTheBundlesAndModesDiffer) {
  exvis::testing::TempDir dir;
  pipeline::Registry registry = exvis::testing::linked_registry();
  const fs::path csv = take("01-01-01-01-01-02-01");
  auto frames = [&](const std::string& params) -> Frames {
    StatusOr<pipeline::Outputs> outputs =
        exvis::testing::run_yaml(dir / "graph.yaml", graph(csv, params), registry);
    EXPECT_TRUE(outputs.ok()) << outputs.status().message();
    return outputs.ok() ? outputs->get<Sequence>("happy.sequence")->frames : Frames();
  };
  const Frames by_default = frames("");
  const Frames level = frames(", mode: level");
  const Frames paper = frames(", mode: paper");
  const Frames model = frames(", mode: level, reconstruction: model");
  EXPECT_EQ(by_default, level);
  EXPECT_GT((paper - level).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_GT((model - level).cwiseAbs().maxCoeff(), 0.01);
}

TEST_F(ExpressionNodeTest, BundlesThatDoNotFitAreErrors) {
  exvis::testing::TempDir dir;
  pipeline::Registry registry = exvis::testing::linked_registry();
  // 10 points a frame for a 68-landmark bundle.
  ASSERT_TRUE(npy::write_matrix(dir / "ten.npy", Frames::Ones(5, 30)).ok());
  const std::string yaml =
      "nodes:\n"
      "  - {id: neutral, type: source.npy, params: {path: ten.npy, frame_rate: 30}}\n"
      "  - id: happy\n"
      "    type: transform.expression\n"
      "    inputs: {sequence: neutral.sequence}\n"
      "    params: {bundle: " + bundle_.string() + "}\n";
  EXPECT_EQ(exvis::testing::run_error(dir / "graph.yaml", yaml, registry),
            (dir / "graph.yaml").string() + ":3:5: node 'happy' (transform.expression): " +
                bundle_.string() + ": the shape model has 204 values per frame (68 points), " +
                "the sequence '" + (dir / "ten.npy").string() + "' has 30");

  // A bundle folder that is not there fails validation, before anything runs.
  const std::string missing = (dir / "sad.bundle").string();
  const fs::path csv = take("01-01-01-01-01-02-01");
  StatusOr<pipeline::Graph> graph_status =
      exvis::testing::load_yaml(dir / "graph.yaml", graph(csv, "", dir / "sad.bundle"), registry);
  ASSERT_FALSE(graph_status.ok());
  EXPECT_EQ(graph_status.status().message(),
            (dir / "graph.yaml").string() + ":3:5: node 'happy' (transform.expression): no bundle at '" +
                missing + "' (expected a folder with bundle.yaml)");

  // An empty bundle.yaml.
  fs::create_directories(dir / "empty.bundle");
  ASSERT_TRUE(write_file_atomically(dir / "empty.bundle" / "bundle.yaml", "").ok());
  graph_status =
      exvis::testing::load_yaml(dir / "graph.yaml", graph(csv, "", dir / "empty.bundle"), registry);
  ASSERT_FALSE(graph_status.ok());
  EXPECT_NE(graph_status.status().message().find((dir / "empty.bundle" / "bundle.yaml").string()),
            std::string::npos)
      << graph_status.status().message();
}

}  // namespace
}  // namespace exvis::transform
