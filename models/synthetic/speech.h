// Speech articulation from phones: timed gestures blended by dominance functions (coarticulation),
// and the seeded duration model that times a phone string.
//
// Coarticulation after Cohen & Massaro (1993): every gesture g pulls each speech parameter p
// towards its target with dominance
//   D_gp(t) = alpha_gp exp(-(max(0, |t - c_g| - h_g) / w_p)^2),
// flat (= alpha_gp) over the plateau |t - c_g| <= h_g around the gesture's centre c_g, then
// decaying with the anticipatory width w_p before the centre and the carry-over width after it.
// The parameter is the dominance-weighted mean of the targets: p(t) = sum D T / sum D.
// Bilabial closure dominance (200) dwarfs every other (<= 2), so the lips seal at each p, b, m
// whatever the neighbours; lip rounding has the longest anticipation (120 ms), as in speech.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "base/sequence.h"
#include "base/status.h"
#include "models/synthetic/phones.h"

namespace exvis::synthetic {

// Widths w_p of the dominance decay in seconds, per speech parameter (phones.h order).
inline constexpr std::array<double, kNumSpeechParams> kAnticipationWidth = {0.060, 0.020, 0.120,
                                                                            0.080, 0.025};
inline constexpr std::array<double, kNumSpeechParams> kCarryoverWidth = {0.060, 0.020, 0.080, 0.060,
                                                                         0.025};
// A monophthong holds its targets over the middle half of its segment (h = duration / 4); each
// of a diphthong's two gestures over a tenth of it (h = duration / 10).
inline constexpr double kPlateauFraction = 0.25;
inline constexpr double kDiphthongPlateauFraction = 0.10;

// One gesture placed in time.
struct TimedGesture {
  double centre = 0.0;   // s
  double plateau = 0.0;  // s, half-width h of the flat top
  std::array<double, kNumSpeechParams> target{};
  std::array<double, kNumSpeechParams> dominance{};
};

// The gestures of one utterance in time order; silence fills the gaps between segments and the
// time before the first one.
struct SpeechPlan {
  std::vector<TimedGesture> gestures;
  double duration = 0.0;  // s, end of the last segment
  double reach = 0.0;     // s, beyond this distance from its centre a gesture has no effect
};

// Checks the annotation (labels known, times finite, start < end, in order, not overlapping)
// and places the gestures. Errors name the annotation, the segment index and its times:
// "take.TextGrid: segment 4 (0.420-0.510 s): unknown phone 'xx'; expected one of aa ae ...".
StatusOr<SpeechPlan> plan_speech(const Annotation& phones);

// Speech parameters at the given times (s on the annotation's time line): T x kNumSpeechParams,
// row = time, columns in phones.h order (jaw mm, lip closure, rounding, spreading, labiodental).
Eigen::MatrixXd speech_parameters(const SpeechPlan& plan,
                                  const Eigen::Ref<const Eigen::VectorXd>& times);

// The seeded duration model: each phone lasts mean_duration(class) times a log-normal jitter,
// the last vowel of the utterance is lengthened (phrase-final lengthening), and silences of
// lead / tail seconds frame the utterance.
struct DurationOptions {
  double jitter = 0.15;            // standard deviation of log(duration / mean), in [0, 1]
  double tempo = 1.0;              // > 1 speaks faster: every phone duration is divided by it
  double lead_silence = 0.45;      // s, before the first phone
  double tail_silence = 0.45;      // s, after the last phone
  double final_lengthening = 1.3;  // factor on the last vowel
  double min_duration = 0.030;     // s, no phone is shorter
};

// A contiguous phone annotation starting at 0 s: "sil", the phones, "sil" (a silence is left
// out when its length is 0). Phones may carry stress digits or capitals; the segments carry the
// inventory's labels ("AA1" -> "aa", "sp" -> "sil"). Unknown labels fail with their position:
// "<name>: phone 5 of 19: unknown phone 'xx'; expected one of ...".
StatusOr<Annotation> time_phones(const std::vector<std::string>& phones,
                                 const DurationOptions& options, uint64_t seed,
                                 const std::string& name);

}  // namespace exvis::synthetic
