// Leave-one-out evaluation of the expression transform.
#include "models/expression/evaluation.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "models/expression/metrics.h"

namespace exvis::expression {
namespace {

double relative_l1(const Eigen::VectorXd& a, const Eigen::VectorXd& reference) {
  const double denom = reference.cwiseAbs().sum();
  return denom > 0.0 ? (a - reference).cwiseAbs().sum() / denom : 0.0;
}

std::string pad(std::string s, size_t width) {
  if (s.size() < width) s.insert(0, width - s.size(), ' ');
  return s;
}

}  // namespace

std::string format_fixed(double v, int decimals) {
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

StatusOr<HeldOutFold> held_out_fold(const std::vector<TrainingPair>& pairs, size_t held,
                                    const std::string& expression, const TrainingOptions& options) {
  if (held >= pairs.size()) {
    return invalid_input("held-out pair " + std::to_string(held) + " is not one of the " +
                         std::to_string(pairs.size()) + " pairs of '" + expression + "'");
  }
  std::vector<TrainingPair> train;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (i != held) train.push_back(pairs[i]);
  }
  const TrainingPair& test = pairs[held];
  HeldOutFold fold;
  fold.held = held;
  fold.name = test.name.empty() ? "pair " + std::to_string(held) : test.name;
  StatusOr<ExpressionModel> model =
      train_expression_model(train, expression, options, nullptr, &fold.training);
  if (!model.ok()) return model.status().with_context("fold without '" + fold.name + "'");
  fold.model = std::move(*model);
  fold.neutral = fold.model.shape.project(*test.neutral);
  fold.expressive = fold.model.shape.project(*test.expressive);
  StatusOr<dtw::DtwResult> path = align_to_neutral(fold.neutral, fold.expressive, options);
  if (!path.ok()) return path.status().with_context("aligning held-out '" + fold.name + "'");
  fold.path = std::move(path->path);
  return fold;
}

StatusOr<Evaluation> leave_one_out(const std::vector<TrainingPair>& pairs,
                                   const std::string& expression,
                                   const EvaluationOptions& options,
                                   const FoldCallback& on_fold) {
  if (pairs.size() < 2) {
    return invalid_input("leave-one-out needs at least 2 pairs, got " + std::to_string(pairs.size()));
  }
  if (options.modes.empty()) return invalid_input("no transform modes to evaluate");
  const int points = static_cast<int>(pairs.front().neutral->cols() / 3);
  for (const auto& pts : {options.mouth_points, options.lip_corner_points}) {
    if (pts && (pts->first < 0 || pts->second < 0 || pts->first >= points || pts->second >= points)) {
      return invalid_input("speech measure points " + std::to_string(pts->first) + " and " +
                           std::to_string(pts->second) + " are outside the " +
                           std::to_string(points) + " points of the frames");
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Evaluation evaluation;
  evaluation.expression = expression;
  for (size_t held = 0; held < pairs.size(); ++held) {
    StatusOr<HeldOutFold> fold_data = held_out_fold(pairs, held, expression, options.training);
    if (!fold_data.ok()) return fold_data.status();
    const HeldOutFold& fd = *fold_data;
    const TrainingPair& test = pairs[held];
    const std::string& held_name = fd.name;
    const ExpressionModel& model = fd.model;
    const TrainingReport& report = fd.training;
    const Eigen::MatrixXd& bn = fd.neutral;
    // The held-out expressive take is aligned as training aligns its pairs, the same for every mode.
    const Eigen::MatrixXd be_aligned =
        dtw::warp_to_reference(fd.path, fd.expressive, static_cast<int>(bn.rows()));
    const Eigen::MatrixXd sn = model.sources(bn);
    StatusOr<Signature> expressive_sig = signature(model.sources(be_aligned));
    StatusOr<Signature> neutral_sig = signature(sn);
    if (!expressive_sig.ok()) return expressive_sig.status().with_context(held_name);
    if (!neutral_sig.ok()) return neutral_sig.status().with_context(held_name);

    Eigen::VectorXd mouth_neutral, corner_neutral;
    if (options.mouth_points) {
      mouth_neutral =
          point_distance(*test.neutral, options.mouth_points->first, options.mouth_points->second);
    }
    if (options.lip_corner_points) {
      corner_neutral = point_distance(*test.neutral, options.lip_corner_points->first,
                                      options.lip_corner_points->second);
    }
    for (TransformMode mode : options.modes) {
      const Eigen::MatrixXd u = transform_sources(model, sn, mode);
      const Eigen::MatrixXd b_out = model.coefficients(u);
      FoldResult fold;
      fold.held_out = held_name;
      fold.mode = mode;
      fold.components = static_cast<int>(b_out.cols());
      fold.flipped_components = report.flipped_components;
      fold.flipped_by_construction = report.flipped_by_construction;
      double w1_sum = 0.0, w1_neutral_sum = 0.0;
      for (Eigen::Index j = 0; j < b_out.cols(); ++j) {
        ComponentMetrics c;
        c.in_range = in_range_share(b_out.col(j), be_aligned.col(j));
        c.in_range_neutral = in_range_share(bn.col(j), be_aligned.col(j));
        c.w1 = wasserstein_1d(b_out.col(j), be_aligned.col(j));
        c.w1_neutral = wasserstein_1d(bn.col(j), be_aligned.col(j));
        w1_sum += c.w1;
        w1_neutral_sum += c.w1_neutral;
        fold.in_range += c.in_range / static_cast<double>(b_out.cols());
        fold.in_range_neutral += c.in_range_neutral / static_cast<double>(b_out.cols());
        fold.per_component.push_back(c);
      }
      fold.w1_ratio = w1_neutral_sum > 0.0 ? w1_sum / w1_neutral_sum : nan;
      StatusOr<Signature> transformed_sig = signature(u);
      if (!transformed_sig.ok()) return transformed_sig.status().with_context(held_name);
      fold.energy_error = relative_l1(transformed_sig->energy, expressive_sig->energy);
      fold.energy_error_neutral = relative_l1(neutral_sig->energy, expressive_sig->energy);
      fold.mouth_r = nan;
      fold.lip_corner_r = nan;
      if (options.mouth_points || options.lip_corner_points) {
        Frames x_out = model.shape.reconstruct(b_out);
        if (options.reconstruction == Reconstruction::kResidual) {
          x_out -= model.shape.reconstruct(bn);  // x_in + P (b_out - b_in)
          x_out += *test.neutral;
        }
        if (options.mouth_points) {
          fold.mouth_r = pearson(point_distance(x_out, options.mouth_points->first,
                                                options.mouth_points->second),
                                 mouth_neutral);
        }
        if (options.lip_corner_points) {
          fold.lip_corner_r = pearson(point_distance(x_out, options.lip_corner_points->first,
                                                     options.lip_corner_points->second),
                                      corner_neutral);
        }
      }
      evaluation.folds.push_back(std::move(fold));
    }
    if (on_fold) {
      if (Status s = on_fold(fd); !s.ok()) return s;
    }
  }
  for (TransformMode mode : options.modes) {
    ModeSummary s;
    s.mode = mode;
    int n = 0;
    for (const FoldResult& f : evaluation.folds) {
      if (f.mode != mode) continue;
      ++n;
      s.w1_ratio += f.w1_ratio;
      s.in_range += f.in_range;
      s.in_range_neutral += f.in_range_neutral;
      s.energy_error += f.energy_error;
      s.energy_error_neutral += f.energy_error_neutral;
      s.mouth_r += f.mouth_r;
      s.lip_corner_r += f.lip_corner_r;
    }
    for (double* v : {&s.w1_ratio, &s.in_range, &s.in_range_neutral, &s.energy_error,
                      &s.energy_error_neutral, &s.mouth_r, &s.lip_corner_r}) {
      *v /= n;
    }
    evaluation.summary.push_back(s);
  }
  return evaluation;
}

std::string format_evaluation(const Evaluation& e) {
  std::string out;
  out += "leave-one-out, expression '" + e.expression + "', " +
         std::to_string(e.folds.size() / std::max<size_t>(e.summary.size(), 1)) + " folds\n";
  const std::string header =
      "  mode      held-out                      W1 ratio  in-range (neutral)  energy err (neutral)  mouth r  corner r\n";
  out += header;
  auto row = [&](std::string_view mode, const std::string& held, double w1, double in,
                 double in_n, double ee, double ee_n, double mr, double cr) {
    std::string name = held.size() > 28 ? held.substr(0, 27) + "~" : held;
    name.resize(28, ' ');
    std::string m(mode);
    m.resize(9, ' ');
    out += "  " + m + " " + name + pad(format_fixed(w1), 10) + pad(format_fixed(in), 10) + " (" +
           format_fixed(in_n) + ")" + pad(format_fixed(ee), 13) + " (" + format_fixed(ee_n) + ")" +
           pad(format_fixed(mr), 9) + pad(format_fixed(cr), 10) + "\n";
  };
  for (const FoldResult& f : e.folds) {
    row(transform_mode_name(f.mode), f.held_out, f.w1_ratio, f.in_range, f.in_range_neutral,
        f.energy_error, f.energy_error_neutral, f.mouth_r, f.lip_corner_r);
  }
  out += "  mean over folds:\n";
  for (const ModeSummary& s : e.summary) {
    row(transform_mode_name(s.mode), "(all)", s.w1_ratio, s.in_range, s.in_range_neutral,
        s.energy_error, s.energy_error_neutral, s.mouth_r, s.lip_corner_r);
  }
  return out;
}

}  // namespace exvis::expression
