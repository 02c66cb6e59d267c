// Rigid (Procrustes) alignment of face frames: removes head pose before shape modelling.
//
// Each frame's points p are mapped to s R p + t (rotation R with det +1, translation t, optional
// uniform scale s) to best fit a reference shape in the least-squares sense (Kabsch / Umeyama
// 1991, via a 3x3 SVD with the reflection case fixed). The fit may use a subset of the points
// (those that do not move with speech, e.g. kOpenFaceStablePoints) while every point is moved.
// The reference is given, or built by generalized Procrustes analysis: the mean of the aligned
// frames, iterated until it stops changing.
//
// Example:
//   RigidAlignOptions options;
//   options.fit_points = kOpenFaceStablePoints;
//   StatusOr<RigidAlignment> a = align_to_mean(take.sequence.frames, options);
//   a->frames;  // T x 3n, head pose removed, in the pose of the first frame, centred at 0
#pragma once

#include <Eigen/Core>
#include <vector>

#include "base/npy.h"
#include "base/status.h"

namespace exvis::formats {

// Points of the 68-point scheme that move least with speech and expression: nose bridge 27-30,
// nose base 31-35, eye corners 36, 39, 42, 45.
inline const std::vector<int> kOpenFaceStablePoints = {27, 28, 29, 30, 31, 32, 33,
                                                       34, 35, 36, 39, 42, 45};

// aligned = scale * rotation * p + translation, for each point p of a frame.
struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const {
    return scale * (rotation * p) + translation;
  }
};

struct RigidAlignOptions {
  bool with_scale = false;      // also fit a uniform scale (Umeyama); else rotation + translation
  std::vector<int> fit_points;  // point indices the fit uses; empty = all points
  int max_iterations = 50;      // generalized Procrustes: rounds of (align all, take the mean)
  double tolerance = 1e-9;      // stop when the mean moves by less than this (RMS over the fit
                                // points, relative to their RMS distance from their centroid)
};

struct RigidAlignment {
  Frames frames;                           // T x 3n, every point moved by its frame's transform
  std::vector<RigidTransform> transforms;  // one per frame: input frame -> reference
  Eigen::VectorXf reference;               // 3n: the reference shape the frames were fitted to
  Eigen::VectorXd residual;                // T: RMS distance to the reference over the fit points
  int iterations = 0;  // generalized Procrustes rounds (0 with a given reference)
};

// The transform that best maps `source` onto `target` (3 x m, column = point, m >= 3, not all on
// one line). `name` says whose points these are in messages ("frame 12").
StatusOr<RigidTransform> fit_rigid_transform(const Eigen::Ref<const Eigen::Matrix3Xd>& source,
                                             const Eigen::Ref<const Eigen::Matrix3Xd>& target,
                                             bool with_scale, const std::string& name);

// Aligns every frame (T x 3n) to `reference` (3n).
StatusOr<RigidAlignment> align_to_reference(const Eigen::Ref<const Frames>& frames,
                                            const Eigen::Ref<const Eigen::VectorXf>& reference,
                                            const RigidAlignOptions& options = {});

// Generalized Procrustes: the reference starts as the first frame and becomes the mean of the
// aligned frames, re-posed onto the first frame (so the result keeps its orientation) and centred
// so that the fit points' centroid is at 0; with scale, its size stays the first frame's.
StatusOr<RigidAlignment> align_to_mean(const Eigen::Ref<const Frames>& frames,
                                       const RigidAlignOptions& options = {});

// The transform that undoes `t`: t maps p to s R p + c, its inverse q to (1/s) R^T (q - c).
RigidTransform inverse_of(const RigidTransform& t);

// Applies one transform per frame to every point: T x 3n in, T x 3n out.
Frames apply_transforms(const Eigen::Ref<const Frames>& frames,
                        const std::vector<RigidTransform>& transforms);

}  // namespace exvis::formats
