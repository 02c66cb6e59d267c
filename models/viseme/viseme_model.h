// The viseme model: neutral visual speech synthesized from timed phones, learned from annotated
// neutral takes in the space of a PCA shape model.
//
// Every phone belongs to a class (itself, or its viseme under a grouping, phone_set.h). A class c
// has a target T_c in shape-model coefficients (k values) and its variability (the standard
// deviation of the real coefficients about the target at the class's segment centres).
// Coarticulation after Cohen & Massaro (1993), with every shape component j playing the part of
// an articulatory parameter: segment i of class c, centred at m_i with half-duration d_i, pulls
// component j towards T_cj with dominance
//   D_ij(t) = alpha_cj exp(-(max(0, |t - m_i| - h_j d_i) / (r_cj w_j))^2),
//   w_j = wa_j before m_i, wc_j after (r_cj: the class's own width factor),
// flat over the plateau h_j d_i, and b_j(t) = sum_i D_ij(t) T_cj / sum_i D_ij(t);
// x(t) = mean + P b(t). Silence between or around segments counts as a "sil" segment.
// The components are not the principal directions themselves but their independent
// components (FastICA on the training coefficients, b = A s + mu): the jaw, the lip seal and the
// rounding move independently in speech, and per-component dominances let a class hold one of
// them firmly (the lip seal of p, b, m) and leave another to its neighbours (the jaw), as
// Cohen & Massaro's per-parameter dominances do. `basis: pca` keeps the principal directions.
// Per-component dominances let a class hold one component firmly (the lip seal of p, b, m) and
// leave another to its neighbours (the jaw), as Cohen & Massaro's per-parameter dominances do.
//
// Fitting (everything from the training takes, nothing assumed about how they were made), one
// component at a time: for given dominances and widths the frames are linear in the targets, so
// the targets are the ridge least-squares solution (pulled towards each class's mean centre
// frame); each class's dominance and width factor (jointly, on a grid), the two widths and the
// plateau are chosen by coordinate descent on the training error. The result is deterministic.
//
// The closure constraint: a brief bilabial seal is worth little to least squares over the whole
// face, and the lips are sealed whatever the jaw does, which a blend of targets cannot express:
// between open vowels the blend alone leaves the lips open. So the model also learns, at the
// centres of the training p, b, m, the real parameters as an affine function of the blended ones
// (s_real = offset + gain s_blend, ridge least squares), and synthesis moves the blend towards
// it around each bilabial centre c (half-duration h) with weight exp(-((t - c) / h)^2).
//
// Measured on the built-in corpus, leave one of the 14 sentences out (tests/models/viseme):
// mean point error 0.31 mm (mean face 0.82 mm), r 0.91, mouth-opening r 0.92; the lips at the
// 28 held-out p, b, m are open 0.26 mm on average and 0.69 mm at most (the real takes: <= 0.2 mm;
// without the closure constraint 1.1 mm and 3.3 mm).
//
// Example:
//   std::vector<TrainingTake> takes = {{&neutral.sequence, &neutral.annotation}, ...};
//   StatusOr<VisemeModel> model = train_viseme_model(takes, {});
//   StatusOr<Sequence> face = synthesize(*model, phones, 30.0);   // T x 3n at 30 fps
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "base/sequence.h"
#include "base/status.h"
#include "models/shape/shape_model.h"
#include "models/viseme/phone_set.h"

namespace exvis::viseme {

// One annotated neutral take: frames (T x 3n, frame t at t / frame_rate s) and its phones on the
// same time line. Both must outlive training.
struct TrainingTake {
  const Sequence* sequence = nullptr;
  const Annotation* phones = nullptr;
};

struct VisemeTrainOptions {
  // Shape model of the training frames (the synthesized face lives in its span).
  shape::PcaOptions pca = [] {
    shape::PcaOptions o;
    o.variance_fraction = 0.995;
    o.solver = shape::PcaOptions::Solver::kExact;  // training corpora of speech are small (T <~ 10^4)
    return o;
  }();
  Grouping grouping;          // empty: every phone its own class
  std::string grouping_name;  // recorded in the bundle ("neti2003"); "phones" when empty
  // Back-off for phones the training takes never say: such a phone takes the class of the
  // trained phone of its back-off group with the most training segments (documented fallback,
  // recorded in the model). Phones in no group, or in a group with no trained phone, stay
  // unknown. Empty: no back-off. See default_backoff().
  Grouping backoff;
  // Search grids (s, s, fraction of the half-duration, dominance).
  std::vector<double> widths = {0.010, 0.020, 0.035, 0.050, 0.070, 0.100, 0.140};
  std::vector<double> plateaus = {0.0, 0.25, 0.5, 0.75, 1.0};
  std::vector<double> width_factors = {0.25, 0.5, 1.0, 2.0};
  std::vector<double> dominances = {0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0};
  enum class Basis { kIca, kPca };
  Basis basis = Basis::kIca;  // the articulatory parameters the dominances act on
  int passes = 2;        // coordinate-descent sweeps over all parameters
  double ridge = 1e-2;   // weight of each class's mean centre frame in the target solve
  bool closure_constraint = true;  // learn the lip seal at p, b, m (ClosureConstraint)
};

struct VisemeClass {
  std::string label;        // "b", or a viseme label such as "E"
  Eigen::VectorXd target;   // k, articulatory parameters s (see VisemeModel::mixing)
  Eigen::VectorXd spread;   // k, standard deviation of s about the target at segment centres
  Eigen::VectorXd dominance;  // k, alpha_cj
  Eigen::VectorXd width;      // k, r_cj
  int segments = 0;         // training segments of this class
};

// The coarticulation of one shape component.
struct Coarticulation {
  double anticipation = 0.05;  // s, wa_j
  double carryover = 0.05;     // s, wc_j
  double plateau = 0.25;       // h_j, fraction of a segment's half-duration held at the target
};

// The closure constraint (see the file comment): near each bilabial segment centre the
// predicted parameters s move towards offset + gain s, fitted at the training bilabials.
struct ClosureConstraint {
  Eigen::VectorXd offset;  // k
  Eigen::MatrixXd gain;    // k x k
  bool empty() const { return offset.size() == 0; }
};

struct VisemeFitReport {
  int takes = 0;
  long frames = 0;
  double rms_coefficient_error = 0.0;  // training frames, sqrt(mean over frames of |b - b_hat|^2)
  double rms_baseline = 0.0;           // the same for the mean face (no speech)
};

struct VisemeModel {
  shape::ShapeModel shape;
  Topology topology;                     // of the training takes (empty for landmarks)
  // Shape coefficients from articulatory parameters: b = mixing s + offset (k x k, k); the
  // parameters of frames: s = unmixing (b - offset). Identity and 0 for the PCA basis.
  Eigen::MatrixXd mixing, unmixing;
  Eigen::VectorXd offset;
  std::string basis = "ica";             // "ica" or "pca"
  std::vector<VisemeClass> classes;      // sorted by label; "sil" is always one of them
  std::map<std::string, int> phone_class;  // normalised phone -> index into classes
  std::string grouping_name = "phones";
  std::vector<Coarticulation> coarticulation;  // k, one per shape component
  ClosureConstraint closure;                   // empty: none (too few training bilabials)
  VisemeFitReport report;
  std::vector<std::string> training_takes;  // names of the training sequences
  std::map<std::string, std::string> backed_off;  // untrained phone -> the trained phone it uses

  // The class index of an annotation label, or -1.
  int find_class(std::string_view label) const;
  // The phones the model knows, space-separated, for messages.
  std::string known_phones() const;
};

// The back-off exvis uses by default: the Neti et al. (2003) visemes of the table
// phone_visemes.tsv in the viseme data folder (find_data_file).
StatusOr<Grouping> default_backoff();

// Trains from >= 1 annotated takes with the same number of values per frame. Errors name the take
// and segment (unknown time order, segments outside the take) or the option.
StatusOr<VisemeModel> train_viseme_model(const std::vector<TrainingTake>& takes,
                                         const VisemeTrainOptions& options = {});

// What to do with a phone the model has no class for.
enum class UnknownPhone {
  kError,    // fail naming the segment, its times and the known phones (default)
  kSilence,  // synthesize it as silence (for text front ends that emit rare phones)
};

// Shape coefficients (T x k) for frames at t / frame_rate, t = 0 .. ceil(duration * fps) - 1,
// duration = end of the last segment. Errors: empty annotation, non-finite or unordered times,
// overlaps, unknown phones (per `unknown`), frame rate <= 0.
StatusOr<Eigen::MatrixXd> synthesize_coefficients(const VisemeModel& model, const Annotation& phones,
                                                  double frame_rate,
                                                  UnknownPhone unknown = UnknownPhone::kError);

// The same as frames (T x 3n, x = mean + P b) with the model's topology; name = phones.name.
StatusOr<Sequence> synthesize(const VisemeModel& model, const Annotation& phones, double frame_rate,
                              UnknownPhone unknown = UnknownPhone::kError);

// ---------------------------------------------------------------- evaluation

struct SynthesisScore {
  std::string name;               // the held-out take
  int frames = 0;
  double mean_point_error = 0.0;  // mean over frames and points of the 3-D distance, data units
  double baseline_point_error = 0.0;  // the same for the mean face of the training takes
  double correlation = 0.0;       // Pearson r of (x - mean) synthesized vs real, all values
  double mouth_correlation = 0.0;  // Pearson r of the mouth opening trajectories (NaN: no mouth)
  double max_bilabial_opening = 0.0;  // largest synthesized opening at a p/b/m segment centre
  double mean_bilabial_opening = 0.0;  // mean synthesized opening at those centres
  double mean_opening = 0.0;           // mean real opening over the take (the scale of speech)
  double real_max_bilabial_opening = 0.0;  // the real take's, at the same instants
  int bilabials = 0;
};

// Two points whose distance is the mouth opening (inner-lip mid pair), or nullopt.
struct MouthPoints {
  int upper = -1;
  int lower = -1;
};

// Leave one take (sentence) out: train on the others, synthesize the held-out take's phones at its
// frame rate and compare with its frames. Needs >= 2 takes.
StatusOr<std::vector<SynthesisScore>> leave_one_out(const std::vector<TrainingTake>& takes,
                                                    const VisemeTrainOptions& options,
                                                    std::optional<MouthPoints> mouth);

// Scores a synthesis against a real take of the same phones (frames aligned from frame 0; the
// shorter length counts). `mean` is the baseline face (3n). Frames of different widths give
// NaN errors and frames = 0.
SynthesisScore score_synthesis(const Frames& synthesized, const Sequence& real,
                               const Annotation& phones, const Eigen::VectorXf& mean,
                               std::optional<MouthPoints> mouth);

}  // namespace exvis::viseme
