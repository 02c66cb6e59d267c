// The expression method against the built-in corpus's ground truth (models/synthetic): the time
// warps DTW must recover, the expression a trained model must add, and the bilabial closures
// the transform must keep.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "models/dtw/dtw.h"
#include "models/expression/expression_model.h"
#include "models/synthetic/corpus.h"
#include "models/synthetic/pose.h"

namespace exvis::expression {
namespace {

using synthetic::Corpus;
using synthetic::Take;

const Corpus& corpus() {
  static const Corpus* c = [] {
    synthetic::CorpusOptions o;
    o.sentences = 8;
    o.expressions = {"happy", "sad"};
    o.vertices = 1500;
    StatusOr<Corpus> made = synthetic::make_corpus(o);
    EXPECT_TRUE(made.ok()) << made.status().message();
    return new Corpus(*std::move(made));
  }();
  return *c;
}

std::vector<const Take*> takes(const std::string& expression) {
  std::vector<const Take*> out;
  for (const Take& t : corpus().takes) {
    if (t.expression == expression) out.push_back(&t);
  }
  return out;
}

std::vector<TrainingPair> pairs(const std::string& expression, size_t first, size_t last) {
  const auto n = takes("neutral");
  const auto e = takes(expression);
  std::vector<TrainingPair> out;
  for (size_t i = first; i < last; ++i) out.push_back({&n[i]->sequence.frames, &e[i]->sequence.frames, n[i]->sentence_id});
  return out;
}

// Mean |x - y| over frames of the per-vertex distance of each frame's vertices: how far apart
// two equally long sequences are, in mm.
double mean_vertex_distance(const Frames& a, const Frames& b) {
  double sum = 0.0;
  const Eigen::Index points = a.cols() / 3;
  for (Eigen::Index t = 0; t < a.rows(); ++t) {
    for (Eigen::Index p = 0; p < points; ++p) {
      sum += (a.row(t).segment<3>(3 * p) - b.row(t).segment<3>(3 * p)).cast<double>().norm();
    }
  }
  return sum / static_cast<double>(a.rows() * points);
}

// DTW on the shape coefficients (each take's mean removed, as training does) recovers the known
// warp: the neutral time matched to each expressive frame is its true neutral time.
TEST(SyntheticTruth, DtwRecoversTheKnownTimeWarp) {
  for (const std::string expression : {"happy", "sad"}) {
    StatusOr<ExpressionModel> model =
        train_expression_model(pairs(expression, 0, 8), expression, TrainingOptions());
    ASSERT_TRUE(model.ok()) << model.status().message();
    const auto n = takes("neutral");
    const auto e = takes(expression);
    double total_error = 0.0, total_identity = 0.0;
    for (size_t i = 0; i < n.size(); ++i) {
      const Eigen::MatrixXd bn = model->shape.project(n[i]->sequence.frames);
      const Eigen::MatrixXd be = model->shape.project(e[i]->sequence.frames);
      StatusOr<dtw::DtwResult> path =
          dtw::dtw(bn.rowwise() - bn.colwise().mean(), be.rowwise() - be.colwise().mean());
      ASSERT_TRUE(path.ok()) << path.status().message();
      const double fps = n[i]->sequence.frame_rate;
      double error = 0.0;
      for (const auto& [ni, ei] : path->path) error += std::abs(ni / fps - e[i]->warp[ei]);
      error /= static_cast<double>(path->path.size());
      // Measured (seed 1): mean error 8-63 ms a sentence, 22 ms (happy) and 28 ms (sad) over
      // the sentences; a frame is 33 ms.
      EXPECT_LT(error, 2.0 / fps) << expression << " " << n[i]->sentence_id;
      // Without alignment (frame t against frame t) the error is 35-187 ms.
      double identity = 0.0;
      for (Eigen::Index t = 0; t < e[i]->warp.size(); ++t) identity += std::abs(t / fps - e[i]->warp[t]);
      identity /= static_cast<double>(e[i]->warp.size());
      EXPECT_LT(error, identity) << expression << " " << n[i]->sentence_id;
      total_error += error;
      total_identity += identity;
    }
    EXPECT_LT(total_error, 0.4 * total_identity) << expression;  // measured 0.32 / 0.22
  }
}

// A model trained on 7 sentences moves the 8th sentence's neutral take toward its real
// expressive take (DTW-aligned to it), and the mouth still closes on every p, b and m.
TEST(SyntheticTruth, HeldOutSentenceMovesTowardTheExpressionAndKeepsBilabialClosures) {
  for (const std::string expression : {"happy", "sad"}) {
    StatusOr<ExpressionModel> model =
        train_expression_model(pairs(expression, 0, 7), expression, TrainingOptions());
    ASSERT_TRUE(model.ok()) << model.status().message();
    const Take& neutral = *takes("neutral")[7];
    const Take& real = *takes(expression)[7];
    StatusOr<Frames> out = transform_frames(*model, neutral.sequence.frames, TransformMode::kLevel);
    ASSERT_TRUE(out.ok()) << out.status().message();

    // The real expressive take on the neutral time line, by its true warp (nearest frame).
    const double fps = neutral.sequence.frame_rate;
    Frames aligned(neutral.sequence.frames.rows(), neutral.sequence.frames.cols());
    for (Eigen::Index t = 0; t < aligned.rows(); ++t) {
      Eigen::Index best = 0;
      for (Eigen::Index k = 1; k < real.warp.size(); ++k) {
        if (std::abs(real.warp[k] - t / fps) < std::abs(real.warp[best] - t / fps)) best = k;
      }
      aligned.row(t) = real.sequence.frames.row(best);
    }
    const double before = mean_vertex_distance(neutral.sequence.frames, aligned);
    const double after = mean_vertex_distance(*out, aligned);
    // Measured (1,500 vertices, seed 1): per frame happy 0.99 -> 0.47 mm, sad 0.50 -> 0.43 mm;
    // the take's mean face (the static part of the expression) happy 0.93 -> 0.22 mm, sad
    // 0.43 -> 0.31 mm. The synthetic sad expression is the smaller one (brows, lip corners).
    const double limit = expression == "happy" ? 0.6 : 0.92;
    EXPECT_LT(after, limit * before) << expression << ": " << before << " -> " << after << " mm";
    const Frames mean_neutral = neutral.sequence.frames.colwise().mean();
    const Frames mean_out = out->colwise().mean();
    const Frames mean_real = aligned.colwise().mean();
    const double mean_before = mean_vertex_distance(mean_neutral, mean_real);
    const double mean_after = mean_vertex_distance(mean_out, mean_real);
    EXPECT_LT(mean_after, (expression == "happy" ? 0.35 : 0.8) * mean_before)
        << expression << ": mean face " << mean_before << " -> " << mean_after << " mm";

    const Eigen::VectorXd opening = synthetic::mouth_opening(corpus().face, *out);
    const Eigen::VectorXd neutral_opening = synthetic::mouth_opening(corpus().face, neutral.sequence.frames);
    int closures = 0;
    for (const Segment& s : neutral.annotation.segments) {
      if (s.label != "p" && s.label != "b" && s.label != "m") continue;
      const int k = std::min(static_cast<int>(std::lround(0.5 * (s.start + s.end) * fps)),
                             static_cast<int>(opening.size()) - 1);
      // The generator's own closures are below 0.5 mm (tests/models/synthetic), open vowels
      // above 5 mm. Measured after the transform: 0.52-0.70 mm (neutral 0.06-0.13 mm).
      EXPECT_LT(opening[k], 1.0) << expression << ": '" << s.label << "' at " << s.start << " s";
      EXPECT_LT(std::abs(opening[k] - neutral_opening[k]), 0.75) << expression << " " << s.label;
      ++closures;
    }
    EXPECT_GT(closures, 0) << "sentence " << neutral.sentence_id << " has no bilabial";
  }
}

}  // namespace
}  // namespace exvis::expression
