// An exact morph-target basis for one sequence: its own PCA, cut where it reproduces every frame.
#include "modules/sink/morph_basis.h"

#include <algorithm>
#include <string>

#include "models/shape/shape_model.h"

namespace exvis::sink {

StatusOr<MorphBasis> fit_morph_basis(const Eigen::Ref<const Frames>& frames, double tolerance) {
  const Eigen::Index rows = frames.rows();
  const Eigen::Index cols = frames.cols();
  if (rows == 0 || cols == 0 || cols % 3 != 0) {
    return invalid_input("morph basis: expected T x 3n frames with T >= 1, got " +
                         std::to_string(rows) + " x " + std::to_string(cols));
  }
  if (!(tolerance > 0.0)) {
    return invalid_input("morph basis: tolerance must be positive, got " + std::to_string(tolerance));
  }
  for (Eigen::Index t = 0; t < rows; ++t) {
    if (!frames.row(t).allFinite()) {
      return numerical_error("morph basis: frame " + std::to_string(t) +
                             " has values that are not finite");
    }
  }

  MorphBasis basis;
  for (Eigen::Index axis = 0; axis < 3; ++axis) {
    const auto coordinate = frames(Eigen::all, Eigen::seq(axis, cols - 1, 3));
    basis.extent = std::max(basis.extent, static_cast<double>(coordinate.maxCoeff()) -
                                              static_cast<double>(coordinate.minCoeff()));
  }
  const double limit = tolerance * basis.extent;

  // The mean frame, summed in double: T x 3n floats of a long take would lose digits in float.
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(cols);
  for (Eigen::Index t = 0; t < rows; ++t) sum += frames.row(t).transpose().cast<double>();
  basis.mean = (sum / static_cast<double>(rows)).cast<float>();
  Frames residual = frames.rowwise() - basis.mean.transpose();
  basis.max_error = residual.cwiseAbs().maxCoeff();
  if (basis.max_error <= limit || rows < 2) {
    basis.components.resize(0, cols);
    basis.coefficients.resize(rows, 0);
    return basis;
  }

  // Every component that carries variance; the exact solver, so that the directions are exact
  // even where the variance is tiny (tracking noise), which is what makes the basis exact.
  shape::PcaOptions options;
  options.components = 0;
  options.variance_fraction = 1.0;
  options.solver = shape::PcaOptions::Solver::kExact;
  StatusOr<shape::ShapeModel> model = shape::fit_shape_model(frames, options);
  if (!model.ok()) return model.status().with_context("morph basis");
  basis.mean = model->mean;
  residual = frames.rowwise() - basis.mean.transpose();
  const Eigen::MatrixXd coefficients = model->project(frames);  // T x K_all, b = P^T (x - mean)

  // Peel components off the residual, largest first, until every value is within the limit.
  Eigen::Index kept = 0;
  basis.max_error = residual.cwiseAbs().maxCoeff();
  Eigen::VectorXf weights(rows);
  while (basis.max_error > limit && kept < model->size()) {
    weights = coefficients.col(kept).cast<float>();
    residual.noalias() -= weights * model->components.row(kept);
    ++kept;
    basis.max_error = residual.cwiseAbs().maxCoeff();
  }
  basis.components = model->components.topRows(kept);
  basis.coefficients = coefficients.leftCols(kept);
  return basis;
}

}  // namespace exvis::sink
