// Expression-model training (paper sec. 3.1, 4) and the transform of novel neutral utterances.
#include "models/expression/expression_model.h"

#include <cmath>

namespace exvis::expression {
namespace {

struct Named {
  std::string_view name;
  TransformMode mode;
};
constexpr Named kModes[] = {{"paper", TransformMode::kPaper},
                            {"level", TransformMode::kLevel},
                            {"offset", TransformMode::kOffset},
                            {"level-dyn", TransformMode::kLevelDyn}};

struct NamedReconstruction {
  std::string_view name;
  Reconstruction reconstruction;
};
constexpr NamedReconstruction kReconstructions[] = {{"residual", Reconstruction::kResidual},
                                                    {"model", Reconstruction::kModel}};

struct NamedOrigin {
  std::string_view name;
  IcaOrigin origin;
};
constexpr NamedOrigin kOrigins[] = {{"zero", IcaOrigin::kZero},
                                    {"stack-mean", IcaOrigin::kStackMean},
                                    {"neutral-mean", IcaOrigin::kNeutralMean}};

IcStats ic_stats(const std::vector<Eigen::MatrixXd>& takes) {
  const Eigen::Index k = takes.front().cols();
  IcStats stats;
  stats.movement_energy = Eigen::VectorXd::Zero(k);
  long frames = 0;
  for (const Eigen::MatrixXd& s : takes) {
    const Eigen::RowVectorXd take_mean = s.colwise().mean();
    stats.movement_energy += (s.rowwise() - take_mean).cwiseAbs().colwise().sum().transpose();
    frames += s.rows();
  }
  stats.movement_energy /= static_cast<double>(frames);
  return stats;
}

Eigen::MatrixXd without_take_mean(const Eigen::MatrixXd& b) {
  return b.rowwise() - b.colwise().mean();
}

Status check_pairs(const std::vector<TrainingPair>& pairs) {
  if (pairs.empty()) return invalid_input("no training pairs");
  const Eigen::Index dims = pairs.front().neutral ? pairs.front().neutral->cols() : 0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    const TrainingPair& p = pairs[i];
    const std::string name = p.name.empty() ? "pair " + std::to_string(i) : "pair '" + p.name + "'";
    if (p.neutral == nullptr || p.expressive == nullptr) {
      return invalid_input(name + ": missing neutral or expressive frames");
    }
    if (p.neutral->rows() < 2 || p.expressive->rows() < 2) {
      return invalid_input(name + ": " + std::to_string(p.neutral->rows()) + " neutral and " +
                           std::to_string(p.expressive->rows()) +
                           " expressive frames, expected at least 2 each");
    }
    if (p.neutral->cols() != dims || p.expressive->cols() != dims) {
      return invalid_input(name + ": frames have " + std::to_string(p.neutral->cols()) + " and " +
                           std::to_string(p.expressive->cols()) + " values, expected " +
                           std::to_string(dims) + " as in the first pair");
    }
  }
  return ok_status();
}

}  // namespace

std::string_view transform_mode_name(TransformMode mode) {
  for (const Named& m : kModes) {
    if (m.mode == mode) return m.name;
  }
  return "?";
}

StatusOr<TransformMode> parse_transform_mode(std::string_view name) {
  std::string known;
  for (const Named& m : kModes) {
    if (m.name == name) return m.mode;
    known += (known.empty() ? "" : ", ") + std::string(m.name);
  }
  return invalid_input("unknown transform mode '" + std::string(name) + "', expected one of " + known);
}

std::vector<TransformMode> all_transform_modes() {
  std::vector<TransformMode> modes;
  for (const Named& m : kModes) modes.push_back(m.mode);
  return modes;
}

std::string_view reconstruction_name(Reconstruction r) {
  for (const NamedReconstruction& n : kReconstructions) {
    if (n.reconstruction == r) return n.name;
  }
  return "?";
}

StatusOr<Reconstruction> parse_reconstruction(std::string_view name) {
  std::string known;
  for (const NamedReconstruction& n : kReconstructions) {
    if (n.name == name) return n.reconstruction;
    known += (known.empty() ? "" : ", ") + std::string(n.name);
  }
  return invalid_input("unknown reconstruction '" + std::string(name) + "', expected one of " + known);
}

TrainingOptions::TrainingOptions() {
  pca.components = 0;
  pca.variance_fraction = 0.95;
  ica.tolerance = 1e-6;
  ica.max_iterations = 5000;
}

std::string_view ica_origin_name(IcaOrigin origin) {
  for (const NamedOrigin& o : kOrigins) {
    if (o.origin == origin) return o.name;
  }
  return "?";
}

StatusOr<IcaOrigin> parse_ica_origin(std::string_view name) {
  std::string known;
  for (const NamedOrigin& o : kOrigins) {
    if (o.name == name) return o.origin;
    known += (known.empty() ? "" : ", ") + std::string(o.name);
  }
  return invalid_input("unknown ICA origin '" + std::string(name) + "', expected one of " + known);
}

Eigen::MatrixXd ExpressionModel::sources(const Eigen::Ref<const Eigen::MatrixXd>& coefficients) const {
  return (coefficients.rowwise() - origin.transpose()) * unmixing.transpose();
}

Eigen::MatrixXd ExpressionModel::coefficients(const Eigen::Ref<const Eigen::MatrixXd>& s) const {
  return (s * mixing.transpose()).rowwise() + origin.transpose();
}

StatusOr<dtw::DtwResult> align_to_neutral(const Eigen::MatrixXd& neutral,
                                          const Eigen::MatrixXd& expressive,
                                          const TrainingOptions& options) {
  if (options.dtw_remove_take_mean) {
    return dtw::dtw(without_take_mean(neutral), without_take_mean(expressive), options.dtw);
  }
  return dtw::dtw(neutral, expressive, options.dtw);
}

StatusOr<ExpressionModel> train_expression_model(const std::vector<TrainingPair>& pairs,
                                                 const std::string& expression,
                                                 const TrainingOptions& options,
                                                 const shape::ShapeModel* shared_shape,
                                                 TrainingReport* report) {
  if (Status s = check_pairs(pairs); !s.ok()) return s;
  TrainingReport local_report;
  TrainingReport& rep = report ? *report : local_report;
  rep = TrainingReport{};
  rep.pairs = static_cast<int>(pairs.size());

  ExpressionModel model;
  model.expression = expression;
  const Eigen::Index dims = pairs.front().neutral->cols();
  if (shared_shape != nullptr) {
    if (shared_shape->dims() != dims) {
      return invalid_input("shared shape model has dimension " + std::to_string(shared_shape->dims()) +
                           ", the training frames have " + std::to_string(dims) + " values");
    }
    model.shape = *shared_shape;
  } else {
    Eigen::Index total = 0;
    for (const TrainingPair& p : pairs) total += p.neutral->rows() + p.expressive->rows();
    Frames all(total, dims);
    Eigen::Index row = 0;
    for (const TrainingPair& p : pairs) {
      all.middleRows(row, p.neutral->rows()) = *p.neutral;
      row += p.neutral->rows();
      all.middleRows(row, p.expressive->rows()) = *p.expressive;
      row += p.expressive->rows();
    }
    StatusOr<shape::ShapeModel> shape = shape::fit_shape_model(all, options.pca);
    if (!shape.ok()) return shape.status().with_context("shape model");
    model.shape = std::move(*shape);
  }

  // Project and align each pair: the expressive take warped onto its neutral's time line.
  std::vector<Eigen::MatrixXd> neutral_b, expressive_b;
  for (const TrainingPair& p : pairs) {
    Eigen::MatrixXd bn = model.shape.project(*p.neutral);
    Eigen::MatrixXd be = model.shape.project(*p.expressive);
    StatusOr<dtw::DtwResult> path = align_to_neutral(bn, be, options);
    if (!path.ok()) return path.status().with_context("aligning pair '" + p.name + "'");
    rep.dtw_costs.push_back(path->cost / static_cast<double>(path->path.size()));
    expressive_b.push_back(dtw::warp_to_reference(path->path, be, static_cast<int>(bn.rows())));
    neutral_b.push_back(std::move(bn));
    rep.neutral_frames += p.neutral->rows();
    rep.expressive_frames += p.expressive->rows();
  }

  const Eigen::Index k = model.shape.size();
  Eigen::MatrixXd stack(2 * rep.neutral_frames, k);
  Eigen::Index row = 0;
  for (const auto* group : {&neutral_b, &expressive_b}) {
    for (const Eigen::MatrixXd& b : *group) {
      stack.middleRows(row, b.rows()) = b;
      row += b.rows();
    }
  }
  // FastICA; a fit that does not converge is retried from the next seeds.
  ica::FastIcaOptions ica_options = options.ica;
  StatusOr<ica::FastIcaResult> ica = ica::fast_ica(stack, ica_options);
  for (int retry = 0; ica.ok() && !ica->converged && retry < options.ica_retries; ++retry) {
    ++ica_options.seed;
    ica = ica::fast_ica(stack, ica_options);
  }
  if (!ica.ok()) return ica.status().with_context("FastICA on the aligned training stack");
  if (!ica->converged) {
    return not_converged("FastICA on the aligned training stack (" + std::to_string(stack.rows()) +
                         " frames x " + std::to_string(k) + " components) did not converge in " +
                         std::to_string(options.ica.max_iterations) + " iterations with seeds " +
                         std::to_string(options.ica.seed) + ".." + std::to_string(ica_options.seed) +
                         " (last change " + std::to_string(ica->final_change) +
                         "); try fewer components or a larger tolerance");
  }
  rep.ica_iterations = ica->iterations;
  rep.ica_converged = ica->converged;
  rep.ica_seed = ica_options.seed;
  model.unmixing = ica->unmixing;
  model.mixing = ica->mixing;
  model.origin_convention = options.origin;
  switch (options.origin) {
    case IcaOrigin::kZero: model.origin = Eigen::VectorXd::Zero(k); break;
    case IcaOrigin::kStackMean: model.origin = ica->mean; break;
    case IcaOrigin::kNeutralMean: {
      model.origin = Eigen::VectorXd::Zero(k);
      for (const Eigen::MatrixXd& b : neutral_b) model.origin += b.colwise().sum().transpose();
      model.origin /= static_cast<double>(rep.neutral_frames);
      break;
    }
  }

  std::vector<Eigen::MatrixXd> sn, se;
  for (const Eigen::MatrixXd& b : neutral_b) sn.push_back(model.sources(b));
  for (const Eigen::MatrixXd& b : expressive_b) se.push_back(model.sources(b));
  StatusOr<Signature> neutral_sig = pooled_signature(sn);
  if (!neutral_sig.ok()) return neutral_sig.status().with_context("neutral signature");
  StatusOr<Signature> expressive_sig = pooled_signature(se);
  if (!expressive_sig.ok()) return expressive_sig.status().with_context("expressive signature");
  model.neutral = std::move(*neutral_sig);
  model.expressive = std::move(*expressive_sig);
  StatusOr<Eigen::VectorXd> weights = energy_weights(model.neutral, model.expressive);
  if (!weights.ok()) return weights.status();
  model.weights = std::move(*weights);
  model.flips = sign_flips(model.neutral, model.expressive);
  model.neutral_stats = ic_stats(sn);
  model.expressive_stats = ic_stats(se);
  for (bool f : model.flips) rep.flipped_components += f;
  rep.flipped_by_construction = rep.flipped_components == k;
  return model;
}

Eigen::MatrixXd transform_sources(const ExpressionModel& model,
                                  const Eigen::Ref<const Eigen::MatrixXd>& sources,
                                  TransformMode mode) {
  const Eigen::RowVectorXd mu = sources.colwise().mean();
  const Eigen::RowVectorXd a_n = model.neutral.amplitude.transpose();
  const Eigen::RowVectorXd a_e = model.expressive.amplitude.transpose();
  switch (mode) {
    case TransformMode::kPaper:
      return paper_transform(sources, model.weights, model.flips);
    case TransformMode::kLevel:
      return (sources.rowwise() - mu).rowwise() + a_e;
    case TransformMode::kOffset:
      return sources.rowwise() + (a_e - a_n);
    case TransformMode::kLevelDyn: {
      const Eigen::RowVectorXd gain = (model.expressive_stats.movement_energy.array() /
                                       model.neutral_stats.movement_energy.array())
                                          .matrix()
                                          .transpose();
      return ((sources.rowwise() - mu).array().rowwise() * gain.array()).matrix().rowwise() + a_e;
    }
  }
  return sources;
}

Eigen::MatrixXd transform_coefficients(const ExpressionModel& model,
                                       const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                       TransformMode mode) {
  return model.coefficients(transform_sources(model, model.sources(coefficients), mode));
}

StatusOr<Frames> transform_frames(const ExpressionModel& model, const Eigen::Ref<const Frames>& neutral,
                                  TransformMode mode, Reconstruction reconstruction) {
  if (neutral.cols() != model.shape.dims()) {
    return invalid_input("the neutral frames have " + std::to_string(neutral.cols()) +
                         " values, the '" + model.expression + "' model expects " +
                         std::to_string(model.shape.dims()));
  }
  if (neutral.rows() == 0) return invalid_input("no neutral frames to transform");
  for (Eigen::Index t = 0; t < neutral.rows(); ++t) {
    if (!neutral.row(t).allFinite()) {
      return numerical_error("neutral frame " + std::to_string(t) + " has a non-finite value");
    }
  }
  const Eigen::MatrixXd b = model.shape.project(neutral);
  const Eigen::MatrixXd b_out = transform_coefficients(model, b, mode);
  if (reconstruction == Reconstruction::kModel) return model.shape.reconstruct(b_out);
  // x_in + P (b_out - b_in), computed as the reconstruction of the change minus the mean.
  Frames out = model.shape.reconstruct(b_out - b);
  out.rowwise() -= model.shape.mean.transpose();
  out += neutral;
  return out;
}

}  // namespace exvis::expression
