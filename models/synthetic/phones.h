// The phone inventory of the synthetic face: ARPAbet phones (CMU dictionary, lower case) with
// their articulatory targets, coarticulation dominance and duration class.
//
// Articulatory (speech) parameters, one value each per frame (column order of speech truth):
//   kJaw          jaw drop at the chin, mm (0 = teeth together; about 12 for "aa")
//   kLipClosure   0..1, 1 = lips sealed (p, b, m), whatever the jaw does
//   kRounding     0..1, lip protrusion and narrowing (uw, w, ow, sh, ...)
//   kSpreading    0..1, lip corners drawn apart (iy, ih, ey, ...)
//   kLabiodental  0..1, 1 = lower lip raised and drawn back to the upper teeth (f, v)
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>

namespace exvis::synthetic {

inline constexpr int kNumSpeechParams = 5;
enum SpeechParam : int {
  kJaw = 0,
  kLipClosure = 1,
  kRounding = 2,
  kSpreading = 3,
  kLabiodental = 4
};
inline constexpr std::array<std::string_view, kNumSpeechParams> kSpeechParamNames = {
    "jaw", "lip_closure", "rounding", "spreading", "labiodental"};

// Duration classes of the duration model (see mean_duration).
enum class PhoneClass {
  kSilence,
  kShortVowel,
  kLongVowel,
  kDiphthong,
  kStop,
  kAffricate,
  kFricative,
  kNasal,
  kLiquid,
  kGlide,
  kAspirate,
};

// One articulatory gesture: where in the phone's segment it peaks, and per speech parameter the
// target and its dominance (Cohen & Massaro 1993: how strongly the gesture pulls the parameter
// towards its target against its neighbours). A dominance of kUnspecified leaves the parameter
// to the neighbours (the lips during k, t, hh ...).
struct Gesture {
  double position = 0.5;  // fraction of the segment, 0 = start, 1 = end
  std::array<double, kNumSpeechParams> target{};
  std::array<double, kNumSpeechParams> dominance{};
};

struct Phone {
  std::string_view label;  // "aa", "sil"
  PhoneClass phone_class = PhoneClass::kSilence;
  int num_gestures = 1;  // 2 for diphthongs (start and end vowel qualities)
  std::array<Gesture, 2> gestures{};
};

// The dominance levels of the inventory: unspecified < weak < normal < vowel jaw < labiodental
// < bilabial closure. The closure dominance is so large that a bilabial seals the lips at its
// centre whatever its neighbours are (the blend there is >= kClosureDominance / (that + 3)).
inline constexpr double kUnspecified = 0.05;
inline constexpr double kClosureDominance = 200.0;

// Every phone of the inventory (39 ARPAbet phones and silence), in alphabetical order.
std::span<const Phone> phone_inventory();

// The phone for a label: lower or upper case, with or without a stress digit ("AA1" = "aa");
// "sil", "sp", "pau" and "" are silence. nullptr for an unknown label.
const Phone* find_phone(std::string_view label);

// "aa ae ah ... zh, silence: sil sp pau ''": the accepted labels, for error messages.
std::string known_phone_labels();

// Mean duration of a phone class in seconds (conversational rate, about 12 phones a second).
double mean_duration(PhoneClass phone_class);

}  // namespace exvis::synthetic
