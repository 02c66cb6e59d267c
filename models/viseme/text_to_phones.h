// Phones from text through libespeak-ng: the phonemes espeak-ng speaks, timed by its own
// synthesis events, mapped onto ARPAbet by a table in data (espeak_arpabet.tsv), and the audio it
// synthesized, so that the face and the voice line up.
//
// Example:
//   StatusOr<SpokenText> spoken = speak_text("Kids are talking by the door", {});
//   spoken->phones;                          // ARPAbet segments in s, silence as "sil"
//   write_wav("out.wav", spoken->samples, spoken->sample_rate);
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "base/sequence.h"
#include "base/status.h"

namespace exvis::viseme {

struct SpeakOptions {
  std::string voice = "en-us";  // espeak-ng voice name
  int rate = 160;               // words per minute, espeak-ng's range 80-450
  // espeak-ng phoneme -> ARPAbet; empty: espeak_arpabet.tsv from the viseme data folder.
  std::filesystem::path mapping;
};

struct SpokenText {
  Annotation phones;             // contiguous from 0 s to the end of the audio
  std::vector<int16_t> samples;  // mono PCM
  int sample_rate = 22050;       // Hz
};

// False when exvis was built without libespeak-ng.
bool espeak_available();

// Errors: empty text (nothing to say), an espeak-ng phoneme missing from the table (naming it
// and the table), espeak-ng not installed or the voice unknown.
StatusOr<SpokenText> speak_text(const std::string& text, const SpeakOptions& options);

// Maps espeak-ng phoneme names onto ARPAbet with `table` (diphthongs and affricates are single
// names in both). Exposed for tests; `where` names the table in messages.
// The phone goes to `phone`.
Status map_espeak_phoneme(const std::string& phoneme,
                          const std::map<std::string, std::string>& table, const std::string& where,
                          std::string& phone);

// 16-bit PCM mono WAV, written atomically.
Status write_wav(const std::filesystem::path& file, const std::vector<int16_t>& samples,
                 int sample_rate);

}  // namespace exvis::viseme
