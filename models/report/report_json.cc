// report.json.
#include "models/report/report_json.h"

#include <cmath>

namespace exvis::report {
namespace {

using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(); }

json matrix_rows_as_columns(const Eigen::MatrixXd& m) {
  // T x k -> k arrays of T values: one trajectory per component.
  json out = json::array();
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    json col = json::array();
    for (Eigen::Index t = 0; t < m.rows(); ++t) col.push_back(number(m(t, j)));
    out.push_back(std::move(col));
  }
  return out;
}

json vector_json(const Eigen::VectorXd& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(number(v[i]));
  return out;
}

json choice_json(const ChoiceSummary& c) {
  json j = binomial_json(c.test);
  j["correct"] = c.correct;
  j["trials"] = c.trials;
  j["accuracy"] = c.trials > 0 ? json(static_cast<double>(c.correct) / c.trials) : json();
  return j;
}

json front_json(const std::vector<Eigen::MatrixXd>& views) {
  json out = json::array();
  for (const Eigen::MatrixXd& xy : views) {
    json pts = json::array();
    for (Eigen::Index i = 0; i < xy.rows(); ++i) pts.push_back({number(xy(i, 0)), number(xy(i, 1))});
    out.push_back(std::move(pts));
  }
  return out;
}

}  // namespace

json binomial_json(const BinomialTest& t) {
  return {{"successes", t.successes}, {"trials", t.trials},     {"chance", t.chance},
          {"p_one_sided", t.p_greater}, {"p_less", t.p_less}, {"p_two_sided", t.p_two_sided}};
}

json mode_summary_json(const expression::ModeSummary& s) {
  return {{"mode", std::string(expression::transform_mode_name(s.mode))},
          {"w1_ratio", number(s.w1_ratio)},
          {"in_range", number(s.in_range)},
          {"in_range_neutral", number(s.in_range_neutral)},
          {"energy_error", number(s.energy_error)},
          {"energy_error_neutral", number(s.energy_error_neutral)},
          {"mouth_r", number(s.mouth_r)},
          {"lip_corner_r", number(s.lip_corner_r)}};
}

json fold_json(const expression::FoldResult& fold) {
  json fj = {{"held_out", fold.held_out},
             {"mode", std::string(expression::transform_mode_name(fold.mode))},
             {"components", fold.components},
             {"w1_ratio", number(fold.w1_ratio)},
             {"in_range", number(fold.in_range)},
             {"in_range_neutral", number(fold.in_range_neutral)},
             {"energy_error", number(fold.energy_error)},
             {"energy_error_neutral", number(fold.energy_error_neutral)},
             {"mouth_r", number(fold.mouth_r)},
             {"lip_corner_r", number(fold.lip_corner_r)},
             {"flipped_components", fold.flipped_components},
             {"flipped_by_construction", fold.flipped_by_construction}};
  for (const expression::ComponentMetrics& c : fold.per_component) {
    fj["per_component"].push_back({{"in_range", number(c.in_range)},
                                   {"in_range_neutral", number(c.in_range_neutral)},
                                   {"w1", number(c.w1)},
                                   {"w1_neutral", number(c.w1_neutral)}});
  }
  return fj;
}

json evaluation_json(const expression::Evaluation& e) {
  json j;
  j["expression"] = e.expression;
  for (const expression::ModeSummary& s : e.summary) j["summary"].push_back(mode_summary_json(s));
  for (const expression::FoldResult& f : e.folds) j["folds"].push_back(fold_json(f));
  return j;
}

json expression_report_json(const ExpressionReport& r) {
  json j;
  j["expression"] = r.expression;
  j["pairs"] = r.pairs;
  j["features"] = r.features;
  for (const ModeReport& m : r.modes) {
    json mj = mode_summary_json(m.summary);
    mj["vertex_rmse"] = number(m.vertex_rmse);
    mj["vertex_rmse_neutral"] = number(m.vertex_rmse_neutral);
    mj["closures"] = m.closures;
    mj["closures_kept"] = m.closures_kept;
    mj["closures_kept_share"] =
        m.closures > 0 ? number(static_cast<double>(m.closures_kept) / m.closures) : json();
    mj["real_vs_transformed"] = choice_json(m.real_vs_transformed);
    mj["forced_choice"] = choice_json(m.forced_choice);
    mj["labelled_expressive"] = m.labelled_expressive;
    mj["labelled_expressive_share"] = static_cast<double>(m.labelled_expressive) / r.pairs;
    j["summary"].push_back(std::move(mj));
  }
  j["neutral_vs_expressive"] = choice_json(r.neutral_vs_expressive);
  // make_expression_report keeps one pair_metrics entry per fold, in leave_one_out's order
  // (held-out pair by pair, modes within).
  for (size_t f = 0; f < r.evaluation.folds.size(); ++f) {
    json fj = fold_json(r.evaluation.folds[f]);
    const PairModeMetrics& pm = r.pair_metrics[f];
    fj["vertex_rmse"] = number(pm.vertex_rmse);
    fj["vertex_rmse_neutral"] = number(pm.vertex_rmse_neutral);
    fj["closures"] = pm.closures;
    fj["closures_kept"] = pm.closures_kept;
    fj["p_real_of_real"] = number(pm.p_real_of_real);
    fj["p_real_of_transformed"] = number(pm.p_real_of_transformed);
    fj["p_expressive_of_transformed"] = number(pm.p_expressive);
    j["folds"].push_back(std::move(fj));
  }
  const Figures& fig = r.figures;
  j["figures"] = {
      {"signatures",
       {{"neutral_energy", vector_json(fig.neutral.energy)},
        {"neutral_amplitude", vector_json(fig.neutral.amplitude)},
        {"expressive_energy", vector_json(fig.expressive.energy)},
        {"expressive_amplitude", vector_json(fig.expressive.amplitude)}}},
      {"pair", fig.pair},
      {"mode", std::string(expression::transform_mode_name(fig.mode))},
      {"frame_rate", fig.frame_rate},
      {"ic_neutral", matrix_rows_as_columns(fig.ic_neutral)},
      {"ic_expressive", matrix_rows_as_columns(fig.ic_expressive)},
      {"ic_transformed", matrix_rows_as_columns(fig.ic_transformed)},
      {"frames", fig.frames},
      {"y_down", fig.y_down},
      {"front_neutral", front_json(fig.front_neutral)},
      {"front_transformed", front_json(fig.front_transformed)},
      {"front_expressive", front_json(fig.front_expressive)},
  };
  return j;
}

json report_json(const std::string& corpus, const std::vector<ExpressionReport>& reports) {
  json j;
  j["corpus"] = corpus;
  j["protocol"] =
      "leave-one-out over the pairs of each expression; W1, in-range and energy error per principal "
      "component of the fold's shape model against the held-out expressive take DTW-aligned to its "
      "neutral; vertex RMSE against the same aligned take; classifiers: L2 logistic regression on "
      "per-utterance IC statistics (mean and standard deviation of each IC of a model trained on all "
      "pairs), leave-one-pair-out";
  j["tests"] =
      "exact binomial tests against chance 0.5: p_one_sided = P(X >= correct) (better than chance), "
      "p_two_sided = sum of the outcomes no more likely than the observed one";
  j["summary_table"] = format_summary_table(reports);
  j["expressions"] = json::array();
  for (const ExpressionReport& r : reports) j["expressions"].push_back(expression_report_json(r));
  return j;
}

}  // namespace exvis::report
