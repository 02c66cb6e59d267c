// Corpus generation and phone-driven synthesis (corpus.h). Takes are planned serially (all
// checks happen there) and rendered in parallel; each take draws from its own seed, so the
// result does not depend on the schedule.
#include "models/synthetic/corpus.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "models/synthetic/pose.h"
#include "models/synthetic/random.h"
#include "models/synthetic/sentences.h"

namespace exvis::synthetic {
namespace {

// Seed streams of derive_seed.
constexpr uint64_t kDurationStream = 1, kWarpStream = 2, kTrackStream = 3, kNoiseStream = 4;
// Local rate bounds of every expressive warp (neutral seconds per expressive second).
constexpr double kMinWarpRate = 0.8, kMaxWarpRate = 1.25;
constexpr int kMaxSentences = 10000;

// Tempo of a style relative to neutral (> 1: faster), before a +-3 % jitter per take.
double style_tempo(Expression e) {
  switch (e) {
    case Expression::kHappy:
      return 1.08;
    case Expression::kSad:
      return 0.88;
    case Expression::kAngry:
      return 1.12;
    case Expression::kNeutral:
      return 1.0;
  }
  return 1.0;
}

Status check_rate_and_noise(double frame_rate, double noise_mm, const char* where) {
  if (!(frame_rate > 0.0 && frame_rate <= 1000.0)) {
    return invalid_input(std::string(where) + ": frame_rate = " + std::to_string(frame_rate) +
                         ", expected frames per second in (0, 1000]");
  }
  if (!(noise_mm >= 0.0 && noise_mm <= 10.0)) {
    return invalid_input(std::string(where) + ": noise_mm = " + std::to_string(noise_mm) +
                         ", expected a standard deviation in [0, 10] mm");
  }
  return ok_status();
}

// The points a sequence carries: the rest pose and fields of the mesh or of its 68 landmarks.
struct Points {
  Eigen::RowVectorXf rest;  // 3m
  RowMatrixXf fields;       // kNumFields x 3m
  Topology topology;
};

Points points_of(const FaceModel& face, bool landmarks68) {
  Points p;
  if (!landmarks68) {
    p.rest = face.rest.transpose();
    p.fields = face.fields;
    p.topology = face.topology;
    return p;
  }
  const std::vector<int> indices(face.landmarks68.begin(), face.landmarks68.end());
  p.rest = select_points(face.rest.transpose(), indices);
  p.fields = select_points(face.fields, indices);
  return p;
}

struct Rendered {
  Frames frames;
  Eigen::MatrixXd speech, expression;
  Eigen::VectorXd intensity, warp;
};

// One take: frames at k / fps on the take's time line, speech read at the warped neutral times.
Rendered render(const FaceModel& face, const Points& points, const SpeechPlan& plan,
                const ExpressionTrack& track, const TimeWarp& warp, double frame_rate,
                double noise_mm, uint64_t noise_seed) {
  const double duration = warp.expressive_duration();
  const int frames = frame_count(duration, frame_rate);
  Eigen::VectorXd times(frames);
  Rendered r;
  r.warp.resize(frames);
  for (int k = 0; k < frames; ++k) {
    times[k] = k / frame_rate;
    r.warp[k] = warp.neutral_time(times[k]);
  }
  r.speech = speech_parameters(plan, r.warp);
  r.expression = expression_parameters(track, times, duration, &r.intensity);
  // The shapes are right by construction and the parameters finite, so this cannot fail.
  const Eigen::MatrixXd coefficients = *field_coefficients(face, r.speech, r.expression);
  // Most of the time goes into first touching the frames' memory (they are the bulk of the
  // corpus), not into the arithmetic; one product and one noise pass measured fastest.
  r.frames = coefficients.cast<float>() * points.fields;
  r.frames.rowwise() += points.rest;
  if (noise_mm > 0.0) {
    Random random(noise_seed);
    float* data = r.frames.data();
    const float noise = static_cast<float>(noise_mm);
    for (Eigen::Index i = 0; i < r.frames.size(); ++i) data[i] += noise * random.normal_float();
  }
  return r;
}

struct PlannedTake {
  int sentence = 0;
  Expression expression = Expression::kNeutral;
  uint64_t noise_seed = 0;
};

}  // namespace

int frame_count(double duration, double frame_rate) {
  return std::max(1, static_cast<int>(std::ceil(duration * frame_rate - 1e-9)));
}

const Take* Corpus::find(const std::string& sentence_id, const std::string& expression) const {
  for (const Take& take : takes) {
    if (take.sentence_id == sentence_id && take.expression == expression) return &take;
  }
  return nullptr;
}

StatusOr<Corpus> make_corpus(const CorpusOptions& options) {
  if (options.sentences < 1 || options.sentences > kMaxSentences) {
    return invalid_input("synthetic corpus: sentences = " + std::to_string(options.sentences) +
                         ", expected a count in [1, " + std::to_string(kMaxSentences) + "]");
  }
  if (Status s = check_rate_and_noise(options.frame_rate, options.noise_mm, "synthetic corpus");
      !s.ok()) {
    return s;
  }
  std::vector<Expression> styles;
  for (size_t i = 0; i < options.expressions.size(); ++i) {
    const std::string& name = options.expressions[i];
    StatusOr<Expression> e = parse_expression(name);
    if (!e.ok())
      return e.status().with_context("synthetic corpus: expressions[" + std::to_string(i) + "]");
    if (*e == Expression::kNeutral) {
      return invalid_input("synthetic corpus: expressions[" + std::to_string(i) +
                           "]: 'neutral' is always generated; list only expressive styles");
    }
    if (std::find(styles.begin(), styles.end(), *e) != styles.end()) {
      return invalid_input("synthetic corpus: expressions[" + std::to_string(i) + "]: '" + name +
                           "' is listed twice");
    }
    styles.push_back(*e);
  }
  StatusOr<FaceModel> face = make_face({options.vertices, options.face_seed});
  if (!face.ok()) return face.status().with_context("synthetic corpus");

  Corpus corpus;
  corpus.face = std::move(*face);
  corpus.options = options;
  const std::span<const Sentence> sentences = builtin_sentences();
  std::vector<SpeechPlan> plans;
  std::vector<PlannedTake> planned;
  const int styles_per_sentence = 1 + static_cast<int>(styles.size());
  corpus.takes.resize(static_cast<size_t>(options.sentences) * styles_per_sentence);
  for (int s = 0; s < options.sentences; ++s) {
    const Sentence& sentence = sentences[s % sentences.size()];
    const int repetition = s / static_cast<int>(sentences.size());
    std::string id(sentence.id);
    if (repetition > 0) id += "_r" + std::to_string(repetition + 1);
    StatusOr<Annotation> neutral = time_phones(split_phones(sentence.phones), DurationOptions{},
                                               derive_seed(options.seed, kDurationStream, s), id);
    if (!neutral.ok()) return neutral.status();
    StatusOr<SpeechPlan> plan = plan_speech(*neutral);
    if (!plan.ok()) return plan.status();

    for (int k = 0; k < styles_per_sentence; ++k) {
      const size_t index = static_cast<size_t>(s) * styles_per_sentence + k;
      const Expression style = k == 0 ? Expression::kNeutral : styles[k - 1];
      Take& take = corpus.takes[index];
      take.sentence_id = id;
      take.text = std::string(sentence.text);
      take.expression = std::string(expression_name(style));
      take.sequence.name = id + "_" + take.expression;
      take.track.expression = style;
      const double neutral_duration = plan->duration;
      take.time_warp = TimeWarp::identity(neutral_duration);
      if (style != Expression::kNeutral) {
        Random random(derive_seed(options.seed, kWarpStream, index));
        if (options.time_warp) {
          const double tempo = style_tempo(style) * (1.0 + 0.03 * random.uniform(-1.0, 1.0));
          // As uneven as the rate bounds allow, with a margin.
          const double room =
              std::max(0.0, std::min(1.0 - kMinWarpRate / tempo, kMaxWarpRate / tempo - 1.0));
          StatusOr<TimeWarp> warp = TimeWarp::make(neutral_duration, tempo, 0.85 * room,
                                                   random.uniform(0.0, 2.0 * std::numbers::pi),
                                                   random.uniform(0.0, 2.0 * std::numbers::pi));
          if (!warp.ok()) return warp.status().with_context(take.sequence.name);
          take.time_warp = *warp;
        }
        Random envelope(derive_seed(options.seed, kTrackStream, index));
        take.track.peak = envelope.uniform(0.85, 1.0);
        take.track.onset = envelope.uniform(0.3, 0.5);
        take.track.offset = envelope.uniform(0.3, 0.5);
        take.track.end_level = envelope.uniform(0.4, 0.7);
        take.track.fluctuation_hz = envelope.uniform(0.4, 0.8);
        take.track.phase = envelope.uniform(0.0, 2.0 * std::numbers::pi);
      }
      take.annotation.name = take.sequence.name;
      for (const Segment& segment : neutral->segments) {
        take.annotation.segments.push_back({segment.label,
                                            take.time_warp.expressive_time(segment.start),
                                            take.time_warp.expressive_time(segment.end)});
      }
      planned.push_back({s, style, derive_seed(options.seed, kNoiseStream, index)});
    }
    plans.push_back(std::move(*plan));
  }

  const Points points = points_of(corpus.face, options.landmarks68);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, corpus.takes.size()),
                    [&](const tbb::blocked_range<size_t>& range) {
                      for (size_t i = range.begin(); i != range.end(); ++i) {
                        Take& take = corpus.takes[i];
                        Rendered r = render(corpus.face, points, plans[planned[i].sentence],
                                            take.track, take.time_warp, options.frame_rate,
                                            options.noise_mm, planned[i].noise_seed);
                        take.sequence.frames = std::move(r.frames);
                        take.sequence.frame_rate = options.frame_rate;
                        take.sequence.topology = points.topology;
                        take.speech_truth = std::move(r.speech);
                        take.expression_truth = std::move(r.expression);
                        take.intensity = std::move(r.intensity);
                        take.warp = std::move(r.warp);
                      }
                    });
  return corpus;
}

StatusOr<Performance> perform(const FaceModel& face, const Annotation& phones,
                              const ExpressionTrack& track, const AnimateOptions& options) {
  if (Status s = check_rate_and_noise(options.frame_rate, options.noise_mm, "animate"); !s.ok())
    return s;
  if (Status s = check_track(track); !s.ok()) return s;
  StatusOr<SpeechPlan> plan = plan_speech(phones);
  if (!plan.ok()) return plan.status();
  const Points points = points_of(face, options.landmarks68);
  Rendered r = render(face, points, *plan, track, TimeWarp::identity(plan->duration),
                      options.frame_rate, options.noise_mm, options.seed);
  Performance p;
  p.sequence.frames = std::move(r.frames);
  p.sequence.frame_rate = options.frame_rate;
  p.sequence.topology = points.topology;
  p.sequence.name = phones.name.empty() ? "synthetic" : phones.name;
  p.speech_truth = std::move(r.speech);
  p.expression_truth = std::move(r.expression);
  p.intensity = std::move(r.intensity);
  return p;
}

StatusOr<Sequence> animate(const FaceModel& face, const Annotation& phones,
                           const ExpressionTrack& track, const AnimateOptions& options) {
  StatusOr<Performance> p = perform(face, phones, track, options);
  if (!p.ok()) return p.status();
  return std::move(p->sequence);
}

}  // namespace exvis::synthetic
