// The evaluation report of one expression: metrics beyond leave_one_out, classifiers, figures.
#include "models/report/report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "formats/openface_csv.h"
#include "models/dtw/dtw.h"
#include "models/expression/metrics.h"

namespace exvis::report {
namespace {

using expression::format_fixed;
using expression::TransformMode;

std::string upper_phone(const std::string& label) {
  std::string s;
  for (char c : label) {
    if (std::isalpha(static_cast<unsigned char>(c))) s += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  return s;
}

ChoiceSummary choices(int correct, int trials) {
  ChoiceSummary c;
  c.correct = correct;
  c.trials = trials;
  if (trials > 0) c.test = *binomial_test(correct, trials);
  return c;
}

// Fig. 3's front view of some frames: x and y of the chosen points.
std::vector<Eigen::MatrixXd> front_view(const Frames& frames, const std::vector<int>& rows,
                                        const std::vector<int>& points) {
  std::vector<Eigen::MatrixXd> out;
  for (int r : rows) {
    Eigen::MatrixXd xy(static_cast<Eigen::Index>(points.size()), 2);
    for (size_t i = 0; i < points.size(); ++i) {
      xy(static_cast<Eigen::Index>(i), 0) = frames(r, 3 * points[i]);
      xy(static_cast<Eigen::Index>(i), 1) = frames(r, 3 * points[i] + 1);
    }
    out.push_back(std::move(xy));
  }
  return out;
}

std::string pvalue(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, p < 0.001 ? "%.1e" : "%.3f", p);
  return buf;
}

}  // namespace

Eigen::VectorXd ic_statistics(const expression::ExpressionModel& model, const Eigen::Ref<const Frames>& take) {
  const Eigen::MatrixXd s = model.sources(model.shape.project(take));
  const Eigen::Index k = s.cols();
  Eigen::VectorXd f(2 * k);
  const Eigen::RowVectorXd mean = s.colwise().mean();
  f.head(k) = mean.transpose();
  f.tail(k) = ((s.rowwise() - mean).colwise().squaredNorm() / static_cast<double>(s.rows()))
                  .cwiseSqrt()
                  .transpose();
  return f;
}

Closures bilabial_closures(const Annotation& annotation, double frame_rate,
                           const Eigen::Ref<const Eigen::VectorXd>& mouth_neutral,
                           const Eigen::Ref<const Eigen::VectorXd>& mouth) {
  Closures c;
  const Eigen::Index t = std::min(mouth_neutral.size(), mouth.size());
  if (t == 0) return c;
  const double range = expression::quantile(mouth_neutral, 0.95) - expression::quantile(mouth_neutral, 0.05);
  for (const Segment& seg : annotation.segments) {
    const std::string phone = upper_phone(seg.label);
    if (phone != "P" && phone != "B" && phone != "M") continue;
    const Eigen::Index first = std::max<Eigen::Index>(0, static_cast<Eigen::Index>(std::floor(seg.start * frame_rate)));
    const Eigen::Index last = std::min<Eigen::Index>(t, static_cast<Eigen::Index>(std::ceil(seg.end * frame_rate)));
    if (last <= first) continue;
    ++c.segments;
    const double closed = mouth_neutral.segment(first, last - first).minCoeff();
    if (mouth.segment(first, last - first).minCoeff() <= closed + 0.1 * range) ++c.kept;
  }
  return c;
}

double vertex_rmse(const Eigen::Ref<const Frames>& a, const Eigen::Ref<const Frames>& b) {
  const Eigen::Index points = a.cols() / 3;
  if (a.rows() == 0 || points == 0) return 0.0;
  return std::sqrt((a.cast<double>() - b.cast<double>()).squaredNorm() /
                   static_cast<double>(a.rows() * points));
}

StatusOr<ExpressionReport> make_expression_report(const std::vector<ReportPair>& pairs,
                                                  const std::string& expression,
                                                  const ReportOptions& options) {
  const int n = static_cast<int>(pairs.size());
  if (n < 3) {
    return invalid_input("the report of '" + expression + "' needs at least 3 pairs, got " + std::to_string(n));
  }
  if (options.figure_pair < 0 || options.figure_pair >= n) {
    return invalid_input("figure pair " + std::to_string(options.figure_pair) + " is not one of the " +
                         std::to_string(n) + " pairs of '" + expression + "'");
  }
  const std::vector<TransformMode>& modes = options.evaluation.modes;
  // Without modes leave_one_out says so; a figure mode that is not evaluated is refused before
  // any fold is trained.
  if (!modes.empty() && std::find(modes.begin(), modes.end(), options.figure_mode) == modes.end()) {
    return invalid_input("figure mode '" +
                         std::string(expression::transform_mode_name(options.figure_mode)) +
                         "' is not among the evaluated modes");
  }
  std::vector<expression::TrainingPair> training;
  for (const ReportPair& p : pairs) training.push_back({p.neutral, p.expressive, p.name});

  ExpressionReport report;
  report.expression = expression;
  report.pairs = n;
  const expression::TrainingOptions& topt = options.evaluation.training;

  // The reference model: one IC space for the per-utterance statistics, and fig. 1.
  StatusOr<expression::ExpressionModel> reference =
      expression::train_expression_model(training, expression, topt);
  if (!reference.ok()) return reference.status().with_context("reference model of '" + expression + "'");
  report.figures.neutral = reference->neutral;
  report.figures.expressive = reference->expressive;
  const int features = 2 * reference->components();
  report.features = features;

  Eigen::MatrixXd neutral_features(n, features), expressive_features(n, features);
  std::vector<Eigen::MatrixXd> transformed_features(modes.size(), Eigen::MatrixXd(n, features));
  report.pair_metrics.resize(static_cast<size_t>(n) * modes.size());
  const auto& mouth = options.evaluation.mouth_points;

  // The report's measures of each fold, on the model and alignment leave_one_out made for it.
  auto measure_fold = [&](const expression::HeldOutFold& fold) -> Status {
    const int held = static_cast<int>(fold.held);
    const ReportPair& test = pairs[fold.held];
    const std::string& held_name = fold.name;
    const expression::ExpressionModel& model = fold.model;
    // The held-out expressive take on the neutral's time line, aligned as leave_one_out aligns it.
    const int frames = static_cast<int>(fold.neutral.rows());
    const Frames aligned = dtw::warp_to_reference(fold.path, *test.expressive, frames);
    neutral_features.row(held) = ic_statistics(*reference, *test.neutral).transpose();
    expressive_features.row(held) = ic_statistics(*reference, aligned).transpose();
    Eigen::VectorXd mouth_neutral;
    if (mouth) mouth_neutral = expression::point_distance(*test.neutral, mouth->first, mouth->second);

    for (size_t m = 0; m < modes.size(); ++m) {
      StatusOr<Frames> out = expression::transform_frames(model, *test.neutral, modes[m],
                                                          options.evaluation.reconstruction);
      if (!out.ok()) return out.status().with_context("transforming held-out '" + held_name + "'");
      PairModeMetrics& pm = report.pair_metrics[static_cast<size_t>(held) * modes.size() + m];
      pm.held_out = held_name;
      pm.mode = modes[m];
      pm.vertex_rmse = vertex_rmse(*out, aligned);
      pm.vertex_rmse_neutral = vertex_rmse(*test.neutral, aligned);
      if (test.annotation && mouth) {
        const Closures c = bilabial_closures(*test.annotation, options.frame_rate, mouth_neutral,
                                             expression::point_distance(*out, mouth->first, mouth->second));
        pm.closures = c.segments;
        pm.closures_kept = c.kept;
      }
      transformed_features[m].row(held) = ic_statistics(*reference, *out).transpose();

      if (held == options.figure_pair && modes[m] == options.figure_mode) {
        Figures& fig = report.figures;
        fig.pair = held_name;
        fig.mode = modes[m];
        fig.frame_rate = options.frame_rate;
        fig.ic_neutral = model.sources(fold.neutral);
        fig.ic_expressive =
            model.sources(dtw::warp_to_reference(fold.path, fold.expressive, frames));
        fig.ic_transformed = model.sources(model.shape.project(*out));
        fig.frames = {frames / 4, frames / 2, (3 * frames) / 4};
        const int points = static_cast<int>(test.neutral->cols() / 3);
        const int max_points = std::max(1, options.figure_max_points);
        const int stride = std::max(1, (points + max_points - 1) / max_points);
        fig.points.clear();
        for (int p = 0; p < points; p += stride) fig.points.push_back(p);
        fig.y_down = landmarks_y_down(*test.neutral);
        fig.front_neutral = front_view(*test.neutral, fig.frames, fig.points);
        fig.front_transformed = front_view(*out, fig.frames, fig.points);
        fig.front_expressive = front_view(aligned, fig.frames, fig.points);
      }
    }
    return ok_status();
  };
  StatusOr<expression::Evaluation> evaluation =
      expression::leave_one_out(training, expression, options.evaluation, measure_fold);
  if (!evaluation.ok()) return evaluation.status();
  report.evaluation = std::move(*evaluation);

  // (b) neutral vs expressive, trained on the real takes of the other pairs.
  std::vector<int> labels_b;
  Eigen::MatrixXd xb(2 * (n - 1), features);
  int real_correct = 0;
  std::vector<std::vector<double>> p_expressive(modes.size(), std::vector<double>(static_cast<size_t>(n)));
  for (int held = 0; held < n; ++held) {
    labels_b.clear();
    int r = 0;
    for (int i = 0; i < n; ++i) {
      if (i == held) continue;
      xb.row(r++) = neutral_features.row(i);
      labels_b.push_back(0);
      xb.row(r++) = expressive_features.row(i);
      labels_b.push_back(1);
    }
    StatusOr<LogisticModel> clf = fit_logistic(xb, labels_b, options.classifier);
    if (!clf.ok()) return clf.status().with_context("neutral-vs-expressive classifier of '" + expression + "'");
    if (clf->probability(neutral_features.row(held).transpose()) < 0.5) ++real_correct;
    if (clf->probability(expressive_features.row(held).transpose()) >= 0.5) ++real_correct;
    for (size_t m = 0; m < modes.size(); ++m) {
      p_expressive[m][static_cast<size_t>(held)] = clf->probability(transformed_features[m].row(held).transpose());
    }
  }
  report.neutral_vs_expressive = choices(real_correct, 2 * n);

  // (a) real expressive (1) vs transformed (0), leave-one-pair-out, per mode.
  for (size_t m = 0; m < modes.size(); ++m) {
    ModeReport mr;
    mr.mode = modes[m];
    for (const expression::ModeSummary& s : report.evaluation.summary) {
      if (s.mode == modes[m]) mr.summary = s;
    }
    Eigen::MatrixXd xa(2 * n, features);
    std::vector<int> labels, groups;
    for (int i = 0; i < n; ++i) {
      xa.row(2 * i) = expressive_features.row(i);
      xa.row(2 * i + 1) = transformed_features[m].row(i);
      labels.insert(labels.end(), {1, 0});
      groups.insert(groups.end(), {i, i});
    }
    StatusOr<std::vector<double>> p = leave_group_out(xa, labels, groups, options.classifier);
    if (!p.ok()) return p.status().with_context("real-vs-transformed classifier of '" + expression + "'");
    int label_correct = 0, choice_correct = 0;
    for (int i = 0; i < n; ++i) {
      const double p_real = (*p)[static_cast<size_t>(2 * i)];
      const double p_transformed = (*p)[static_cast<size_t>(2 * i + 1)];
      label_correct += (p_real >= 0.5) + (p_transformed < 0.5);
      choice_correct += p_real > p_transformed;
      PairModeMetrics& pm = report.pair_metrics[static_cast<size_t>(i) * modes.size() + m];
      pm.p_real_of_real = p_real;
      pm.p_real_of_transformed = p_transformed;
      pm.p_expressive = p_expressive[m][static_cast<size_t>(i)];
      mr.labelled_expressive += pm.p_expressive >= 0.5;
      mr.vertex_rmse += pm.vertex_rmse / n;
      mr.vertex_rmse_neutral += pm.vertex_rmse_neutral / n;
      mr.closures += pm.closures;
      mr.closures_kept += pm.closures_kept;
    }
    mr.real_vs_transformed = choices(label_correct, 2 * n);
    mr.forced_choice = choices(choice_correct, n);
    report.modes.push_back(mr);
  }
  return report;
}

StatusOr<std::vector<HeldOutTakes>> held_out_takes(const std::vector<ReportPair>& pairs,
                                                   const std::string& expression,
                                                   const expression::TrainingOptions& training,
                                                   TransformMode mode, expression::Reconstruction reconstruction) {
  if (pairs.size() < 2) {
    return invalid_input("held-out takes of '" + expression + "' need at least 2 pairs, got " +
                         std::to_string(pairs.size()));
  }
  std::vector<expression::TrainingPair> training_pairs;
  for (const ReportPair& p : pairs) training_pairs.push_back({p.neutral, p.expressive, p.name});
  std::vector<HeldOutTakes> out;
  for (size_t held = 0; held < pairs.size(); ++held) {
    StatusOr<expression::HeldOutFold> fold =
        expression::held_out_fold(training_pairs, held, expression, training);
    if (!fold.ok()) return fold.status();
    const Frames& neutral = *pairs[held].neutral;
    StatusOr<Frames> transformed =
        expression::transform_frames(fold->model, neutral, mode, reconstruction);
    if (!transformed.ok()) {
      return transformed.status().with_context("transforming held-out '" + fold->name + "'");
    }
    const int frames = static_cast<int>(neutral.rows());
    out.push_back({fold->name, std::move(*transformed),
                   dtw::warp_to_reference(fold->path, *pairs[held].expressive, frames)});
  }
  return out;
}

bool landmarks_y_down(const Frames& frames) {
  // OpenFace's 68 landmarks: the chin (8) below the nose bridge (27) has the larger y when y
  // grows downwards, as in its camera coordinates.
  if (frames.cols() != 3 * formats::kOpenFaceLandmarks || frames.rows() == 0) return false;
  return frames(0, 3 * 8 + 1) > frames(0, 3 * 27 + 1);
}

std::string format_summary_table(const std::vector<ExpressionReport>& reports) {
  std::string out =
      "| expression | mode | W1 ratio | in-range (neutral) | energy err (neutral) | mouth r | corner r | "
      "vertex RMSE (neutral) | closures kept | real-vs-transformed acc. (p two-sided) | "
      "forced choice (p one-sided) | labelled expressive |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const ExpressionReport& r : reports) {
    for (const ModeReport& m : r.modes) {
      const expression::ModeSummary& s = m.summary;
      const std::string closures =
          m.closures > 0 ? std::to_string(m.closures_kept) + "/" + std::to_string(m.closures) : "-";
      out += "| " + r.expression + " | " + std::string(expression::transform_mode_name(m.mode)) + " | " +
             format_fixed(s.w1_ratio) + " | " + format_fixed(s.in_range) + " (" +
             format_fixed(s.in_range_neutral) + ") | " + format_fixed(s.energy_error) + " (" +
             format_fixed(s.energy_error_neutral) + ") | " + format_fixed(s.mouth_r) + " | " +
             format_fixed(s.lip_corner_r) + " | " + format_fixed(m.vertex_rmse) + " (" +
             format_fixed(m.vertex_rmse_neutral) + ") | " + closures + " | " +
             std::to_string(m.real_vs_transformed.correct) + "/" + std::to_string(m.real_vs_transformed.trials) +
             " (" + pvalue(m.real_vs_transformed.test.p_two_sided) + ") | " +
             std::to_string(m.forced_choice.correct) + "/" + std::to_string(m.forced_choice.trials) + " (" +
             pvalue(m.forced_choice.test.p_greater) + ") | " + std::to_string(m.labelled_expressive) + "/" +
             std::to_string(r.pairs) + " |\n";
    }
  }
  out += "\nneutral-vs-expressive classifier on the held-out real takes:";
  for (const ExpressionReport& r : reports) {
    out += " " + r.expression + " " + std::to_string(r.neutral_vs_expressive.correct) + "/" +
           std::to_string(r.neutral_vs_expressive.trials) + " (p one-sided " +
           pvalue(r.neutral_vs_expressive.test.p_greater) + ");";
  }
  out.back() = '\n';
  return out;
}

}  // namespace exvis::report
