// Rigid alignment: Kabsch / Umeyama fits and generalized Procrustes analysis.
#include "formats/rigid_align.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <string>

#include "formats/text_scan.h"

namespace exvis::formats {
namespace {

// Umeyama (1991): with centroids mu_s, mu_t and Sigma = 1/m sum (t_i - mu_t)(s_i - mu_s)^T = U D
// V^T, R = U S V^T with S = diag(1, 1, sign(det U det V)) (a reflection is never returned), c =
// tr(D S) / var_s, t = mu_t - c R mu_s. `source(i)` and `target(i)` give point i; the accessors let
// frames be read in place, without copying the fit points out.
enum class FitOutcome { kOk, kTooFew, kDegenerate };

template <typename Source, typename Target>
FitOutcome fit_core(int m, Source source, Target target, bool with_scale, RigidTransform& out,
                    double* rms) {
  if (m < 3) return FitOutcome::kTooFew;
  Eigen::Vector3d mu_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d mu_t = Eigen::Vector3d::Zero();
  for (int i = 0; i < m; ++i) {
    mu_s += source(i);
    mu_t += target(i);
  }
  mu_s /= m;
  mu_t /= m;
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
  double var_s = 0.0;
  for (int i = 0; i < m; ++i) {
    const Eigen::Vector3d s = source(i) - mu_s;
    sigma.noalias() += (target(i) - mu_t) * s.transpose();
    var_s += s.squaredNorm();
  }
  sigma /= m;
  var_s /= m;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  // Rank below 2: the points lie on a line (or one spot), and a rotation about it is free.
  if (!(d[0] > 0.0) || d[1] <= 1e-12 * d[0] || !(var_s > 0.0)) return FitOutcome::kDegenerate;
  Eigen::Vector3d signs(1.0, 1.0, 1.0);
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) signs[2] = -1.0;
  out.rotation = svd.matrixU() * signs.asDiagonal() * svd.matrixV().transpose();
  out.scale = with_scale ? d.dot(signs) / var_s : 1.0;
  out.translation = mu_t - out.scale * (out.rotation * mu_s);
  if (rms != nullptr) {
    double sum = 0.0;
    for (int i = 0; i < m; ++i) sum += (out.apply(source(i)) - target(i)).squaredNorm();
    *rms = std::sqrt(sum / m);
  }
  return FitOutcome::kOk;
}

std::string fit_failure(FitOutcome outcome, const std::string& name, int m) {
  if (outcome == FitOutcome::kTooFew) {
    return name + ": a rigid fit needs at least 3 points, got " + std::to_string(m);
  }
  return name + ": the fit points are collinear or coincident, so the rotation is undetermined";
}

Eigen::Vector3d point(const float* row, int i) {
  return Eigen::Vector3d(row[3 * i], row[3 * i + 1], row[3 * i + 2]);
}

// Checked options and shapes shared by both alignments.
struct Problem {
  int num_points = 0;
  std::vector<int> fit;  // the fit points (all points when options give none)
};

StatusOr<Problem> check_problem(const Eigen::Ref<const Frames>& frames,
                                const RigidAlignOptions& options) {
  if (frames.rows() == 0) return invalid_input("rigid alignment: no frames");
  if (frames.cols() % 3 != 0 || frames.cols() == 0) {
    return invalid_input("rigid alignment: frames have " + std::to_string(frames.cols()) +
                         " values, expected 3 per point (x, y, z)");
  }
  Problem problem;
  problem.num_points = static_cast<int>(frames.cols() / 3);
  if (options.fit_points.empty()) {
    problem.fit.resize(static_cast<size_t>(problem.num_points));
    for (int i = 0; i < problem.num_points; ++i) problem.fit[static_cast<size_t>(i)] = i;
  } else {
    for (int i : options.fit_points) {
      if (i < 0 || i >= problem.num_points) {
        return invalid_input("rigid alignment: fit point " + std::to_string(i) +
                             " is out of range (frames have " + std::to_string(problem.num_points) +
                             " points)");
      }
    }
    problem.fit = options.fit_points;
  }
  if (problem.fit.size() < 3) {
    return invalid_input("rigid alignment: a rigid fit needs at least 3 points, got " +
                         std::to_string(problem.fit.size()));
  }
  for (Eigen::Index t = 0; t < frames.rows(); ++t) {
    if (!frames.row(t).allFinite()) {
      Eigen::Index c = 0;
      while (std::isfinite(frames(t, c))) ++c;
      return invalid_input("rigid alignment: frame " + std::to_string(t) + ", point " +
                           std::to_string(c / 3) + " is not finite");
    }
  }
  return problem;
}

// Fits every frame to `reference` (3n, double) in parallel; frames are independent.
Status fit_all(const Eigen::Ref<const Frames>& frames, const Eigen::VectorXd& reference,
               const Problem& problem, bool with_scale, std::vector<RigidTransform>& transforms,
               Eigen::VectorXd& residual) {
  const Eigen::Index num_frames = frames.rows();
  transforms.assign(static_cast<size_t>(num_frames), RigidTransform{});
  residual.resize(num_frames);
  std::vector<FitOutcome> outcomes(static_cast<size_t>(num_frames), FitOutcome::kOk);
  const int m = static_cast<int>(problem.fit.size());
  const int* fit = problem.fit.data();
  const double* ref = reference.data();
  tbb::parallel_for(
      tbb::blocked_range<Eigen::Index>(0, num_frames),
      [&](const tbb::blocked_range<Eigen::Index>& range) {
        for (Eigen::Index t = range.begin(); t != range.end(); ++t) {
          const float* row = frames.row(t).data();
          auto source = [row, fit](int i) { return point(row, fit[i]); };
          auto target = [ref, fit](int i) {
            return Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(ref + 3 * fit[i]));
          };
          const size_t k = static_cast<size_t>(t);
          outcomes[k] = fit_core(m, source, target, with_scale, transforms[k], &residual[t]);
        }
      });
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    const FitOutcome outcome = outcomes[static_cast<size_t>(t)];
    if (outcome != FitOutcome::kOk) {
      return numerical_error(
          fit_failure(outcome, "rigid alignment: frame " + std::to_string(t), m));
    }
  }
  return ok_status();
}

// Mean over frames of the transformed frames (3n, double). Parallel over blocks of points, each
// summing its frames in order, so the result does not depend on the thread count.
Eigen::VectorXd transformed_mean(const Eigen::Ref<const Frames>& frames,
                                 const std::vector<RigidTransform>& transforms) {
  const int n = static_cast<int>(frames.cols() / 3);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(frames.cols());
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 256), [&](const tbb::blocked_range<int>& range) {
    for (Eigen::Index t = 0; t < frames.rows(); ++t) {
      const RigidTransform& tf = transforms[static_cast<size_t>(t)];
      const Eigen::Matrix3d a = tf.scale * tf.rotation;
      const float* row = frames.row(t).data();
      for (int i = range.begin(); i != range.end(); ++i) {
        mean.segment<3>(3 * i) += a * point(row, i) + tf.translation;
      }
    }
  });
  mean /= static_cast<double>(frames.rows());
  return mean;
}

// RMS distance of the fit points from their centroid: the size of the shape.
double fit_size(const Eigen::VectorXd& shape, const std::vector<int>& fit) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i : fit) c += shape.segment<3>(3 * i);
  c /= static_cast<double>(fit.size());
  double sum = 0.0;
  for (int i : fit) sum += (shape.segment<3>(3 * i) - c).squaredNorm();
  return std::sqrt(sum / static_cast<double>(fit.size()));
}

Eigen::VectorXd transformed_shape(const Eigen::VectorXd& shape, const RigidTransform& tf) {
  Eigen::VectorXd out(shape.size());
  for (Eigen::Index i = 0; i < shape.size() / 3; ++i) {
    out.segment<3>(3 * i) = tf.apply(shape.segment<3>(3 * i));
  }
  return out;
}

StatusOr<RigidAlignment> finish(const Eigen::Ref<const Frames>& frames,
                                const Eigen::VectorXd& reference, const Problem& problem,
                                const RigidAlignOptions& options, int iterations) {
  RigidAlignment result;
  if (Status s = fit_all(frames, reference, problem, options.with_scale, result.transforms,
                         result.residual);
      !s.ok()) {
    return s;
  }
  result.frames = apply_transforms(frames, result.transforms);
  result.reference = reference.cast<float>();
  result.iterations = iterations;
  return result;
}

}  // namespace

StatusOr<RigidTransform> fit_rigid_transform(const Eigen::Ref<const Eigen::Matrix3Xd>& source,
                                             const Eigen::Ref<const Eigen::Matrix3Xd>& target,
                                             bool with_scale, const std::string& name) {
  if (source.cols() != target.cols()) {
    return invalid_input(name + ": " + std::to_string(source.cols()) + " source points but " +
                         std::to_string(target.cols()) + " target points");
  }
  if (!source.allFinite() || !target.allFinite()) {
    return invalid_input(name + ": points are not all finite");
  }
  const int m = static_cast<int>(source.cols());
  RigidTransform tf;
  const FitOutcome outcome = fit_core(
      m, [&](int i) { return Eigen::Vector3d(source.col(i)); },
      [&](int i) { return Eigen::Vector3d(target.col(i)); }, with_scale, tf, nullptr);
  if (outcome != FitOutcome::kOk) return numerical_error(fit_failure(outcome, name, m));
  return tf;
}

Frames apply_transforms(const Eigen::Ref<const Frames>& frames,
                        const std::vector<RigidTransform>& transforms) {
  Frames out(frames.rows(), frames.cols());
  const Eigen::Index n = frames.cols() / 3;
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, frames.rows()),
                    [&](const tbb::blocked_range<Eigen::Index>& range) {
                      for (Eigen::Index t = range.begin(); t != range.end(); ++t) {
                        const RigidTransform& tf = transforms[static_cast<size_t>(t)];
                        const Eigen::Matrix3f a = (tf.scale * tf.rotation).cast<float>();
                        const Eigen::Vector3f b = tf.translation.cast<float>();
                        // A row (x0, y0, z0, x1, ...) is a 3 x n column-major matrix of points.
                        Eigen::Map<const Eigen::Matrix3Xf> src(frames.row(t).data(), 3, n);
                        Eigen::Map<Eigen::Matrix3Xf> dst(out.row(t).data(), 3, n);
                        dst.noalias() = a * src;
                        dst.colwise() += b;
                      }
                    });
  return out;
}

StatusOr<RigidAlignment> align_to_reference(const Eigen::Ref<const Frames>& frames,
                                            const Eigen::Ref<const Eigen::VectorXf>& reference,
                                            const RigidAlignOptions& options) {
  StatusOr<Problem> problem = check_problem(frames, options);
  if (!problem.ok()) return problem.status();
  if (reference.size() != frames.cols()) {
    return invalid_input("rigid alignment: reference has " + std::to_string(reference.size()) +
                         " values, frames have " + std::to_string(frames.cols()));
  }
  if (!reference.allFinite()) return invalid_input("rigid alignment: reference is not finite");
  return finish(frames, reference.cast<double>(), *problem, options, 0);
}

StatusOr<RigidAlignment> align_to_mean(const Eigen::Ref<const Frames>& frames,
                                       const RigidAlignOptions& options) {
  StatusOr<Problem> checked = check_problem(frames, options);
  if (!checked.ok()) return checked.status();
  const Problem& problem = *checked;
  if (options.max_iterations < 1) {
    return invalid_input("rigid alignment: max_iterations must be at least 1, got " +
                         std::to_string(options.max_iterations));
  }

  // The anchor: the first frame with its fit points' centroid moved to 0.
  Eigen::VectorXd anchor = frames.row(0).transpose().cast<double>();
  {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i : problem.fit) c += anchor.segment<3>(3 * i);
    c /= static_cast<double>(problem.fit.size());
    for (int i = 0; i < problem.num_points; ++i) anchor.segment<3>(3 * i) -= c;
  }
  const double size = fit_size(anchor, problem.fit);
  if (!(size > 0.0)) {
    return numerical_error("rigid alignment: frame 0: the fit points all coincide");
  }
  const int m = static_cast<int>(problem.fit.size());
  const int* fit = problem.fit.data();

  Eigen::VectorXd reference = anchor;
  std::vector<RigidTransform> transforms;
  Eigen::VectorXd residual;
  double change = 0.0;
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    if (Status s = fit_all(frames, reference, problem, options.with_scale, transforms, residual);
        !s.ok()) {
      return s;
    }
    const Eigen::VectorXd mean = transformed_mean(frames, transforms);
    // Re-pose the mean onto the anchor so that the reference cannot drift or spin (with scale,
    // this also keeps its size).
    RigidTransform pose;
    const FitOutcome outcome = fit_core(
        m, [&](int i) { return Eigen::Vector3d(mean.segment<3>(3 * fit[i])); },
        [&](int i) { return Eigen::Vector3d(anchor.segment<3>(3 * fit[i])); }, options.with_scale,
        pose, nullptr);
    if (outcome != FitOutcome::kOk) {
      return numerical_error(fit_failure(outcome, "rigid alignment: mean shape", m));
    }
    const Eigen::VectorXd next = transformed_shape(mean, pose);
    double sum = 0.0;
    for (int i : problem.fit)
      sum += (next.segment<3>(3 * i) - reference.segment<3>(3 * i)).squaredNorm();
    change = std::sqrt(sum / m) / size;
    reference = next;
    if (change < options.tolerance) return finish(frames, reference, problem, options, iteration);
  }
  return not_converged("rigid alignment: generalized Procrustes did not converge in " +
                       std::to_string(options.max_iterations) +
                       " iterations (the mean still moved " + format_number(change) +
                       " of the shape size, tolerance " + format_number(options.tolerance) + ")");
}

RigidTransform inverse_of(const RigidTransform& t) {
  RigidTransform inv;
  inv.rotation = t.rotation.transpose();
  inv.scale = 1.0 / t.scale;
  inv.translation = -inv.scale * (inv.rotation * t.translation);
  return inv;
}

}  // namespace exvis::formats
