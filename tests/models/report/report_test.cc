// The evaluation report on the built-in corpus (68 landmarks, phone annotation, known truth):
// it carries leave_one_out's numbers unchanged, its own measures have known answers on
// constructed inputs, and on generated expressive takes the classifiers and speech measures
// see what the generator put there.
#include "models/report/report.h"

#include <cmath>

#include <gtest/gtest.h>

#include "models/expression/metrics.h"
#include "models/report/report_corpus.h"
#include "models/report/report_json.h"

namespace exvis::report {
namespace {

using expression::TransformMode;

const ReportCorpus& builtin() {
  static const ReportCorpus* corpus = [] {
    StatusOr<ReportCorpus> c = load_report_corpus("builtin:6", std::string("happy"));
    EXPECT_TRUE(c.ok()) << c.status().message();
    return new ReportCorpus(std::move(*c));
  }();
  return *corpus;
}

ReportOptions options_for(const ReportCorpus& c) {
  ReportOptions o;
  o.evaluation.mouth_points = c.mouth_points;
  o.evaluation.lip_corner_points = c.lip_corner_points;
  o.frame_rate = c.frame_rate;
  return o;
}

TEST(ReportMeasures, VertexRmseOfAKnownShift) {
  Frames a = Frames::Random(7, 12);
  Frames b = a;
  for (int p = 0; p < 4; ++p) {
    b.col(3 * p).array() += 3.0f;
    b.col(3 * p + 1).array() -= 4.0f;
  }
  EXPECT_NEAR(vertex_rmse(a, b), 5.0, 1e-5);
  EXPECT_EQ(vertex_rmse(a, a), 0.0);
}

TEST(ReportMeasures, BilabialClosuresKeptOrOpened) {
  // 30 fps, 3 s: the neutral mouth is open (10 mm) except closed (1 mm) during the bilabials.
  Annotation phones;
  phones.segments = {{"sil", 0.0, 0.5}, {"B", 0.5, 0.7}, {"AH1", 0.7, 1.2}, {"m", 1.2, 1.4},
                     {"P", 2.0, 2.2}, {"IY", 2.2, 3.0}};
  Eigen::VectorXd neutral = Eigen::VectorXd::Constant(90, 10.0);
  auto close = [](Eigen::VectorXd& v, double s, double e, double value) {
    for (int t = static_cast<int>(s * 30); t < static_cast<int>(e * 30); ++t) v[t] = value;
  };
  close(neutral, 0.5, 0.7, 1.0);
  close(neutral, 1.2, 1.4, 1.0);
  close(neutral, 2.0, 2.2, 1.0);
  Eigen::VectorXd transformed = neutral.array() + 0.5;  // a little wider, still closed
  close(transformed, 1.2, 1.4, 6.0);                    // the "m" no longer closes
  const Closures c = bilabial_closures(phones, 30.0, neutral, transformed);
  EXPECT_EQ(c.segments, 3);  // B, m, P; stress digits and case do not matter
  EXPECT_EQ(c.kept, 2);
  const Closures same = bilabial_closures(phones, 30.0, neutral, neutral);
  EXPECT_EQ(same.kept, 3);
}

TEST(ReportMeasures, IcStatisticsOfAStillTakeAreItsSourcesWithNoSpread) {
  const ReportCorpus& c = builtin();
  const std::vector<ReportPair> pairs = c.report_pairs("happy");
  std::vector<expression::TrainingPair> train;
  for (const ReportPair& p : pairs) train.push_back({p.neutral, p.expressive, p.name});
  StatusOr<expression::ExpressionModel> model =
      expression::train_expression_model(train, "happy", expression::TrainingOptions());
  ASSERT_TRUE(model.ok()) << model.status().message();
  Frames still(5, pairs[0].neutral->cols());
  still.rowwise() = pairs[0].neutral->row(10);
  const Eigen::VectorXd f = ic_statistics(*model, still);
  const int k = model->components();
  ASSERT_EQ(f.size(), 2 * k);
  const Eigen::MatrixXd s = model->sources(model->shape.project(still.topRows(1)));
  for (int j = 0; j < k; ++j) {
    EXPECT_NEAR(f[j], s(0, j), 1e-5 * (1.0 + std::abs(s(0, j))));  // float frames
    EXPECT_NEAR(f[k + j], 0.0, 1e-6);
  }
}

TEST(Report, BuiltinCorpusCarriesLeaveOneOutAndSeesTheGeneratedExpression) {
  const ReportCorpus& c = builtin();
  ASSERT_EQ(c.points, 68);
  const std::vector<ReportPair> pairs = c.report_pairs("happy");
  ASSERT_EQ(pairs.size(), 6u);
  ASSERT_NE(pairs[0].annotation, nullptr);
  const ReportOptions options = options_for(c);
  StatusOr<ExpressionReport> r = make_expression_report(pairs, "happy", options);
  ASSERT_TRUE(r.ok()) << r.status().message();

  // leave_one_out's numbers, unchanged.
  std::vector<expression::TrainingPair> train;
  for (const ReportPair& p : pairs) train.push_back({p.neutral, p.expressive, p.name});
  StatusOr<expression::Evaluation> loo = expression::leave_one_out(train, "happy", options.evaluation);
  ASSERT_TRUE(loo.ok());
  ASSERT_EQ(r->modes.size(), loo->summary.size());
  for (size_t m = 0; m < r->modes.size(); ++m) {
    EXPECT_EQ(r->modes[m].mode, loo->summary[m].mode);
    EXPECT_EQ(r->modes[m].summary.w1_ratio, loo->summary[m].w1_ratio);
    EXPECT_EQ(r->modes[m].summary.mouth_r, loo->summary[m].mouth_r);
  }
  ASSERT_EQ(r->pair_metrics.size(), loo->folds.size());
  for (size_t f = 0; f < loo->folds.size(); ++f) {
    EXPECT_EQ(r->pair_metrics[f].held_out, loo->folds[f].held_out);
    EXPECT_EQ(r->pair_metrics[f].mode, loo->folds[f].mode);
  }

  auto mode = [&](TransformMode m) -> const ModeReport& {
    for (const ModeReport& x : r->modes) {
      if (x.mode == m) return x;
    }
    ADD_FAILURE() << "mode missing";
    return r->modes.front();
  };
  const ModeReport& level = mode(TransformMode::kLevel);
  const ModeReport& paper = mode(TransformMode::kPaper);
  // The generated expression moves the face: the level transform comes closer to the unseen
  // expressive take than the neutral does, vertex by vertex, and keeps the speech.
  EXPECT_LT(level.vertex_rmse, 0.7 * level.vertex_rmse_neutral);
  EXPECT_GT(level.summary.mouth_r, 0.9);
  // Bilabials of the built-in sentences close the lips; eq. 8 reopens more of them than level.
  EXPECT_GT(level.closures, 6);
  EXPECT_EQ(level.closures, paper.closures);
  EXPECT_GT(level.closures_kept, paper.closures_kept);
  // Real neutral and generated expressive takes are told apart on held-out pairs.
  EXPECT_GE(r->neutral_vs_expressive.correct, r->neutral_vs_expressive.trials - 1);
  EXPECT_LT(r->neutral_vs_expressive.test.p_greater, 0.01);
  for (const ModeReport& m : r->modes) {
    EXPECT_EQ(m.real_vs_transformed.trials, 12);
    EXPECT_EQ(m.forced_choice.trials, 6);
    const StatusOr<BinomialTest> t = binomial_test(m.forced_choice.correct, 6);
    EXPECT_EQ(m.forced_choice.test.p_two_sided, t->p_two_sided);
  }

  // Figures: fig. 2 on the neutral's time line, fig. 3's neutral frames are the take's own.
  const Figures& fig = r->figures;
  const int frames = static_cast<int>(pairs[0].neutral->rows());
  EXPECT_EQ(fig.pair, pairs[0].name);
  EXPECT_EQ(fig.ic_neutral.rows(), frames);
  EXPECT_EQ(fig.ic_expressive.rows(), frames);
  EXPECT_EQ(fig.ic_transformed.rows(), frames);
  ASSERT_EQ(fig.front_neutral.size(), 3u);
  EXPECT_EQ(fig.front_neutral[1](48, 0), (*pairs[0].neutral)(fig.frames[1], 3 * 48));
  EXPECT_EQ(fig.front_neutral[1](48, 1), (*pairs[0].neutral)(fig.frames[1], 3 * 48 + 1));
  EXPECT_EQ(2 * fig.neutral.energy.size(), r->features);  // fig. 1: the reference model

  // report.json: every fold has the report's measures beside leave_one_out's.
  const nlohmann::json j = report_json(c.name, {*r});
  const nlohmann::json& e = j["expressions"][0];
  EXPECT_EQ(e["folds"].size(), loo->folds.size());
  EXPECT_EQ(e["folds"][0]["vertex_rmse"].get<double>(), r->pair_metrics[0].vertex_rmse);
  EXPECT_EQ(e["summary"][1]["mode"], "level");
  EXPECT_EQ(e["figures"]["ic_neutral"][0].size(), static_cast<size_t>(frames));
  EXPECT_NE(j["summary_table"].get<std::string>().find("| happy | level |"), std::string::npos);
}

TEST(Report, HeldOutTakesAreTheFoldTransformsOnTheNeutralTimeLine) {
  const ReportCorpus& c = builtin();
  const std::vector<ReportPair> pairs = c.report_pairs("happy");
  const expression::TrainingOptions training;
  StatusOr<std::vector<HeldOutTakes>> takes = held_out_takes(pairs, "happy", training, TransformMode::kLevel);
  ASSERT_TRUE(takes.ok()) << takes.status().message();
  ASSERT_EQ(takes->size(), pairs.size());
  // Fold 2 by hand: a model trained without pair 2 transforms pair 2's neutral take.
  std::vector<expression::TrainingPair> train;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (i != 2) train.push_back({pairs[i].neutral, pairs[i].expressive, pairs[i].name});
  }
  StatusOr<expression::ExpressionModel> model = expression::train_expression_model(train, "happy", training);
  ASSERT_TRUE(model.ok());
  StatusOr<Frames> expected = expression::transform_frames(*model, *pairs[2].neutral, TransformMode::kLevel);
  ASSERT_TRUE(expected.ok());
  EXPECT_EQ(((*takes)[2].transformed - *expected).cwiseAbs().maxCoeff(), 0.0f);
  for (size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_EQ((*takes)[i].expressive.rows(), pairs[i].neutral->rows());
    EXPECT_EQ((*takes)[i].transformed.rows(), pairs[i].neutral->rows());
  }
  // The aligned expressive take is closer to the neutral's timing than the raw take: its mouth
  // opening correlates better with the neutral's (same phones, warped in time).
  const auto& m = *c.mouth_points;
  const Eigen::VectorXd mn = expression::point_distance(*pairs[0].neutral, m.first, m.second);
  const Eigen::VectorXd ma = expression::point_distance((*takes)[0].expressive, m.first, m.second);
  EXPECT_GT(expression::pearson(ma, mn), 0.8);
}

TEST(Report, ErrorsNameTheProblem) {
  const ReportCorpus& c = builtin();
  std::vector<ReportPair> pairs = c.report_pairs("happy");
  ReportOptions o = options_for(c);
  o.figure_pair = 9;
  StatusOr<ExpressionReport> r = make_expression_report(pairs, "happy", o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("figure pair 9 is not one of the 6 pairs of 'happy'"), std::string::npos);
  pairs.resize(2);
  r = make_expression_report(pairs, "happy", options_for(c));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("needs at least 3 pairs, got 2"), std::string::npos);
  StatusOr<ReportCorpus> bad = load_report_corpus("builtin:two");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("expected builtin:N with N sentences in [3, 40]"), std::string::npos);
}

}  // namespace
}  // namespace exvis::report
