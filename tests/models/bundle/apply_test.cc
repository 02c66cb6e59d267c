// apply_bundle: the transform of a sequence as captured, with its head pose kept.
#include "models/bundle/apply.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "formats/rigid_align.h"
#include "models/synthetic/corpus.h"
#include "tests/support/synthetic_models.h"

namespace exvis::bundle {
namespace {

struct Trained {
  const synthetic::Corpus& corpus;
  Bundle bundle;
};

// The happy model of the test support as a bundle (no reference pose).
Trained trained() {
  const testing::HappyModel& h = testing::happy_model();
  Trained t{h.corpus, {}};
  t.bundle.model = h.model;
  t.bundle.topology = h.corpus.face.topology;
  return t;
}

// A rotation of ~17 degrees about a tilted axis and a shift: a head turned and moved.
formats::RigidTransform head_motion() {
  formats::RigidTransform t;
  t.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
  t.translation = Eigen::Vector3d(12.0, -5.0, 30.0);
  return t;
}

TEST(ApplyBundle, IsTheModelTransformAndIntensityBlendsLinearly) {
  const Trained t = trained();
  const Sequence& neutral = t.corpus.takes[6].sequence;
  StatusOr<Frames> direct =
      expression::transform_frames(t.bundle.model, neutral.frames, expression::TransformMode::kLevel);
  ASSERT_TRUE(direct.ok());
  ApplyOptions options;
  StatusOr<Sequence> full = apply_bundle(t.bundle, "happy.bundle", neutral, options);
  ASSERT_TRUE(full.ok()) << full.status().message();
  EXPECT_EQ(full->frames, *direct);
  EXPECT_EQ(full->topology.triangles, neutral.topology.triangles);
  EXPECT_EQ(full->name, neutral.name + " (happy)");
  options.intensity = 0.0;
  StatusOr<Sequence> none = apply_bundle(t.bundle, "happy.bundle", neutral, options);
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(none->frames, neutral.frames);
  options.intensity = 0.5;
  StatusOr<Sequence> half = apply_bundle(t.bundle, "happy.bundle", neutral, options);
  ASSERT_TRUE(half.ok());
  EXPECT_LT((half->frames - 0.5f * (neutral.frames + *direct)).cwiseAbs().maxCoeff(), 1e-4);
  options.intensity = 2.5;
  StatusOr<Sequence> bad = apply_bundle(t.bundle, "happy.bundle", neutral, options);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("intensity must be in [0, 2], got 2.5"), std::string::npos);
}

// With a reference pose in the bundle, a turned and moved head gets the same expression change,
// turned and moved with it.
TEST(ApplyBundle, KeepsTheHeadPoseOfTheInput) {
  Trained t = trained();
  const Sequence& neutral = t.corpus.takes[6].sequence;
  t.bundle.alignment.reference = t.bundle.model.shape.mean;
  const formats::RigidTransform motion = head_motion();
  Sequence moved = neutral;
  moved.frames = formats::apply_transforms(neutral.frames,
                                           std::vector<formats::RigidTransform>(neutral.frames.rows(), motion));
  StatusOr<Sequence> out = apply_bundle(t.bundle, "happy.bundle", moved, {});
  ASSERT_TRUE(out.ok()) << out.status().message();
  StatusOr<Sequence> still = apply_bundle(t.bundle, "happy.bundle", neutral, {});
  ASSERT_TRUE(still.ok());
  const Frames expected = formats::apply_transforms(
      still->frames, std::vector<formats::RigidTransform>(neutral.frames.rows(), motion));
  // mm; the fits of the moved and the unmoved frames to the reference agree to rounding.
  EXPECT_LT((out->frames - expected).cwiseAbs().maxCoeff(), 0.02);
  // The frames in the bundle's pose undo the motion.
  StatusOr<Frames> posed = frames_in_bundle_pose(t.bundle, moved);
  StatusOr<Frames> posed_still = frames_in_bundle_pose(t.bundle, neutral);
  ASSERT_TRUE(posed.ok() && posed_still.ok());
  EXPECT_LT((*posed - *posed_still).cwiseAbs().maxCoeff(), 0.02);
}

TEST(ApplyBundle, MismatchedOrEmptyInputIsNamed) {
  const Trained t = trained();
  Sequence narrow;
  narrow.name = "take.npy";
  narrow.frames = t.corpus.takes[0].sequence.frames.leftCols(30);
  StatusOr<Sequence> out = apply_bundle(t.bundle, "happy.bundle", narrow, {});
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.status().message().find("take.npy"), std::string::npos) << out.status().message();
  EXPECT_NE(out.status().message().find("happy.bundle"), std::string::npos) << out.status().message();
}

}  // namespace
}  // namespace exvis::bundle
