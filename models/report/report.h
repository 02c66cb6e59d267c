// The evaluation report of one expression on a corpus: leave_one_out's metrics (reused as they
// are), and beyond them, per held-out pair and transform mode,
//   - vertex RMSE of the transformed frames to the held-out expressive take DTW-aligned to the
//     neutral (the untransformed neutral as the baseline);
//   - bilabial closures kept (where the neutral take has a phone annotation);
//   - two classifiers on per-utterance IC statistics standing in for the viewers of a
//     forced-choice test (a) real expressive vs transformed, (b) neutral vs expressive trained
//     on real takes only, both leave-one-pair-out, with exact binomial tests against chance;
// and the data of the paper's figures 1-3.
//
// Per-utterance IC statistics: the mean and standard deviation over frames of each independent
// component of a reference model trained on all pairs of the expression (one feature space for
// every take; 2k features). The classifiers never see the pair they are tested on; the feature
// space is only a coordinate system.
//
// Example:
//   std::vector<ReportPair> pairs = {{&neutral_frames, &happy_frames, "s01", &phones}, ...};
//   ReportOptions options;
//   options.evaluation.mouth_points = expression::kInnerLips68;
//   StatusOr<ExpressionReport> r = make_expression_report(pairs, "happy", options);
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "base/sequence.h"
#include "base/status.h"
#include "models/expression/evaluation.h"
#include "models/report/binomial.h"
#include "models/report/classifier.h"

namespace exvis::report {

struct ReportPair {
  const Frames* neutral = nullptr;       // T_n x 3n, rigidly aligned like the training frames
  const Frames* expressive = nullptr;    // T_e x 3n
  std::string name;
  const Annotation* annotation = nullptr;  // phones of the neutral take (s); optional
};

struct ReportOptions {
  expression::EvaluationOptions evaluation;  // training options, modes, speech points
  double frame_rate = 30.0;                  // of the neutral takes, for the annotation times
  LogisticOptions classifier;
  // Figures 2 and 3 show this pair (index into the pairs) held out and transformed in this mode.
  int figure_pair = 0;
  expression::TransformMode figure_mode = expression::TransformMode::kLevel;
  int figure_max_points = 1000;  // fig. 3 draws every point up to this, then every m-th
};

// A 2-alternative forced choice made by a classifier: per pair, the take with the higher
// P(real) is picked as the real one.
struct ChoiceSummary {
  int correct = 0;
  int trials = 0;
  BinomialTest test;
};

struct PairModeMetrics {
  std::string held_out;
  expression::TransformMode mode = expression::TransformMode::kLevel;
  double vertex_rmse = 0.0;          // RMS point distance, transformed vs aligned expressive
  double vertex_rmse_neutral = 0.0;  // the same for the untransformed neutral
  int closures = 0;                  // bilabial segments of the annotation (0: none / no annotation)
  int closures_kept = 0;
  double p_real_of_real = 0.0;       // classifier (a): P(real) of the real expressive take
  double p_real_of_transformed = 0.0;
  double p_expressive = 0.0;         // classifier (b): P(expressive) of the transformed take
};

struct ModeReport {
  expression::TransformMode mode = expression::TransformMode::kLevel;
  expression::ModeSummary summary;   // leave_one_out's means over the folds
  double vertex_rmse = 0.0;          // means over the held-out pairs
  double vertex_rmse_neutral = 0.0;
  int closures = 0;                  // summed over the pairs
  int closures_kept = 0;
  ChoiceSummary real_vs_transformed;  // (a): per-take labels, 2 x pairs trials
  ChoiceSummary forced_choice;        // (a): which of the two is real, one trial per pair
  int labelled_expressive = 0;        // (b): transformed takes labelled expressive, of `pairs`
};

struct Figures {
  expression::Signature neutral;     // fig. 1: reference model, pooled neutral takes
  expression::Signature expressive;  // and pooled aligned expressive takes
  std::string pair;                  // figs. 2, 3: the held-out pair shown
  expression::TransformMode mode = expression::TransformMode::kLevel;
  double frame_rate = 30.0;
  Eigen::MatrixXd ic_neutral;        // T x k, the fold model's ICs of the neutral take
  Eigen::MatrixXd ic_expressive;     // of the expressive take aligned to the neutral
  Eigen::MatrixXd ic_transformed;    // of the transformed take
  std::vector<int> frames;           // fig. 3: frames on the neutral time line
  std::vector<int> points;           // the points drawn
  bool y_down = false;               // y grows downwards (camera coordinates): flip to draw
  // Per frame of `frames`: points x 2 (x, y) of the front view.
  std::vector<Eigen::MatrixXd> front_neutral, front_transformed, front_expressive;
};

struct ExpressionReport {
  std::string expression;
  int pairs = 0;
  int features = 0;                        // per-utterance IC statistics per take
  expression::Evaluation evaluation;       // leave_one_out, as it returns it
  std::vector<ModeReport> modes;           // in evaluation.summary order
  std::vector<PairModeMetrics> pair_metrics;
  ChoiceSummary neutral_vs_expressive;     // (b) on the held-out real takes, 2 x pairs trials
  Figures figures;
};

// Needs at least 3 pairs (each classifier fold trains on 2 or more pairs).
StatusOr<ExpressionReport> make_expression_report(const std::vector<ReportPair>& pairs,
                                                  const std::string& expression,
                                                  const ReportOptions& options);

// The per-utterance IC statistics of a take (T x 3n) in a model's space: 2k values, the mean of
// each IC then its standard deviation.
Eigen::VectorXd ic_statistics(const expression::ExpressionModel& model, const Eigen::Ref<const Frames>& take);

// Bilabial (p, b, m) segments of an annotation, and how many of them stay closed in `mouth`
// (per-frame mouth opening of the transformed take) as they are in `mouth_neutral`: a segment
// is kept when the transformed opening's minimum within it is at most the neutral minimum plus
// 10 % of the neutral's 5-95 % opening range.
struct Closures {
  int segments = 0;
  int kept = 0;
};
Closures bilabial_closures(const Annotation& annotation, double frame_rate,
                           const Eigen::Ref<const Eigen::VectorXd>& mouth_neutral,
                           const Eigen::Ref<const Eigen::VectorXd>& mouth);

// RMS over frames and points of the 3-D distance between two equally shaped T x 3n sequences.
double vertex_rmse(const Eigen::Ref<const Frames>& a, const Eigen::Ref<const Frames>& b);

// The takes of a forced-choice test: for each pair, the neutral take transformed by a model
// trained on the other pairs, and the real expressive take DTW-aligned to the neutral's time line
// (as leave_one_out aligns it), so both play in step.
struct HeldOutTakes {
  std::string name;
  Frames transformed;  // T_n x 3n
  Frames expressive;   // T_n x 3n, aligned
};
StatusOr<std::vector<HeldOutTakes>> held_out_takes(
    const std::vector<ReportPair>& pairs, const std::string& expression,
    const expression::TrainingOptions& training, expression::TransformMode mode,
    expression::Reconstruction reconstruction = expression::Reconstruction::kResidual);

// Whether the frames are 68-landmark data (OpenFace camera coordinates) whose y grows
// downwards, judged on the first frame; false for other point sets. Pages flip such faces to
// draw them upright.
bool landmarks_y_down(const Frames& frames);

// A Markdown table of every expression and mode: the summary of the closing note.
std::string format_summary_table(const std::vector<ExpressionReport>& reports);

}  // namespace exvis::report
