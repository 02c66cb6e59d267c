// Leave-one-out evaluation of expression transforms (paper sec. 5; DESIGN.md "Evaluation").
//
// For each pair: train on the others, transform the held-out neutral, and compare, per principal
// component of the fold's shape model, the transformed coefficients with the held-out pair's own
// expressive take DTW-aligned to the neutral (which the transform never sees), against the
// untransformed neutral as the baseline.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "models/expression/expression_model.h"

namespace exvis::expression {

struct EvaluationOptions {
  TrainingOptions training;
  std::vector<TransformMode> modes = all_transform_modes();
  Reconstruction reconstruction = Reconstruction::kResidual;  // for the speech measures
  // Two points whose distance is the mouth opening (68-landmark scheme: inner lips 62 and 66);
  // nullopt = no speech measure. Also lip corners for the corner-distance correlation.
  std::optional<std::pair<int, int>> mouth_points;
  std::optional<std::pair<int, int>> lip_corner_points;
};

// The 68-point (iBUG / OpenFace) inner-lip and outer lip-corner landmark pairs.
constexpr std::pair<int, int> kInnerLips68{62, 66};
constexpr std::pair<int, int> kLipCorners68{48, 54};

struct ComponentMetrics {
  double in_range = 0.0;          // share of transformed frames in the expressive 5-95 % range
  double in_range_neutral = 0.0;  // the same for the untransformed neutral
  double w1 = 0.0;                // W1(transformed, aligned expressive)
  double w1_neutral = 0.0;        // W1(neutral, aligned expressive)
};

struct FoldResult {
  std::string held_out;
  TransformMode mode = TransformMode::kPaper;
  int components = 0;
  std::vector<ComponentMetrics> per_component;  // in the fold's PCA space
  double w1_ratio = 0.0;           // sum_j w1 / sum_j w1_neutral (1 = no change, 0 = match)
  double in_range = 0.0;           // mean over components
  double in_range_neutral = 0.0;
  double energy_error = 0.0;       // sum_j |e_T,j - e_E,j| / sum_j e_E,j in IC space
  double energy_error_neutral = 0.0;
  double mouth_r = 0.0;            // corr(mouth opening transformed, neutral); NaN without points
  double lip_corner_r = 0.0;       // corr(lip-corner distance transformed, neutral); NaN likewise
  int flipped_components = 0;
  bool flipped_by_construction = false;
};

struct ModeSummary {
  TransformMode mode = TransformMode::kPaper;
  double w1_ratio = 0.0, in_range = 0.0, in_range_neutral = 0.0;
  double energy_error = 0.0, energy_error_neutral = 0.0, mouth_r = 0.0, lip_corner_r = 0.0;
};

struct Evaluation {
  std::string expression;
  std::vector<FoldResult> folds;     // one per held-out pair and mode
  std::vector<ModeSummary> summary;  // means over folds, one per mode
};

// One fold of the leave-one-out: a model trained on every pair but `held`, and the held-out pair
// in that model's shape space with its expressive take aligned to the neutral (align_to_neutral).
struct HeldOutFold {
  size_t held = 0;
  std::string name;             // the pair's name, or "pair <held>" when it has none
  ExpressionModel model;
  TrainingReport training;
  Eigen::MatrixXd neutral;      // T_n x k, coefficients of the held-out neutral take
  Eigen::MatrixXd expressive;   // T_e x k, of its expressive take
  dtw::Path path;               // expressive onto the neutral's time line
};
// Errors say which fold ("fold without 'name'", "aligning held-out 'name'").
StatusOr<HeldOutFold> held_out_fold(const std::vector<TrainingPair>& pairs, size_t held,
                                    const std::string& expression, const TrainingOptions& options);

// Called with each fold after its metrics, held-out pair by pair, so that measures beyond the
// evaluation's reuse the fold's model instead of training it again; an error ends the evaluation.
using FoldCallback = std::function<Status(const HeldOutFold& fold)>;

// Needs at least 2 pairs (3 or more to be meaningful: each fold trains on n - 1).
StatusOr<Evaluation> leave_one_out(const std::vector<TrainingPair>& pairs,
                                   const std::string& expression,
                                   const EvaluationOptions& options,
                                   const FoldCallback& on_fold = nullptr);

// A fixed-width table of the summary and the folds, for terminals and notes.
std::string format_evaluation(const Evaluation& evaluation);

// `v` with `decimals` decimals, "-" for NaN (a speech measure without speech points): the
// numbers of exvis's text tables.
std::string format_fixed(double v, int decimals = 2);

}  // namespace exvis::expression
