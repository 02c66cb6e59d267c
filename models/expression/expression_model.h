// One expression model (paper sec. 3.1-4): trained from DTW-aligned neutral/expressive pairs of
// one expression, it transforms a novel neutral utterance into that expression.
//
// Spaces and conventions (frames are rows):
//   frames  x: T x 3n                    (rigidly aligned beforehand: head pose removed)
//   shape   b = P^T (x - mean): T x k    (paper eq. 1, 4 with x - mean, see shape_model.h)
//   ICA     s = W (b - origin): T x k    (paper eq. 3); b = A s + origin (eq. 2)
// `origin` is the ICA centring convention, stored in the model (IcaOrigin below). The paper's
// eq. 3 is s = W b, origin = 0: the sources keep the mean, as the FastICA package it cites returns
// them. With a shape model fitted on the same frames as the ICA, origin = 0 and origin = stack
// mean coincide and the neutral and expressive amplitudes take opposite signs by construction
// (equal frame counts after DTW), so eq. 8 flips every component; train() reports that
// (TrainingReport::flipped_by_construction) and the evaluation measures it.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "base/npy.h"
#include "base/status.h"
#include "models/dtw/dtw.h"
#include "models/expression/signature.h"
#include "models/ica/fastica.h"
#include "models/shape/shape_model.h"

namespace exvis::expression {

// How a novel neutral utterance's ICs s_j(t) (mean mu_j over the utterance) are changed
// (DESIGN.md step 6). a_n, a_e: per-frame mean amplitudes of the neutral and aligned expressive
// training takes (eq. 6 / T); w: eq. 7; d_n, d_e: mean |s_j(t) - take mean| ("movement energy").
enum class TransformMode {
  kPaper,     // eq. 8 exactly: u = w s, or u = -w (s - mu) + mu where sgn a_e != sgn a_n
  kLevel,     // u = s - mu + a_e: the utterance's own movement at the expressive level (fig. 2)
  kOffset,    // u = s + (a_e - a_n): the trained neutral-to-expressive offset added
  kLevelDyn,  // u = a_e + (d_e / d_n) (s - mu): level, and eq. 7's idea on the movement energy
};
std::string_view transform_mode_name(TransformMode mode);
StatusOr<TransformMode> parse_transform_mode(std::string_view name);
std::vector<TransformMode> all_transform_modes();

// Where the ICA sources are measured from.
enum class IcaOrigin {
  kZero,         // s = W b (paper eq. 3)
  kStackMean,    // s = W (b - mean of the aligned training stack) (scikit-learn's convention)
  kNeutralMean,  // s = W (b - mean of the neutral training frames)
};
std::string_view ica_origin_name(IcaOrigin origin);
StatusOr<IcaOrigin> parse_ica_origin(std::string_view name);

// Per-IC movement statistic of a set of training takes, pooled per frame over the takes.
struct IcStats {
  Eigen::VectorXd movement_energy;  // k, mean over frames of |s_j(t) - mean of s_j over its take|
};

// How transformed coefficients become frames.
enum class Reconstruction {
  kResidual,  // x_out = x_in + P (b_out - b_in): keeps what the k components do not represent
  kModel,     // x_out = mean + P b_out (paper eq. 1): only what the shape model represents
};
std::string_view reconstruction_name(Reconstruction r);
StatusOr<Reconstruction> parse_reconstruction(std::string_view name);

struct ExpressionModel {
  std::string expression;          // "happy", "sad", ...
  shape::ShapeModel shape;         // the shape model b is measured in
  Eigen::MatrixXd unmixing;        // W, k x k
  Eigen::MatrixXd mixing;          // A, k x k
  Eigen::VectorXd origin;          // k, see IcaOrigin
  IcaOrigin origin_convention = IcaOrigin::kZero;
  Signature neutral;               // pooled over the neutral training takes (eq. 5, 6 / T)
  Signature expressive;            // pooled over the DTW-aligned expressive takes
  Eigen::VectorXd weights;         // w_j = e_e,j / e_n,j (eq. 7)
  std::vector<bool> flips;         // sgn(a_e,j) != sgn(a_n,j)
  IcStats neutral_stats;
  IcStats expressive_stats;

  int components() const { return static_cast<int>(weights.size()); }

  // s = W (b - origin), T x k.
  Eigen::MatrixXd sources(const Eigen::Ref<const Eigen::MatrixXd>& coefficients) const;
  // b = A s + origin, T x k.
  Eigen::MatrixXd coefficients(const Eigen::Ref<const Eigen::MatrixXd>& sources) const;
};

struct TrainingOptions {
  TrainingOptions();
  // Used when no shared shape model is given. Default: the smallest k explaining 95 % of the
  // variance (on RAVDESS landmarks 7-8 components; the remaining ones are tracking noise).
  shape::PcaOptions pca;
  // Alignment of each pair. Features: each take's PCA coefficients minus that take's own mean,
  // so that the static expression offset does not drive the alignment.
  dtw::DtwOptions dtw;
  bool dtw_remove_take_mean = true;
  // Default: logcosh, parallel, tolerance 1e-6, 5000 iterations; when a fit does not converge
  // it is retried with the next seeds (ica_retries times) before training fails.
  ica::FastIcaOptions ica;
  int ica_retries = 2;
  IcaOrigin origin = IcaOrigin::kZero;
};

// One training pair: the same sentence said neutrally and with the expression, same speaker.
struct TrainingPair {
  const Frames* neutral = nullptr;     // T_n x 3n
  const Frames* expressive = nullptr;  // T_e x 3n
  std::string name;                    // for messages and provenance
};

struct TrainingReport {
  int pairs = 0;
  long neutral_frames = 0;
  long expressive_frames = 0;  // before alignment
  int ica_iterations = 0;
  bool ica_converged = false;
  uint64_t ica_seed = 0;  // the seed of the fit that was kept (after retries)
  int flipped_components = 0;
  bool flipped_by_construction = false;  // every component flips: the centring trap
  std::vector<double> dtw_costs;         // per pair, per aligned frame
};

// Trains one expression model. With `shared_shape` the pairs are projected on it (its dimension
// must match the frames); without, a shape model is fitted to all training frames.
StatusOr<ExpressionModel> train_expression_model(const std::vector<TrainingPair>& pairs,
                                                 const std::string& expression,
                                                 const TrainingOptions& options,
                                                 const shape::ShapeModel* shared_shape = nullptr,
                                                 TrainingReport* report = nullptr);

// The warping path of an expressive take onto its neutral's time line, both as coefficients of
// one shape model (T_n x k, T_e x k), aligned as train_expression_model aligns its pairs (without
// each take's own mean when options.dtw_remove_take_mean). Whatever compares a transform with a
// real expressive take aligns the take with this, so that it sees the alignment training saw.
StatusOr<dtw::DtwResult> align_to_neutral(const Eigen::MatrixXd& neutral,
                                          const Eigen::MatrixXd& expressive,
                                          const TrainingOptions& options);

// The transform in IC space: sources of a novel neutral utterance (T x k) -> new sources.
Eigen::MatrixXd transform_sources(const ExpressionModel& model,
                                  const Eigen::Ref<const Eigen::MatrixXd>& sources,
                                  TransformMode mode);

// Transformed shape coefficients of a novel neutral utterance's coefficients b (T x k).
Eigen::MatrixXd transform_coefficients(const ExpressionModel& model,
                                       const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                       TransformMode mode);

// The whole transform on frames (already rigidly aligned like the training frames): project,
// transform the ICs, reconstruct. T x 3n -> T x 3n.
StatusOr<Frames> transform_frames(const ExpressionModel& model, const Eigen::Ref<const Frames>& neutral,
                                  TransformMode mode,
                                  Reconstruction reconstruction = Reconstruction::kResidual);

}  // namespace exvis::expression
