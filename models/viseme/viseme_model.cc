// Training, synthesis and evaluation of the viseme model (dominance coarticulation).
#include "models/viseme/viseme_model.h"

#include "models/expression/metrics.h"
#include "models/ica/fastica.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <tbb/parallel_for.h>

namespace exvis::viseme {
namespace {

// A segment placed in time, with its class.
struct Placed {
  int cls = 0;
  double centre = 0.0;  // s
  double half = 0.0;    // s, half the duration
};

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", t);
  return buf;
}

std::string segment_where(const Annotation& phones, size_t i) {
  const Segment& s = phones.segments[i];
  return (phones.name.empty() ? std::string("phones") : phones.name) + ": segment " +
         std::to_string(i) + " (" + seconds(s.start) + "-" + seconds(s.end) + " s)";
}

// Checks times and fills the gaps (from 0 s on) with silence; labels get their class from
// `model`, the silence class is `silence`.
StatusOr<std::vector<Placed>> place(const Annotation& phones, const VisemeModel& model,
                                    int silence, UnknownPhone unknown) {
  const std::string name = phones.name.empty() ? std::string("phones") : phones.name;
  if (phones.segments.empty()) return invalid_input(name + ": no phone segments");
  std::vector<Placed> placed;
  double cursor = 0.0;
  constexpr double kSlack = 1e-6;  // s: rounding in annotation files
  for (size_t i = 0; i < phones.segments.size(); ++i) {
    const Segment& s = phones.segments[i];
    if (!std::isfinite(s.start) || !std::isfinite(s.end) || s.start < -kSlack ||
        !(s.end > s.start)) {
      return invalid_input(segment_where(phones, i) +
                           ": expected finite times with 0 <= start < end");
    }
    if (s.start < cursor - kSlack) {
      return invalid_input(segment_where(phones, i) + ": starts before the previous segment ends (" +
                           seconds(cursor) + " s)");
    }
    if (s.start > cursor + kSlack) {
      placed.push_back({silence, 0.5 * (cursor + s.start), 0.5 * (s.start - cursor)});
    }
    int cls = model.find_class(s.label);
    if (cls < 0) {
      if (unknown == UnknownPhone::kError) {
        return invalid_input(segment_where(phones, i) + ": unknown phone '" + s.label +
                             "'; expected one of " + model.known_phones());
      }
      cls = silence;
    }
    const double start = std::max(s.start, cursor);
    placed.push_back({cls, 0.5 * (start + s.end), 0.5 * (s.end - start)});
    cursor = s.end;
  }
  return placed;
}

int frames_for(double duration, double frame_rate) {
  return std::max(1, static_cast<int>(std::ceil(duration * frame_rate - 1e-9)));
}

// Normalised dominance weights (F x C): row f = sum over segments of D_i(t_f) e_cls / sum D.
// Computed in log space relative to the frame's largest dominance, so long silences next to
// narrow widths never leave a frame with no weight.
void dominance_weights(const std::vector<Placed>& segs, int frames, double frame_rate,
                       const Eigen::VectorXd& log_alpha, const Eigen::VectorXd& scale,
                       const Coarticulation& co, Eigen::Ref<Eigen::MatrixXd> out, std::vector<double>& scratch) {
  out.setZero();
  scratch.resize(segs.size());
  for (int f = 0; f < frames; ++f) {
    const double t = f / frame_rate;
    double best = -std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < segs.size(); ++i) {
      const Placed& s = segs[i];
      const double d = t - s.centre;
      const double excess = std::max(0.0, std::abs(d) - co.plateau * s.half);
      const double w = (d < 0 ? co.anticipation : co.carryover) * scale(s.cls);
      const double z = excess / w;
      scratch[i] = log_alpha(s.cls) - z * z;
      best = std::max(best, scratch[i]);
    }
    double total = 0.0;
    for (size_t i = 0; i < segs.size(); ++i) {
      const double v = scratch[i] - best;
      if (v < -40.0) continue;
      const double e = std::exp(v);
      out(f, segs[i].cls) += e;
      total += e;
    }
    out.row(f) /= total;
  }
}

struct PreparedTake {
  std::vector<Placed> segs;
  Eigen::MatrixXd coefficients;  // F x k
  double frame_rate = 30.0;
};

// Fitting state of one shape component: the takes' coefficients and the class priors.
struct Fitter {
  const std::vector<PreparedTake>* takes = nullptr;
  int component = 0;
  int classes = 0;
  Eigen::VectorXd prior;  // C, mean centre value per class (0 = the mean face when unseen)
  double ridge = 1e-2;
  mutable std::vector<double> scratch;
  mutable Eigen::MatrixXd w;

  // Targets (C) for the given parameters and the training error (sum of squares).
  double solve(const Eigen::VectorXd& log_alpha, const Eigen::VectorXd& scale,
               const Coarticulation& co, Eigen::VectorXd* targets) const {
    Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(classes, classes);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(classes);
    double bb = 0.0;
    for (const PreparedTake& take : *takes) {
      const int f = static_cast<int>(take.coefficients.rows());
      w.resize(f, classes);
      dominance_weights(take.segs, f, take.frame_rate, log_alpha, scale, co, w, scratch);
      const auto b = take.coefficients.col(component);
      gram.noalias() += w.transpose() * w;
      rhs.noalias() += w.transpose() * b;
      bb += b.squaredNorm();
    }
    const double lambda = ridge * std::max(gram.trace() / classes, 1e-12);
    Eigen::MatrixXd a = gram;
    a.diagonal().array() += lambda;
    const Eigen::VectorXd t = a.ldlt().solve(rhs + lambda * prior);
    // |b - W t|^2 = |b|^2 - 2 t.W^T b + t.W^T W t
    const double err = bb - 2.0 * t.dot(rhs) + t.dot(gram * t);
    if (targets != nullptr) *targets = t;
    return std::max(err, 0.0);
  }
};

// Coordinate descent for one component; returns the training error.
double fit_component(const Fitter& fit, const VisemeTrainOptions& options,
                     const std::vector<int>& segments, Eigen::VectorXd& log_alpha,
                     Eigen::VectorXd& scale, Coarticulation& co, Eigen::VectorXd& targets) {
  log_alpha = Eigen::VectorXd::Zero(fit.classes);
  scale = Eigen::VectorXd::Ones(fit.classes);
  co = Coarticulation{};
  double best = fit.solve(log_alpha, scale, co, nullptr);
  auto try_value = [&](double& slot, const std::vector<double>& grid, bool log_scale) {
    double chosen = slot;
    for (double v : grid) {
      slot = log_scale ? std::log(v) : v;
      const double e = fit.solve(log_alpha, scale, co, nullptr);
      if (e < best * (1 - 1e-12)) {
        best = e;
        chosen = slot;
      }
    }
    slot = chosen;
  };
  for (int pass = 0; pass < options.passes; ++pass) {
    const double before = best;
    try_value(co.anticipation, options.widths, false);
    try_value(co.carryover, options.widths, false);
    try_value(co.plateau, options.plateaus, false);
    for (int c = 0; c < fit.classes; ++c) {
      if (segments[c] == 0) continue;
      // Dominance and width jointly: a strong gesture pays off only when it is also short.
      double chosen_alpha = log_alpha(c), chosen_scale = scale(c);
      for (double a : options.dominances) {
        for (double r : options.width_factors) {
          log_alpha(c) = std::log(a);
          scale(c) = r;
          const double e = fit.solve(log_alpha, scale, co, nullptr);
          if (e < best * (1 - 1e-12)) {
            best = e;
            chosen_alpha = log_alpha(c);
            chosen_scale = r;
          }
        }
      }
      log_alpha(c) = chosen_alpha;
      scale(c) = chosen_scale;
    }
    if (best >= before * (1 - 1e-9)) break;
  }
  return fit.solve(log_alpha, scale, co, &targets);
}

double pearson(const Eigen::Ref<const Eigen::ArrayXd>& a, const Eigen::Ref<const Eigen::ArrayXd>& b) {
  if (a.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::ArrayXd x = a - a.mean();
  const Eigen::ArrayXd y = b - b.mean();
  const double d = std::sqrt((x * x).sum() * (y * y).sum());
  return d > 0 ? (x * y).sum() / d : std::numeric_limits<double>::quiet_NaN();
}

bool is_bilabial(const std::string& label) {
  const std::string p = normalize_phone(label);
  return p == "p" || p == "b" || p == "m" || p == "em";
}

// Articulatory parameters (F x k) of placed segments: the dominance-weighted targets.
Eigen::MatrixXd predict_parameters(const VisemeModel& model, const std::vector<Placed>& segs,
                                   int frames, double frame_rate) {
  const int classes = static_cast<int>(model.classes.size());
  const int k = model.shape.size();
  Eigen::MatrixXd out(frames, k);
  Eigen::VectorXd log_alpha(classes), targets(classes), scale(classes);
  Eigen::MatrixXd w(frames, classes);
  std::vector<double> scratch;
  for (int j = 0; j < k; ++j) {
    for (int c = 0; c < classes; ++c) {
      log_alpha(c) = std::log(model.classes[c].dominance(j));
      targets(c) = model.classes[c].target(j);
      scale(c) = model.classes[c].width(j);
    }
    dominance_weights(segs, frames, frame_rate, log_alpha, scale, model.coarticulation[j], w,
                      scratch);
    out.col(j) = w * targets;
  }
  return out;
}

// The classes that p, b or m belong to.
std::vector<bool> bilabial_classes(const VisemeModel& model) {
  std::vector<bool> out(model.classes.size(), false);
  for (const auto& [phone, c] : model.phone_class) {
    if (is_bilabial(phone)) out[static_cast<size_t>(c)] = true;
  }
  return out;
}

// The closure constraint on predicted parameters s (F x k), in place: around each bilabial
// segment centre c (half-duration h) s <- s + g (offset + gain s - s), g = exp(-((t - c) / h)^2).
void apply_closure(const VisemeModel& model, const std::vector<Placed>& segs, double frame_rate,
                   Eigen::MatrixXd& s) {
  if (model.closure.empty()) return;
  const std::vector<bool> bilabial = bilabial_classes(model);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(s.rows());
  for (const Placed& seg : segs) {
    if (!bilabial[static_cast<size_t>(seg.cls)]) continue;
    const double h = std::max(seg.half, 0.5 / frame_rate);
    for (Eigen::Index f = 0; f < s.rows(); ++f) {
      const double z = (f / frame_rate - seg.centre) / h;
      if (std::abs(z) < 4.0) g(f) = std::max(g(f), std::exp(-z * z));
    }
  }
  for (Eigen::Index f = 0; f < s.rows(); ++f) {
    if (g(f) == 0.0) continue;
    const Eigen::VectorXd sealed = model.closure.offset + model.closure.gain * s.row(f).transpose();
    s.row(f) += g(f) * (sealed.transpose() - s.row(f));
  }
}

}  // namespace

StatusOr<Grouping> default_backoff() {
  StatusOr<std::filesystem::path> table = find_data_file("phone_visemes.tsv");
  if (!table.ok()) return table.status();
  return read_grouping(*table, "neti2003");
}

int VisemeModel::find_class(std::string_view label) const {
  auto it = phone_class.find(normalize_phone(label));
  return it == phone_class.end() ? -1 : it->second;
}

std::string VisemeModel::known_phones() const {
  std::string out;
  for (const auto& [phone, cls] : phone_class) out += (out.empty() ? "" : " ") + phone;
  return out;
}

StatusOr<VisemeModel> train_viseme_model(const std::vector<TrainingTake>& takes,
                                         const VisemeTrainOptions& options) {
  if (takes.empty()) return invalid_input("viseme training: no takes");
  if (options.widths.empty() || options.plateaus.empty() || options.dominances.empty()) {
    return invalid_input("viseme training: empty search grid (widths, plateaus, dominances)");
  }
  for (double w : options.widths) {
    if (!(w > 0)) return invalid_input("viseme training: widths must be > 0, got " + seconds(w));
  }
  for (double a : options.dominances) {
    if (!(a > 0)) return invalid_input("viseme training: dominances must be > 0");
  }
  if (options.passes < 1) return invalid_input("viseme training: passes must be >= 1");
  const int dims = takes[0].sequence ? static_cast<int>(takes[0].sequence->frames.cols()) : 0;
  long total = 0;
  std::set<std::string> class_labels = {std::string(kSilence)};
  std::map<std::string, std::string> phone_to_label = {{std::string(kSilence), std::string(kSilence)}};
  for (const TrainingTake& t : takes) {
    if (t.sequence == nullptr || t.phones == nullptr) {
      return invalid_input("viseme training: a take without frames or phones");
    }
    if (t.sequence->frames.cols() != dims) {
      return invalid_input("viseme training: take '" + t.sequence->name + "' has " +
                           std::to_string(t.sequence->frames.cols()) + " values a frame, '" +
                           takes[0].sequence->name + "' has " + std::to_string(dims));
    }
    if (!(t.sequence->frame_rate > 0)) {
      return invalid_input("viseme training: take '" + t.sequence->name + "' has no frame rate");
    }
    total += t.sequence->num_frames();
    for (const Segment& s : t.phones->segments) {
      const std::string p = normalize_phone(s.label);
      const std::string c = class_of(options.grouping, p);
      phone_to_label.emplace(p, c);
      class_labels.insert(c);
    }
  }
  // The shape model of every training frame, stacked.
  Frames stacked(total, dims);
  long row = 0;
  for (const TrainingTake& t : takes) {
    stacked.middleRows(row, t.sequence->num_frames()) = t.sequence->frames;
    row += t.sequence->num_frames();
  }
  StatusOr<shape::ShapeModel> shape = shape::fit_shape_model(stacked, options.pca);
  if (!shape.ok()) return shape.status().with_context("viseme training: shape model");

  VisemeModel model;
  model.shape = *std::move(shape);
  model.topology = takes[0].sequence->topology;
  model.grouping_name = options.grouping_name.empty() ? "phones" : options.grouping_name;
  std::map<std::string, int> index;
  for (const std::string& c : class_labels) {
    index.emplace(c, static_cast<int>(model.classes.size()));
    model.classes.push_back({c, {}, {}, {}, {}, 0});
  }
  for (const auto& [p, c] : phone_to_label) model.phone_class.emplace(p, index.at(c));
  const int silence = index.at(std::string(kSilence));

  const int classes = static_cast<int>(model.classes.size());
  const int k = model.shape.size();
  std::vector<PreparedTake> prepared;
  Eigen::MatrixXd prior = Eigen::MatrixXd::Zero(classes, k);
  std::vector<std::vector<Eigen::VectorXd>> centres(classes);
  for (const TrainingTake& t : takes) {
    StatusOr<std::vector<Placed>> segs = place(*t.phones, model, silence, UnknownPhone::kError);
    if (!segs.ok()) return segs.status();
    PreparedTake p;
    p.segs = *std::move(segs);
    p.frame_rate = t.sequence->frame_rate;
    p.coefficients = model.shape.project(t.sequence->frames);
    const int f = t.sequence->num_frames();
    for (const Placed& s : p.segs) {
      const int c = static_cast<int>(std::lround(s.centre * p.frame_rate));
      if (c >= f) {
        return invalid_input(t.phones->name + ": a segment centred at " + seconds(s.centre) +
                             " s lies beyond the take '" + t.sequence->name + "' (" +
                             std::to_string(f) + " frames at " + seconds(p.frame_rate) + " fps)");
      }
      centres[s.cls].push_back(p.coefficients.row(c).transpose());
    }
    prepared.push_back(std::move(p));
  }
  // The articulatory basis, then every take and centre in it.
  {
    Eigen::MatrixXd stacked_b(total, k);
    long r = 0;
    for (const PreparedTake& p : prepared) {
      stacked_b.middleRows(r, p.coefficients.rows()) = p.coefficients;
      r += p.coefficients.rows();
    }
    model.mixing = Eigen::MatrixXd::Identity(k, k);
    model.unmixing = Eigen::MatrixXd::Identity(k, k);
    model.offset = Eigen::VectorXd::Zero(k);
    model.basis = "pca";
    if (options.basis == VisemeTrainOptions::Basis::kIca && k > 1) {
      ica::FastIcaOptions io;
      io.max_iterations = 2000;
      io.tolerance = 1e-6;
      StatusOr<ica::FastIcaResult> ic = ica::fast_ica(stacked_b, io);
      if (!ic.ok()) return ic.status().with_context("viseme training: independent components");
      if (!ic->converged) {
        return not_converged("viseme training: FastICA on the " + std::to_string(k) +
                             " shape coefficients did not converge in " +
                             std::to_string(io.max_iterations) +
                             " iterations (train with the pca basis)");
      }
      model.mixing = ic->mixing;
      model.unmixing = ic->unmixing;
      model.offset = ic->mean;
      model.basis = "ica";
    }
    const Eigen::RowVectorXd off = model.offset.transpose();
    for (PreparedTake& p : prepared) {
      p.coefficients = (p.coefficients.rowwise() - off) * model.unmixing.transpose();
    }
    for (auto& list : centres) {
      for (Eigen::VectorXd& v : list) v = model.unmixing * (v - model.offset);
    }
  }
  std::vector<int> segments(classes, 0);
  for (int c = 0; c < classes; ++c) {
    segments[c] = static_cast<int>(centres[c].size());
    model.classes[c].segments = segments[c];
    if (centres[c].empty()) continue;
    Eigen::VectorXd m = Eigen::VectorXd::Zero(k);
    for (const Eigen::VectorXd& v : centres[c]) m += v;
    prior.row(c) = (m / static_cast<double>(centres[c].size())).transpose();
  }

  // Each component on its own (in parallel: the fits are independent and deterministic).
  Eigen::MatrixXd targets(classes, k), log_alpha(classes, k), scales(classes, k);
  Eigen::VectorXd errors(k);
  model.coarticulation.assign(static_cast<size_t>(k), Coarticulation{});
  tbb::parallel_for(0, k, [&](int j) {
    Fitter fit;
    fit.takes = &prepared;
    fit.component = j;
    fit.classes = classes;
    fit.prior = prior.col(j);
    fit.ridge = options.ridge;
    Eigen::VectorXd la, sc, t;
    errors(j) = fit_component(fit, options, segments, la, sc, model.coarticulation[j], t);
    scales.col(j) = sc;
    targets.col(j) = t;
    log_alpha.col(j) = la;
  });
  const double best = errors.sum();
  for (int c = 0; c < classes; ++c) {
    VisemeClass& vc = model.classes[c];
    vc.target = targets.row(c).transpose();
    vc.dominance = log_alpha.row(c).transpose().array().exp();
    vc.width = scales.row(c).transpose();
    vc.spread = Eigen::VectorXd::Zero(k);
    for (const Eigen::VectorXd& v : centres[c]) vc.spread += (v - vc.target).cwiseAbs2();
    if (!centres[c].empty()) vc.spread = (vc.spread / static_cast<double>(centres[c].size())).cwiseSqrt();
  }
  // The closure constraint: at the centres of the training bilabials, the real parameters as an
  // affine function of the predicted ones (ridge least squares). Needs more centres than
  // unknowns per component; otherwise the model has none.
  {
    const std::vector<bool> bilabial = bilabial_classes(model);
    std::vector<Eigen::VectorXd> predicted, real;
    for (const PreparedTake& t : prepared) {
      const int f = static_cast<int>(t.coefficients.rows());
      const Eigen::MatrixXd pred = predict_parameters(model, t.segs, f, t.frame_rate);
      for (const Placed& seg : t.segs) {
        if (!bilabial[static_cast<size_t>(seg.cls)]) continue;
        const int c = std::min(f - 1, static_cast<int>(std::lround(seg.centre * t.frame_rate)));
        predicted.push_back(pred.row(c).transpose());
        real.push_back(t.coefficients.row(c).transpose());
      }
    }
    const int n = static_cast<int>(predicted.size());
    if (options.closure_constraint && n >= 2 * (k + 1)) {
      Eigen::MatrixXd x(n, k + 1), y(n, k);
      for (int i = 0; i < n; ++i) {
        x.row(i) << predicted[i].transpose(), 1.0;
        y.row(i) = real[i].transpose();
      }
      Eigen::MatrixXd xtx = x.transpose() * x;
      const double lambda = options.ridge * std::max(xtx.trace() / (k + 1), 1e-12);
      xtx.diagonal().head(k).array() += lambda;  // the offset is not shrunk
      const Eigen::MatrixXd theta = xtx.ldlt().solve(x.transpose() * y);  // (k + 1) x k
      model.closure.gain = theta.topRows(k).transpose();
      model.closure.offset = theta.row(k).transpose();
    }
  }
  // Back-off: untrained phones borrow the class of a trained phone of their group.
  for (const auto& [phone, group] : options.backoff) {
    if (model.phone_class.count(phone) != 0) continue;
    std::string chosen;
    int most = 0;
    for (const auto& [other, other_group] : options.backoff) {
      auto it = model.phone_class.find(other);
      if (other_group != group || it == model.phone_class.end()) continue;
      const int n = model.classes[it->second].segments;
      if (n > most) {
        most = n;
        chosen = other;
      }
    }
    if (most == 0) continue;
    model.phone_class.emplace(phone, model.phone_class.at(chosen));
    model.backed_off.emplace(phone, chosen);
  }
  double baseline = 0.0;  // the mean face, in the same parameters
  for (const PreparedTake& t : prepared) {
    baseline += (t.coefficients.rowwise() + (model.unmixing * model.offset).transpose()).squaredNorm();
  }
  model.report.takes = static_cast<int>(takes.size());
  model.report.frames = total;
  model.report.rms_coefficient_error = std::sqrt(best / static_cast<double>(total));
  model.report.rms_baseline = std::sqrt(baseline / static_cast<double>(total));
  for (const TrainingTake& t : takes) model.training_takes.push_back(t.sequence->name);
  return model;
}

StatusOr<Eigen::MatrixXd> synthesize_coefficients(const VisemeModel& model, const Annotation& phones,
                                                  double frame_rate, UnknownPhone unknown) {
  if (!(frame_rate > 0) || !std::isfinite(frame_rate)) {
    return invalid_input("synthesis: frame rate must be > 0, got " + seconds(frame_rate));
  }
  const int silence = model.find_class(kSilence);
  const int classes = static_cast<int>(model.classes.size());
  if (silence < 0 || classes == 0) return invalid_input("synthesis: the viseme model has no silence class");
  StatusOr<std::vector<Placed>> segs = place(phones, model, silence, unknown);
  if (!segs.ok()) return segs.status();
  const double duration = segs->back().centre + segs->back().half;
  const int frames = frames_for(duration, frame_rate);
  const int k = model.shape.size();
  if (static_cast<int>(model.coarticulation.size()) != k) {
    return invalid_input("synthesis: the viseme model has " +
                         std::to_string(model.coarticulation.size()) +
                         " coarticulation entries for " + std::to_string(k) + " components");
  }
  Eigen::MatrixXd out = predict_parameters(model, *segs, frames, frame_rate);
  apply_closure(model, *segs, frame_rate, out);
  Eigen::MatrixXd b = out * model.mixing.transpose();
  b.rowwise() += model.offset.transpose();
  return b;
}

StatusOr<Sequence> synthesize(const VisemeModel& model, const Annotation& phones, double frame_rate,
                              UnknownPhone unknown) {
  StatusOr<Eigen::MatrixXd> b = synthesize_coefficients(model, phones, frame_rate, unknown);
  if (!b.ok()) return b.status();
  Sequence out;
  out.frames = model.shape.reconstruct(*b);
  out.frame_rate = frame_rate;
  out.topology = model.topology;
  out.name = phones.name;
  return out;
}

SynthesisScore score_synthesis(const Frames& synthesized, const Sequence& real,
                               const Annotation& phones, const Eigen::VectorXf& mean,
                               std::optional<MouthPoints> mouth) {
  SynthesisScore s;
  s.name = real.name;
  s.correlation = s.mouth_correlation = std::numeric_limits<double>::quiet_NaN();
  if (synthesized.cols() != real.frames.cols() || mean.size() != real.frames.cols()) {
    s.mean_point_error = s.baseline_point_error = std::numeric_limits<double>::quiet_NaN();
    return s;  // frames of another face: nothing to compare
  }
  const int f = static_cast<int>(std::min<Eigen::Index>(synthesized.rows(), real.frames.rows()));
  const int n = real.num_points();
  s.frames = f;
  double err = 0.0, base = 0.0;
  Eigen::ArrayXd a(static_cast<Eigen::Index>(f) * 3 * n), b(a.size());
  for (int t = 0; t < f; ++t) {
    for (int p = 0; p < n; ++p) {
      const Eigen::Vector3f x = synthesized.row(t).segment<3>(3 * p).transpose();
      const Eigen::Vector3f y = real.frames.row(t).segment<3>(3 * p).transpose();
      const Eigen::Vector3f m = mean.segment<3>(3 * p);
      err += (x - y).norm();
      base += (m - y).norm();
      for (int d = 0; d < 3; ++d) {
        const Eigen::Index i = (static_cast<Eigen::Index>(t) * n + p) * 3 + d;
        a(i) = x(d) - m(d);
        b(i) = y(d) - m(d);
      }
    }
  }
  const double count = std::max(1.0, static_cast<double>(f) * n);
  s.mean_point_error = err / count;
  s.baseline_point_error = base / count;
  s.correlation = pearson(a, b);
  if (mouth && mouth->upper >= 0 && mouth->lower >= 0 && mouth->upper < n && mouth->lower < n) {
    const Eigen::ArrayXd os =
        expression::point_distance(synthesized.topRows(f), mouth->upper, mouth->lower).array();
    const Eigen::ArrayXd orl =
        expression::point_distance(real.frames.topRows(f), mouth->upper, mouth->lower).array();
    s.mouth_correlation = pearson(os, orl);
    s.mean_opening = orl.mean();
    for (const Segment& seg : phones.segments) {
      if (!is_bilabial(seg.label)) continue;
      const int t = static_cast<int>(std::lround(0.5 * (seg.start + seg.end) * real.frame_rate));
      if (t < 0 || t >= f) continue;
      ++s.bilabials;
      s.mean_bilabial_opening += os(t);
      s.max_bilabial_opening = std::max(s.max_bilabial_opening, os(t));
      s.real_max_bilabial_opening = std::max(s.real_max_bilabial_opening, orl(t));
    }
    if (s.bilabials > 0) s.mean_bilabial_opening /= s.bilabials;
  }
  return s;
}

StatusOr<std::vector<SynthesisScore>> leave_one_out(const std::vector<TrainingTake>& takes,
                                                    const VisemeTrainOptions& options,
                                                    std::optional<MouthPoints> mouth) {
  if (takes.size() < 2) return invalid_input("leave-one-out: at least 2 takes are needed");
  std::vector<SynthesisScore> scores;
  for (size_t held = 0; held < takes.size(); ++held) {
    std::vector<TrainingTake> train;
    for (size_t i = 0; i < takes.size(); ++i) {
      if (i != held) train.push_back(takes[i]);
    }
    StatusOr<VisemeModel> model = train_viseme_model(train, options);
    if (!model.ok()) return model.status();
    const TrainingTake& test = takes[held];
    StatusOr<Sequence> syn = synthesize(*model, *test.phones, test.sequence->frame_rate);
    if (!syn.ok()) return syn.status().with_context("held-out take '" + test.sequence->name + "'");
    scores.push_back(score_synthesis(syn->frames, *test.sequence, *test.phones, model->shape.mean, mouth));
  }
  return scores;
}

}  // namespace exvis::viseme
