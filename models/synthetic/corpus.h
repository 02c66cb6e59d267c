// The built-in synthetic talking-face corpus with known truth, and synthesis from any phone
// annotation: what `exvis demo` and the tests run on, with nothing to download.
//
// For each built-in sentence the corpus holds a neutral take and one take per expression. An
// expressive take says the same phones with the same durations, through a known smooth time
// warp (tempo 0.85-1.15 and a slow non-uniform part, local rate within [0.8, 1.25]): its
// speech parameters at frame time t are exactly the neutral speech parameters at neutral time
// warp(t). The expression intensity rises, sustains with a slow wobble and falls; expression and
// speech interact non-linearly in the mesh (pose.h), and small seeded noise is added.
//
// Example:
//   StatusOr<Corpus> corpus = make_corpus({});          // 8 sentences x {neutral, happy, sad,
//   angry} const Take& happy = corpus->takes[1];                 // s01 happy
//   happy.sequence.frames;                                // T x 3n mm at 30 fps, with topology
//   happy.warp[t];                                        // neutral time (s) of frame t
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "base/sequence.h"
#include "base/status.h"
#include "models/synthetic/expression.h"
#include "models/synthetic/face_model.h"
#include "models/synthetic/speech.h"
#include "models/synthetic/time_warp.h"

namespace exvis::synthetic {

struct CorpusOptions {
  // Built-in sentences, in table order; beyond the 14 built-in ones they repeat with new
  // durations and ids "s01_r2", "s02_r2", ...
  int sentences = 8;
  // Expressive styles besides the neutral take (which every sentence has).
  std::vector<std::string> expressions = {"happy", "sad", "angry"};
  int vertices = 3000;       // approximate mesh size (FaceOptions::vertices)
  uint64_t face_seed = 0;    // FaceOptions::seed: 0 = canonical proportions
  bool landmarks68 = false;  // sequences hold the 68 iBUG landmarks (T x 204), no topology
  double frame_rate = 30.0;  // frames per second
  double noise_mm = 0.05;    // standard deviation of per-coordinate noise, mm
  bool time_warp = true;     // false: expressive takes keep the neutral timing (identity warp)
  uint64_t seed = 1;         // durations, warps, intensity envelopes, noise
};

struct Take {
  std::string sentence_id;  // "s01"
  std::string text;         // "kids are talking by the door"
  std::string expression;   // "neutral", "happy", ...
  Sequence sequence;        // T x 3n frames (mm), frame t at t / frame_rate s; name "s01_happy"
  Annotation annotation;    // phones on this take's time line, s
  Eigen::MatrixXd speech_truth;      // T x kNumSpeechParams (phones.h), before the interaction
  Eigen::MatrixXd expression_truth;  // T x kNumExpressionParams (expression.h)
  Eigen::VectorXd intensity;         // T, expression intensity (0 for neutral)
  Eigen::VectorXd warp;              // T, neutral time (s) of each frame; t / fps for neutral
  TimeWarp time_warp = TimeWarp::identity(1.0);  // the warp itself (inverse: expressive_time)
  ExpressionTrack track;                         // the envelope that made `intensity`
};

struct Corpus {
  FaceModel face;
  std::vector<Take> takes;  // per sentence: neutral, then the expressions in options order
  CorpusOptions options;

  // The take of a sentence in a style, or nullptr.
  const Take* find(const std::string& sentence_id, const std::string& expression) const;
};

// Fails on options out of range or unknown / repeated / "neutral" expressions, naming them.
StatusOr<Corpus> make_corpus(const CorpusOptions& options = {});

struct AnimateOptions {
  double frame_rate = 30.0;  // frames per second
  double noise_mm = 0.0;     // standard deviation of per-coordinate noise, mm
  uint64_t seed = 1;         // noise
  bool landmarks68 = false;  // output the 68 landmarks instead of the mesh
};

// A synthesized utterance with its truth.
struct Performance {
  Sequence sequence;                 // T x 3n (or T x 204), frame t at t / frame_rate s
  Eigen::MatrixXd speech_truth;      // T x kNumSpeechParams
  Eigen::MatrixXd expression_truth;  // T x kNumExpressionParams
  Eigen::VectorXd intensity;         // T
};

// The face saying any phone annotation (ARPAbet, as plan_speech accepts) with an expression.
// Frames cover [0, end of the last segment). Unknown phones fail naming the annotation, segment
// and times (plan_speech); a bad track or option names the field.
StatusOr<Performance> perform(const FaceModel& face, const Annotation& phones,
                              const ExpressionTrack& track, const AnimateOptions& options = {});
StatusOr<Sequence> animate(const FaceModel& face, const Annotation& phones,
                           const ExpressionTrack& track, const AnimateOptions& options = {});

// The number of frames of a take lasting `duration` seconds: ceil(duration * fps), at least 1.
int frame_count(double duration, double frame_rate);

}  // namespace exvis::synthetic
