// Dominance-blended speech parameters and the phone duration model (speech.h).
#include "models/synthetic/speech.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "models/synthetic/random.h"

namespace exvis::synthetic {
namespace {

// exp(-25): a gesture this many widths beyond its plateau contributes nothing measurable.
constexpr double kReachWidths = 5.0;
// Gaps between segments shorter than this are rounding, not pauses.
constexpr double kGapTolerance = 1e-6;

std::string format_seconds(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3f", value);
  return buffer;
}

std::string segment_where(const Annotation& phones, size_t index) {
  const Segment& s = phones.segments[index];
  const std::string name = phones.name.empty() ? "phone annotation" : phones.name;
  return name + ": segment " + std::to_string(index) + " (" + format_seconds(s.start) + "-" +
         format_seconds(s.end) + " s)";
}

void add_phone(const Phone& phone, double start, double end, std::vector<TimedGesture>& out) {
  const double duration = end - start;
  const double plateau =
      (phone.num_gestures == 1 ? kPlateauFraction : kDiphthongPlateauFraction) * duration;
  for (int i = 0; i < phone.num_gestures; ++i) {
    const Gesture& g = phone.gestures[i];
    out.push_back({start + g.position * duration, plateau, g.target, g.dominance});
  }
}

}  // namespace

StatusOr<SpeechPlan> plan_speech(const Annotation& phones) {
  if (phones.segments.empty()) {
    return invalid_input((phones.name.empty() ? "phone annotation" : phones.name) +
                         ": no segments; at least one phone expected");
  }
  const Phone* silence = find_phone("sil");
  SpeechPlan plan;
  plan.gestures.reserve(phones.segments.size() * 2 + 2);
  double previous_end = 0.0;
  for (size_t i = 0; i < phones.segments.size(); ++i) {
    const Segment& s = phones.segments[i];
    if (!std::isfinite(s.start) || !std::isfinite(s.end) || s.start < 0.0 || s.end <= s.start) {
      return invalid_input(segment_where(phones, i) +
                           ": times must be finite with 0 <= start < end");
    }
    if (s.start < previous_end - kGapTolerance) {
      return invalid_input(segment_where(phones, i) +
                           ": starts before the previous segment ends (" +
                           format_seconds(previous_end) +
                           " s); segments must be in time order "
                           "and must not overlap");
    }
    const Phone* phone = find_phone(s.label);
    if (phone == nullptr) {
      return invalid_input(segment_where(phones, i) + ": unknown phone '" + s.label +
                           "'; expected one of " + known_phone_labels());
    }
    if (s.start > previous_end + kGapTolerance)
      add_phone(*silence, previous_end, s.start, plan.gestures);
    add_phone(*phone, s.start, s.end, plan.gestures);
    previous_end = s.end;
  }
  plan.duration = previous_end;
  // Diphthong gestures keep their order, so the centres are already sorted; the reach covers the
  // widest plateau plus the widest decay.
  double widest = 0.0;
  for (int p = 0; p < kNumSpeechParams; ++p) {
    widest = std::max({widest, kAnticipationWidth[p], kCarryoverWidth[p]});
  }
  double plateau = 0.0;
  for (const TimedGesture& g : plan.gestures) plateau = std::max(plateau, g.plateau);
  plan.reach = plateau + kReachWidths * widest;
  return plan;
}

Eigen::MatrixXd speech_parameters(const SpeechPlan& plan,
                                  const Eigen::Ref<const Eigen::VectorXd>& times) {
  Eigen::MatrixXd out(times.size(), kNumSpeechParams);
  const std::vector<TimedGesture>& gestures = plan.gestures;
  for (Eigen::Index row = 0; row < times.size(); ++row) {
    const double t = times[row];
    const auto first =
        std::lower_bound(gestures.begin(), gestures.end(), t - plan.reach,
                         [](const TimedGesture& g, double value) { return g.centre < value; });
    std::array<double, kNumSpeechParams> weighted{};
    std::array<double, kNumSpeechParams> total{};
    const TimedGesture* nearest = nullptr;
    double nearest_distance = std::numeric_limits<double>::infinity();
    for (auto it = first; it != gestures.end() && it->centre <= t + plan.reach; ++it) {
      const double offset = t - it->centre;  // < 0: the gesture is still to come (anticipation)
      const double beyond = std::max(0.0, std::abs(offset) - it->plateau);
      if (std::abs(offset) < nearest_distance) {
        nearest_distance = std::abs(offset);
        nearest = &*it;
      }
      for (int p = 0; p < kNumSpeechParams; ++p) {
        const double width = offset < 0.0 ? kAnticipationWidth[p] : kCarryoverWidth[p];
        const double x = beyond / width;
        const double dominance = it->dominance[p] * std::exp(-x * x);
        weighted[p] += dominance * it->target[p];
        total[p] += dominance;
      }
    }
    for (int p = 0; p < kNumSpeechParams; ++p) {
      if (total[p] > 1e-300) {
        out(row, p) = weighted[p] / total[p];
      } else if (nearest != nullptr) {
        out(row, p) = nearest->target[p];
      } else {
        // Outside the utterance by more than the reach: the last (or first) gesture holds.
        out(row, p) = (t < 0.0 ? gestures.front() : gestures.back()).target[p];
      }
    }
  }
  return out;
}

StatusOr<Annotation> time_phones(const std::vector<std::string>& phones,
                                 const DurationOptions& options, uint64_t seed,
                                 const std::string& name) {
  const std::string where = name.empty() ? "phones" : name;
  if (!(options.jitter >= 0.0 && options.jitter <= 1.0) || !(options.tempo > 0.0) ||
      !std::isfinite(options.tempo) || !(options.lead_silence >= 0.0) ||
      !(options.tail_silence >= 0.0) || !(options.final_lengthening > 0.0) ||
      !(options.min_duration > 0.0) ||
      !std::isfinite(options.lead_silence + options.tail_silence + options.final_lengthening)) {
    return invalid_input(where +
                         ": duration options out of range (jitter in [0, 1], tempo, "
                         "final_lengthening and min_duration > 0, silences >= 0, all finite)");
  }
  if (phones.empty()) return invalid_input(where + ": no phones to time");
  std::vector<const Phone*> resolved;
  resolved.reserve(phones.size());
  int last_vowel = -1;
  for (size_t i = 0; i < phones.size(); ++i) {
    const Phone* phone = find_phone(phones[i]);
    if (phone == nullptr) {
      return invalid_input(where + ": phone " + std::to_string(i + 1) + " of " +
                           std::to_string(phones.size()) + ": unknown phone '" + phones[i] +
                           "'; expected one of " + known_phone_labels());
    }
    const PhoneClass c = phone->phone_class;
    if (c == PhoneClass::kShortVowel || c == PhoneClass::kLongVowel ||
        c == PhoneClass::kDiphthong) {
      last_vowel = static_cast<int>(i);
    }
    resolved.push_back(phone);
  }
  Random random(seed);
  Annotation annotation;
  annotation.name = name;
  double t = 0.0;
  if (options.lead_silence > 0.0) {
    annotation.segments.push_back({"sil", 0.0, options.lead_silence});
    t = options.lead_silence;
  }
  for (size_t i = 0; i < resolved.size(); ++i) {
    // Log-normal jitter, clamped to 3 standard deviations so no draw is absurd.
    const double z = std::clamp(random.normal(), -3.0, 3.0);
    double duration = mean_duration(resolved[i]->phone_class) * std::exp(options.jitter * z);
    if (static_cast<int>(i) == last_vowel) duration *= options.final_lengthening;
    duration = std::max(options.min_duration, duration / options.tempo);
    annotation.segments.push_back({std::string(resolved[i]->label), t, t + duration});
    t += duration;
  }
  if (options.tail_silence > 0.0)
    annotation.segments.push_back({"sil", t, t + options.tail_silence});
  return annotation;
}

}  // namespace exvis::synthetic
