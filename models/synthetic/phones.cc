// The ARPAbet inventory as a constant table: targets and dominances per phone (phones.h).
#include "models/synthetic/phones.h"

#include <algorithm>
#include <cctype>

namespace exvis::synthetic {
namespace {

constexpr double kWeak = 0.5;
constexpr double kNormal = 1.0;
constexpr double kVowelJaw = 1.5;
constexpr double kLabiodentalDominance = 30.0;

// A gesture with every parameter given: (target, dominance) per speech parameter.
constexpr Gesture gesture(double position, double jaw, double jaw_dominance, double closure,
                          double closure_dominance, double rounding, double rounding_dominance,
                          double spreading, double spreading_dominance, double labiodental,
                          double labiodental_dominance) {
  Gesture g;
  g.position = position;
  g.target = {jaw, closure, rounding, spreading, labiodental};
  g.dominance = {jaw_dominance, closure_dominance, rounding_dominance, spreading_dominance,
                 labiodental_dominance};
  return g;
}

// Vowels set the jaw strongly and the lip shape normally; the lips are apart.
constexpr Gesture vowel(double position, double jaw, double rounding, double spreading) {
  return gesture(position, jaw, kVowelJaw, 0.0, kNormal, rounding, kNormal, spreading, kNormal, 0.0,
                 kNormal);
}

// Lingual consonants: the jaw rises, the lips part, their shape is left to the vowels around.
constexpr Gesture lingual(double jaw, double jaw_dominance) {
  return gesture(0.5, jaw, jaw_dominance, 0.0, kNormal, 0.0, kUnspecified, 0.0, kUnspecified, 0.0,
                 kNormal);
}

constexpr Phone monophthong(std::string_view label, PhoneClass phone_class, Gesture g) {
  Phone p;
  p.label = label;
  p.phone_class = phone_class;
  p.num_gestures = 1;
  p.gestures = {g, g};
  return p;
}

// A diphthong moves from its first vowel quality (at 30 % of the segment) to its second (80 %).
constexpr Phone diphthong(std::string_view label, Gesture first, Gesture second) {
  Phone p;
  p.label = label;
  p.phone_class = PhoneClass::kDiphthong;
  p.num_gestures = 2;
  first.position = 0.3;
  second.position = 0.8;
  p.gestures = {first, second};
  return p;
}

using C = PhoneClass;

// Jaw targets in mm of chin drop; 0..1 for the lip parameters. Values chosen so that open vowels
// open the inner lips by about 8-12 mm, close vowels by 3-5 mm, as in recordings of read speech.
constexpr Gesture kBilabial = gesture(0.5, 1.5, 0.8, 1.0, kClosureDominance, 0.0, kUnspecified, 0.0,
                                      kUnspecified, 0.0, kNormal);
constexpr Gesture kLabiodental = gesture(0.5, 2.0, 0.8, 0.0, kNormal, 0.0, kUnspecified, 0.0,
                                         kUnspecified, 1.0, kLabiodentalDominance);
constexpr Gesture kSibilant =
    gesture(0.5, 1.5, 0.8, 0.0, kNormal, 0.0, kUnspecified, 0.3, kWeak, 0.0, kNormal);
constexpr Gesture kPostalveolar =
    gesture(0.5, 2.0, 0.7, 0.0, kNormal, 0.7, 1.2, 0.0, kWeak, 0.0, kNormal);
// At rest the lips close loosely and relax; weakly, so vowels next to a pause reach their targets.
constexpr Gesture kSilenceGesture =
    gesture(0.5, 0.3, kWeak, 1.0, 0.3, 0.0, 0.1, 0.0, 0.1, 0.0, 0.3);

constexpr std::array<Phone, 40> kInventory = {
    monophthong("aa", C::kLongVowel, vowel(0.5, 12.0, 0.0, 0.1)),
    monophthong("ae", C::kLongVowel, vowel(0.5, 10.0, 0.0, 0.5)),
    monophthong("ah", C::kShortVowel, vowel(0.5, 7.0, 0.0, 0.1)),
    monophthong("ao", C::kLongVowel, vowel(0.5, 10.0, 0.55, 0.0)),
    diphthong("aw", vowel(0.3, 11.0, 0.0, 0.1), vowel(0.8, 4.0, 0.8, 0.0)),
    diphthong("ay", vowel(0.3, 11.0, 0.0, 0.1), vowel(0.8, 3.5, 0.0, 0.8)),
    monophthong("b", C::kStop, kBilabial),
    monophthong("ch", C::kAffricate, kPostalveolar),
    monophthong("d", C::kStop, lingual(2.5, 0.6)),
    monophthong("dh", C::kFricative, lingual(3.0, 0.8)),
    monophthong("eh", C::kShortVowel, vowel(0.5, 7.0, 0.0, 0.4)),
    monophthong("er", C::kLongVowel, vowel(0.5, 5.0, 0.4, 0.0)),
    diphthong("ey", vowel(0.3, 7.0, 0.0, 0.4), vowel(0.8, 3.5, 0.0, 0.8)),
    monophthong("f", C::kFricative, kLabiodental),
    monophthong("g", C::kStop, lingual(3.5, 0.5)),
    monophthong(
        "hh", C::kAspirate,
        gesture(0.5, 4.0, 0.1, 0.0, kWeak, 0.0, kUnspecified, 0.0, kUnspecified, 0.0, kWeak)),
    monophthong("ih", C::kShortVowel, vowel(0.5, 4.5, 0.0, 0.6)),
    monophthong("iy", C::kLongVowel, vowel(0.5, 3.0, 0.0, 1.0)),
    monophthong("jh", C::kAffricate, kPostalveolar),
    monophthong("k", C::kStop, lingual(3.5, 0.5)),
    monophthong("l", C::kLiquid, lingual(2.5, 0.6)),
    monophthong("m", C::kNasal, kBilabial),
    monophthong("n", C::kNasal, lingual(2.5, 0.6)),
    monophthong("ng", C::kNasal, lingual(3.5, 0.5)),
    diphthong("ow", vowel(0.3, 8.0, 0.55, 0.0), vowel(0.8, 4.0, 0.9, 0.0)),
    diphthong("oy", vowel(0.3, 9.0, 0.6, 0.0), vowel(0.8, 3.5, 0.0, 0.7)),
    monophthong("p", C::kStop, kBilabial),
    monophthong("r", C::kLiquid,
                gesture(0.5, 3.0, 0.5, 0.0, kNormal, 0.5, kNormal, 0.0, kWeak, 0.0, kNormal)),
    monophthong("s", C::kFricative, kSibilant),
    monophthong("sh", C::kFricative, kPostalveolar),
    monophthong("sil", C::kSilence, kSilenceGesture),
    monophthong("t", C::kStop, lingual(2.5, 0.6)),
    monophthong("th", C::kFricative, lingual(3.0, 0.8)),
    monophthong("uh", C::kShortVowel, vowel(0.5, 4.5, 0.5, 0.0)),
    monophthong("uw", C::kLongVowel, vowel(0.5, 3.0, 1.0, 0.0)),
    monophthong("v", C::kFricative, kLabiodental),
    monophthong("w", C::kGlide,
                gesture(0.5, 2.0, 0.7, 0.0, kNormal, 1.0, 2.0, 0.0, kNormal, 0.0, kNormal)),
    monophthong("y", C::kGlide,
                gesture(0.5, 2.0, 0.7, 0.0, kNormal, 0.0, kWeak, 0.6, kNormal, 0.0, kNormal)),
    monophthong("z", C::kFricative, kSibilant),
    monophthong("zh", C::kFricative, kPostalveolar),
};

}  // namespace

std::span<const Phone> phone_inventory() { return kInventory; }

const Phone* find_phone(std::string_view label) {
  std::string key(label);
  std::transform(key.begin(), key.end(), key.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  // CMU and Montreal Forced Aligner labels carry lexical stress on vowels: "AA1".
  if (key.size() > 1 && key.back() >= '0' && key.back() <= '2') key.pop_back();
  if (key.empty() || key == "sp" || key == "pau") key = "sil";
  const auto it =
      std::lower_bound(kInventory.begin(), kInventory.end(), key,
                       [](const Phone& p, const std::string& k) { return p.label < k; });
  if (it == kInventory.end() || it->label != key) return nullptr;
  return &*it;
}

std::string known_phone_labels() {
  std::string text;
  for (const Phone& phone : kInventory) {
    if (phone.phone_class == PhoneClass::kSilence) continue;
    if (!text.empty()) text += ' ';
    text += phone.label;
  }
  return text + ", silence: sil sp pau ''";
}

double mean_duration(PhoneClass phone_class) {
  switch (phone_class) {
    case PhoneClass::kSilence:
      return 0.45;
    case PhoneClass::kShortVowel:
      return 0.070;
    case PhoneClass::kLongVowel:
      return 0.110;
    case PhoneClass::kDiphthong:
      return 0.150;
    case PhoneClass::kStop:
      return 0.065;
    case PhoneClass::kAffricate:
      return 0.095;
    case PhoneClass::kFricative:
      return 0.085;
    case PhoneClass::kNasal:
      return 0.060;
    case PhoneClass::kLiquid:
      return 0.055;
    case PhoneClass::kGlide:
      return 0.055;
    case PhoneClass::kAspirate:
      return 0.050;
  }
  return 0.08;
}

}  // namespace exvis::synthetic
