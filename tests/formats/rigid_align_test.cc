// Rigid alignment: known rotations on generated points, and head motion removed from a real take.
#include "formats/rigid_align.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <random>

#include "formats/openface_csv.h"
#include "tests/support/test_data.h"

namespace exvis::formats {
namespace {

Eigen::Matrix3d rotation(double angle, Eigen::Vector3d axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Eigen::Matrix3Xd random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 30.0);
  Eigen::Matrix3Xd p(3, n);
  for (int i = 0; i < n; ++i) p.col(i) = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  return p;
}

// Mean over `points` of each point's standard deviation across frames (mm): how much they move.
double spread(const Frames& frames, const std::vector<int>& points) {
  double total = 0.0;
  for (int i : points) {
    Eigen::MatrixXd p = frames.middleCols(3 * i, 3).cast<double>();
    Eigen::RowVector3d mean = p.colwise().mean();
    total += std::sqrt((p.rowwise() - mean).rowwise().squaredNorm().mean());
  }
  return total / static_cast<double>(points.size());
}

TEST(RigidFit, RecoversKnownRotationTranslationAndScale) {
  const Eigen::Matrix3Xd source = random_points(20, 1);
  const Eigen::Matrix3d r = rotation(0.7, {1, -2, 0.5});
  const Eigen::Vector3d t(10, -4, 1400);
  Eigen::Matrix3Xd target = (1.3 * r * source).colwise() + t;

  StatusOr<RigidTransform> fit = fit_rigid_transform(source, target, true, "points");
  ASSERT_TRUE(fit.ok()) << fit.status().message();
  EXPECT_LT((fit->rotation - r).norm(), 1e-12);
  EXPECT_LT((fit->translation - t).norm(), 1e-9);
  EXPECT_NEAR(fit->scale, 1.3, 1e-12);

  // Without scale: the rotation is still exact (scale does not change the best rotation).
  fit = fit_rigid_transform(source, target, false, "points");
  ASSERT_TRUE(fit.ok());
  EXPECT_LT((fit->rotation - r).norm(), 1e-12);
  EXPECT_EQ(fit->scale, 1.0);
}

TEST(RigidFit, NeverReturnsAReflection) {
  const Eigen::Matrix3Xd source = random_points(30, 2);
  Eigen::Matrix3Xd mirrored = source;
  mirrored.row(0) *= -1.0;  // x -> -x: the best orthogonal map is this reflection
  StatusOr<RigidTransform> fit = fit_rigid_transform(source, mirrored, false, "points");
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit->rotation.determinant(), 1.0, 1e-12);
  EXPECT_LT((fit->rotation.transpose() * fit->rotation - Eigen::Matrix3d::Identity()).norm(),
            1e-12);
  // It does fit worse than the reflection would: a proper rotation cannot mirror.
  double rms = 0.0;
  for (int i = 0; i < 30; ++i) rms += (fit->apply(source.col(i)) - mirrored.col(i)).squaredNorm();
  EXPECT_GT(std::sqrt(rms / 30), 1.0);

  // A planar point set (rank 2) still has a unique rotation.
  Eigen::Matrix3Xd planar = random_points(10, 3);
  planar.row(2).setZero();
  const Eigen::Matrix3d r = rotation(-1.1, {0.3, 0.2, 1});
  fit = fit_rigid_transform(planar, r * planar, false, "planar");
  ASSERT_TRUE(fit.ok()) << fit.status().message();
  EXPECT_LT((fit->rotation - r).norm(), 1e-10);
}

TEST(RigidFit, RefusesCollinearAndTooFewPoints) {
  Eigen::Matrix3Xd line(3, 5);
  for (int i = 0; i < 5; ++i) line.col(i) = Eigen::Vector3d(i, 2.0 * i, -i);
  StatusOr<RigidTransform> fit = fit_rigid_transform(line, line, false, "frame 7");
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.status().code(), ErrorCode::kNumerical);
  EXPECT_EQ(fit.status().message(),
            "frame 7: the fit points are collinear or coincident, so the rotation is undetermined");
  fit = fit_rigid_transform(line.leftCols(2), line.leftCols(2), false, "frame 7");
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.status().message(), "frame 7: a rigid fit needs at least 3 points, got 2");
  fit = fit_rigid_transform(line, line.leftCols(4), false, "frame 7");
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.status().message(), "frame 7: 5 source points but 4 target points");
}

// T frames of a 68-point shape: the "stable" points stay put, the others move (speech), and each
// frame is then posed by a known rotation and translation.
struct PosedFrames {
  Frames frames;
  Frames unposed;  // before posing
  std::vector<Eigen::Matrix3d> rotations;
  std::vector<Eigen::Vector3d> translations;
};

PosedFrames posed_frames(int num_frames, const Eigen::Matrix3Xd& base) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-0.4, 0.4);
  std::normal_distribution<double> shift(0.0, 20.0);
  std::normal_distribution<double> move(0.0, 4.0);
  const int n = static_cast<int>(base.cols());
  std::vector<bool> stable(static_cast<size_t>(n), false);
  for (int i : kOpenFaceStablePoints) stable[static_cast<size_t>(i)] = true;
  PosedFrames out;
  out.frames.resize(num_frames, 3 * n);
  out.unposed.resize(num_frames, 3 * n);
  for (int t = 0; t < num_frames; ++t) {
    const Eigen::Matrix3d r = rotation(angle(rng), {angle(rng), 1.0, angle(rng)});
    const Eigen::Vector3d tr(shift(rng), shift(rng), 1400 + shift(rng));
    out.rotations.push_back(r);
    out.translations.push_back(tr);
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d p = base.col(i);
      if (!stable[static_cast<size_t>(i)]) p += Eigen::Vector3d(move(rng), move(rng), move(rng));
      out.unposed.row(t).segment<3>(3 * i) = p.cast<float>().transpose();
      out.frames.row(t).segment<3>(3 * i) = (r * p + tr).cast<float>().transpose();
    }
  }
  return out;
}

TEST(RigidAlign, UndoesKnownPosesWhenFittingOnStablePoints) {
  const Eigen::Matrix3Xd base = random_points(68, 4);
  const PosedFrames data = posed_frames(40, base);
  Eigen::VectorXf reference(3 * 68);
  for (int i = 0; i < 68; ++i) reference.segment<3>(3 * i) = base.col(i).cast<float>();

  RigidAlignOptions options;
  options.fit_points = kOpenFaceStablePoints;
  StatusOr<RigidAlignment> a = align_to_reference(data.frames, reference, options);
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_EQ(a->transforms.size(), 40u);
  EXPECT_EQ(a->iterations, 0);
  for (int t = 0; t < 40; ++t) {
    // The fitted transform is the inverse of the pose: R^T, -R^T tr.
    const RigidTransform& tf = a->transforms[static_cast<size_t>(t)];
    EXPECT_LT((tf.rotation - data.rotations[static_cast<size_t>(t)].transpose()).norm(), 1e-5);
    EXPECT_LT((tf.translation + tf.rotation * data.translations[static_cast<size_t>(t)]).norm(),
              1e-3);
    EXPECT_LT(a->residual[t], 1e-3);
  }
  // Every point, stable or moving, is back where it was before posing (float precision at 1.4 m).
  EXPECT_LT((a->frames - data.unposed).cwiseAbs().maxCoeff(), 2e-3f);

  // Fitting on all points lets the moving mouth pull the fit: it no longer undoes the pose exactly.
  StatusOr<RigidAlignment> all = align_to_reference(data.frames, reference, {});
  ASSERT_TRUE(all.ok());
  EXPECT_GT((all->frames - data.unposed).cwiseAbs().maxCoeff(), 0.05f);
}

TEST(RigidAlign, GeneralizedProcrustesRemovesPoseAndKeepsFirstFramePose) {
  const Eigen::Matrix3Xd base = random_points(68, 5);
  const PosedFrames data = posed_frames(60, base);
  RigidAlignOptions options;
  options.fit_points = kOpenFaceStablePoints;
  StatusOr<RigidAlignment> a = align_to_mean(data.frames, options);
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_GE(a->iterations, 1);
  EXPECT_LT(a->iterations, 20);
  // The stable points are identical in every unposed frame, so after alignment they coincide.
  EXPECT_LT(spread(a->frames, kOpenFaceStablePoints), 1e-3);
  EXPECT_GT(spread(data.frames, kOpenFaceStablePoints), 10.0);
  // The reference is frame 0's stable shape centred at 0, in frame 0's pose.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i : kOpenFaceStablePoints) centroid += a->reference.segment<3>(3 * i).cast<double>();
  EXPECT_LT(centroid.norm() / 13, 1e-4);
  // Aligning the GPA output's frame 0 to the raw frame 0 needs only a translation.
  StatusOr<RigidAlignment> back =
      align_to_reference(a->frames.topRows(1), data.frames.row(0).transpose(), options);
  ASSERT_TRUE(back.ok());
  EXPECT_LT((back->transforms[0].rotation - Eigen::Matrix3d::Identity()).norm(), 1e-5);
}

TEST(RigidAlign, UniformScaleIsRemovedWithScaleOption) {
  const Eigen::Matrix3Xd base = random_points(68, 6);
  PosedFrames data = posed_frames(20, base);
  for (int t = 0; t < 20; ++t) {
    // Scale each frame about the camera origin by 0.8 - 1.2, as a face moving in depth would look
    // to a tracker with a wrong depth.
    data.frames.row(t) *= static_cast<float>(0.8 + 0.02 * t);
  }
  RigidAlignOptions options;
  options.fit_points = kOpenFaceStablePoints;
  options.with_scale = true;
  StatusOr<RigidAlignment> a = align_to_mean(data.frames, options);
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_LT(spread(a->frames, kOpenFaceStablePoints), 1e-3);
  for (int t = 0; t < 20; ++t) {
    // Relative to frame 0, frame t was enlarged by (0.8 + 0.02 t) / 0.8.
    EXPECT_NEAR(a->transforms[0].scale / a->transforms[static_cast<size_t>(t)].scale,
                (0.8 + 0.02 * t) / 0.8, 1e-5);
  }
  options.with_scale = false;
  StatusOr<RigidAlignment> rigid = align_to_mean(data.frames, options);
  ASSERT_TRUE(rigid.ok());
  EXPECT_GT(spread(rigid->frames, kOpenFaceStablePoints), 0.5);
}

TEST(RigidAlign, RefusesBadInput) {
  Frames frames = Frames::Zero(3, 9);
  RigidAlignOptions options;
  options.fit_points = {0, 1, 5};
  StatusOr<RigidAlignment> a = align_to_mean(frames, options);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(),
            "rigid alignment: fit point 5 is out of range (frames have 3 points)");
  a = align_to_mean(Frames::Zero(2, 10));
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(),
            "rigid alignment: frames have 10 values, expected 3 per point (x, y, z)");
  Frames nan = Frames::Random(4, 12);
  nan(2, 7) = std::numeric_limits<float>::quiet_NaN();
  a = align_to_mean(nan);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(), "rigid alignment: frame 2, point 2 is not finite");
  a = align_to_reference(Frames::Random(4, 12), Eigen::VectorXf::Zero(9));
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(), "rigid alignment: reference has 9 values, frames have 12");
  // Frame 1's fit points on a line: named.
  Frames collinear = Frames::Random(3, 12);
  for (int i = 0; i < 4; ++i) collinear.row(1).segment<3>(3 * i) = Eigen::RowVector3f(i, i, i);
  a = align_to_reference(collinear, collinear.row(0).transpose());
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(),
            "rigid alignment: frame 1: the fit points are collinear or coincident, so the rotation "
            "is undetermined");
}

TEST(RigidAlign, RemovesHeadMotionFromRealTake) {
  auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << testing::missing_data_message();
  StatusOr<OpenFaceTake> take =
      read_openface_csv(*data / "ravdess" / "actor01" / "01-01-03-02-01-01-01.csv");
  ASSERT_TRUE(take.ok()) << take.status().message();
  const Frames& raw = take->sequence.frames;
  RigidAlignOptions options;
  options.fit_points = kOpenFaceStablePoints;
  StatusOr<RigidAlignment> a = align_to_mean(raw, options);
  ASSERT_TRUE(a.ok()) << a.status().message();

  // The happy take moves the head by about 32 mm (RMS of the stable points); aligned, they keep
  // still to about 1.1 mm (tracking noise), and the lips still move (speech is not aligned away).
  const double raw_spread = spread(raw, kOpenFaceStablePoints);
  const double aligned_spread = spread(a->frames, kOpenFaceStablePoints);
  EXPECT_GT(raw_spread, 25.0);
  EXPECT_LT(aligned_spread, 0.05 * raw_spread);
  EXPECT_LT(aligned_spread, 1.5);
  const std::vector<int> lips = {51, 57, 62, 66};
  EXPECT_GT(spread(a->frames, lips), 2.0 * aligned_spread);
  EXPECT_LE(a->iterations, 10);
  EXPECT_LT(a->residual.maxCoeff(), 5.0);

  // A known rotation (25 degrees about a tilted axis) and shift applied to every raw frame is
  // undone by aligning to the same reference: the result matches the first alignment.
  const Eigen::Matrix3d r = rotation(25.0 * M_PI / 180.0, {0.2, 1.0, 0.3});
  const Eigen::Vector3d shift(40.0, -15.0, 200.0);
  std::vector<RigidTransform> moves(static_cast<size_t>(raw.rows()));
  for (RigidTransform& m : moves) {
    m.rotation = r;
    m.translation = shift;
  }
  const Frames moved = apply_transforms(raw, moves);
  StatusOr<RigidAlignment> again = align_to_reference(moved, a->reference, options);
  ASSERT_TRUE(again.ok()) << again.status().message();
  EXPECT_LT((again->frames - a->frames).cwiseAbs().maxCoeff(), 2e-3f);
  for (size_t t = 0; t < moves.size(); ++t) {
    // again = first * move^-1: its rotation is the first rotation times R^T.
    EXPECT_LT((again->transforms[t].rotation - a->transforms[t].rotation * r.transpose()).norm(),
              1e-5);
  }
}

}  // namespace
}  // namespace exvis::formats
