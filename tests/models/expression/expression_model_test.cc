// Expression-model training and transform on generated faces with a known expression offset.
#include "models/expression/expression_model.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "models/expression/evaluation.h"
#include "models/expression/metrics.h"
#include "tests/support/generated_faces.h"

namespace exvis::expression {
namespace {

using testing::GeneratedCorpus;
using testing::GeneratedFaces;

struct Corpus : GeneratedCorpus {
  std::vector<TrainingPair> pairs;
  explicit Corpus(int sentences) : GeneratedCorpus(sentences) {
    for (size_t i = 0; i < neutral.size(); ++i) pairs.push_back({&neutral[i], &expressive[i], names[i]});
  }
};

Corpus make_corpus(int sentences) { return Corpus(sentences); }

GeneratedFaces make_faces() { return GeneratedFaces(); }

TrainingOptions options() {
  TrainingOptions o;
  o.pca.components = 4;
  return o;
}

TEST(ExpressionModel, TrainsAndReportsShapes) {
  Corpus c = make_corpus(4);
  TrainingReport report;
  StatusOr<ExpressionModel> model = train_expression_model(c.pairs, "happy", options(), nullptr, &report);
  ASSERT_TRUE(model.ok()) << model.status().message();
  EXPECT_EQ(model->expression, "happy");
  EXPECT_EQ(model->components(), 4);
  EXPECT_EQ(model->unmixing.rows(), 4);
  EXPECT_EQ(model->mixing.cols(), 4);
  EXPECT_EQ(report.pairs, 4);
  EXPECT_EQ(report.neutral_frames, 120 + 130 + 140 + 150);
  EXPECT_TRUE(report.ica_converged);
  // W A = I: the ICA is a change of basis of the coefficient space.
  EXPECT_TRUE((model->unmixing * model->mixing).isApprox(Eigen::MatrixXd::Identity(4, 4), 1e-9));
}

TEST(ExpressionModel, SameInputsGiveBitIdenticalModels) {
  Corpus c = make_corpus(3);
  StatusOr<ExpressionModel> a = train_expression_model(c.pairs, "happy", options());
  StatusOr<ExpressionModel> b = train_expression_model(c.pairs, "happy", options());
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->unmixing, b->unmixing);
  EXPECT_EQ(a->mixing, b->mixing);
  EXPECT_EQ(a->weights, b->weights);
}

TEST(ExpressionModel, LevelModeMovesANovelNeutralTowardTheExpression) {
  Corpus c = make_corpus(5);
  std::vector<TrainingPair> train(c.pairs.begin(), c.pairs.end() - 1);
  StatusOr<ExpressionModel> model = train_expression_model(train, "happy", options());
  ASSERT_TRUE(model.ok()) << model.status().message();
  const Frames& neutral = c.neutral.back();
  StatusOr<Frames> out = transform_frames(*model, neutral, TransformMode::kLevel);
  ASSERT_TRUE(out.ok()) << out.status().message();
  ASSERT_EQ(out->rows(), neutral.rows());
  // The mean face moves by (most of) the known expression offset.
  const Eigen::RowVectorXf moved = out->colwise().mean() - neutral.colwise().mean();
  const Eigen::RowVectorXf offset = make_faces().expression_offset;
  EXPECT_LT((moved - offset).norm(), 0.25f * offset.norm());
  // Speech kept: the per-frame motion still follows the neutral's (correlation of the
  // displacement along the first speech direction).
  const Eigen::VectorXf dir = make_faces().speech_basis.row(1).transpose().normalized();
  const Eigen::VectorXd along_in = ((neutral.rowwise() - neutral.colwise().mean()) * dir).cast<double>();
  const Eigen::VectorXd along_out = ((out->rowwise() - out->colwise().mean()) * dir).cast<double>();
  EXPECT_GT(pearson(along_in, along_out), 0.9);
}

TEST(ExpressionModel, LevelModeSetsTheMeanAndKeepsTheMovement) {
  // level: mean_t b_out = A a_e (the mean of the aligned expressive training coefficients) and
  // b_out - mean_t b_out = b - mean_t b, whatever the FastICA seed.
  Corpus c = make_corpus(4);
  std::vector<TrainingPair> train(c.pairs.begin(), c.pairs.end() - 1);
  TrainingOptions o = options();
  StatusOr<ExpressionModel> a = train_expression_model(train, "happy", o);
  o.ica.seed = 7;
  StatusOr<ExpressionModel> b = train_expression_model(train, "happy", o);
  ASSERT_TRUE(a.ok() && b.ok());
  const Eigen::MatrixXd coeffs = a->shape.project(c.neutral.back());
  const Eigen::MatrixXd out = transform_coefficients(*a, coeffs, TransformMode::kLevel);
  const Eigen::RowVectorXd target = a->coefficients(a->expressive.amplitude.transpose());
  EXPECT_TRUE(out.colwise().mean().isApprox(target, 1e-9));
  const Eigen::MatrixXd moved = out.rowwise() - out.colwise().mean();
  const Eigen::MatrixXd kept = coeffs.rowwise() - coeffs.colwise().mean();
  EXPECT_TRUE(moved.isApprox(kept, 1e-9));
  EXPECT_TRUE(transform_coefficients(*b, coeffs, TransformMode::kLevel).isApprox(out, 1e-8));
}

TEST(ExpressionModel, ResidualReconstructionKeepsWhatTheModelDoesNotHold) {
  Corpus c = make_corpus(3);
  TrainingOptions o = options();
  o.pca.components = 2;  // fewer than the 3 speech sources: the model drops real movement
  StatusOr<ExpressionModel> model = train_expression_model(c.pairs, "happy", o);
  ASSERT_TRUE(model.ok());
  const Frames& x = c.neutral[0];
  const Eigen::MatrixXd b = model->shape.project(x);
  const Eigen::MatrixXd b_out = transform_coefficients(*model, b, TransformMode::kOffset);
  StatusOr<Frames> residual = transform_frames(*model, x, TransformMode::kOffset, Reconstruction::kResidual);
  StatusOr<Frames> plain = transform_frames(*model, x, TransformMode::kOffset, Reconstruction::kModel);
  ASSERT_TRUE(residual.ok() && plain.ok());
  // residual = x + P (b_out - b); model = mean + P b_out; they differ by x's off-model part.
  const Frames off_model = x - model->shape.reconstruct(b);
  EXPECT_LT((*residual - *plain - off_model).cwiseAbs().maxCoeff(), 1e-3f);
  EXPECT_GT(off_model.cwiseAbs().maxCoeff(), 0.1f);
  EXPECT_TRUE(model->shape.project(*residual).isApprox(b_out, 1e-4));
}

TEST(ExpressionModel, PaperModeIsEquation8InIcSpace) {
  Corpus c = make_corpus(3);
  StatusOr<ExpressionModel> model = train_expression_model(c.pairs, "happy", options());
  ASSERT_TRUE(model.ok());
  const Eigen::MatrixXd s = model->sources(model->shape.project(c.neutral[0]));
  const Eigen::MatrixXd u = transform_sources(*model, s, TransformMode::kPaper);
  for (int j = 0; j < model->components(); ++j) {
    const double mu = s.col(j).mean();
    const double w = model->weights(j);
    const Eigen::VectorXd expected = model->flips[j]
                                         ? Eigen::VectorXd((-w * (s.col(j).array() - mu) + mu).matrix())
                                         : Eigen::VectorXd(w * s.col(j));
    EXPECT_TRUE(u.col(j).isApprox(expected, 1e-12)) << "component " << j;
  }
}

TEST(ExpressionModel, BadInputsAreClearErrors) {
  Corpus c = make_corpus(2);
  EXPECT_EQ(train_expression_model({}, "happy", options()).status().message(), "no training pairs");
  Frames narrow(10, 9);
  narrow.setRandom();
  std::vector<TrainingPair> mixed = {c.pairs[0], {&c.neutral[1], &narrow, "odd"}};
  EXPECT_EQ(train_expression_model(mixed, "happy", options()).status().message(),
            "pair 'odd': frames have 60 and 9 values, expected 60 as in the first pair");
  StatusOr<ExpressionModel> model = train_expression_model(c.pairs, "happy", options());
  ASSERT_TRUE(model.ok());
  EXPECT_EQ(transform_frames(*model, narrow, TransformMode::kLevel).status().message(),
            "the neutral frames have 9 values, the 'happy' model expects 60");
  Frames bad = c.neutral[0];
  bad(7, 3) = std::nanf("");
  EXPECT_EQ(transform_frames(*model, bad, TransformMode::kLevel).status().message(),
            "neutral frame 7 has a non-finite value");
  EXPECT_EQ(parse_transform_mode("loud").status().message(),
            "unknown transform mode 'loud', expected one of paper, level, offset, level-dyn");
}

TEST(Evaluation, LeaveOneOutOnGeneratedFaces) {
  Corpus c = make_corpus(4);
  EvaluationOptions eo;
  eo.training = options();
  StatusOr<Evaluation> e = leave_one_out(c.pairs, "happy", eo);
  ASSERT_TRUE(e.ok()) << e.status().message();
  ASSERT_EQ(e->folds.size(), 4u * all_transform_modes().size());
  for (const ModeSummary& s : e->summary) {
    if (s.mode == TransformMode::kLevel) {
      EXPECT_LT(s.w1_ratio, 0.6);
      EXPECT_GT(s.in_range, s.in_range_neutral);
    }
  }
  EXPECT_NE(format_evaluation(*e).find("mean over folds"), std::string::npos);
}

}  // namespace
}  // namespace exvis::expression
