// Text to timed ARPAbet phones and audio through libespeak-ng.
#include "models/viseme/text_to_phones.h"

#include <cctype>
#include <cstring>
#include <mutex>

#include "base/file_util.h"
#include "models/viseme/phone_set.h"

#ifdef EXVIS_HAVE_ESPEAK
#include <espeak-ng/speak_lib.h>
#endif

namespace exvis::viseme {
namespace {

bool blank(const std::string& text) {
  for (char c : text) {
    if (!std::isspace(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

#ifdef EXVIS_HAVE_ESPEAK
struct Event {
  std::string phoneme;
  int ms = 0;
};

struct Capture {
  std::vector<int16_t> samples;
  std::vector<Event> events;
};

int on_synth(short* wav, int n, espeak_EVENT* events) {
  if (events == nullptr) return 0;
  auto* capture = static_cast<Capture*>(events->user_data);
  if (wav != nullptr && n > 0) capture->samples.insert(capture->samples.end(), wav, wav + n);
  for (espeak_EVENT* e = events; e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    if (e->type == espeakEVENT_PHONEME) {
      char name[sizeof(e->id.string) + 1] = {};
      std::memcpy(name, e->id.string, sizeof(e->id.string));
      capture->events.push_back({name, e->audio_position});
    }
  }
  return 0;
}

// espeak-ng keeps process-wide state: one synthesis at a time.
std::mutex& espeak_mutex() {
  static std::mutex m;
  return m;
}
#endif

}  // namespace

bool espeak_available() {
#ifdef EXVIS_HAVE_ESPEAK
  return true;
#else
  return false;
#endif
}

Status map_espeak_phoneme(const std::string& phoneme,
                          const std::map<std::string, std::string>& table, const std::string& where,
                          std::string& phone) {
  // Stress and length marks are not phones of their own.
  std::string key;
  for (char c : phoneme) {
    if (c != '\'' && c != ',' && c != '%' && c != '=') key += c;
  }
  if (key.empty() || key[0] == '_' || key == "||") {
    phone = std::string(kSilence);
    return ok_status();
  }
  auto it = table.find(key);
  if (it == table.end()) {
    return invalid_input(where + ": no ARPAbet phone for the espeak-ng phoneme '" + phoneme +
                         "'; add a line '" + key + "<TAB>phone' to the table");
  }
  phone = it->second;
  return ok_status();
}

StatusOr<SpokenText> speak_text(const std::string& text, const SpeakOptions& options) {
  if (blank(text)) return invalid_input("nothing to say: the text is empty");
#ifndef EXVIS_HAVE_ESPEAK
  (void)options;
  return unsupported("exvis was built without libespeak-ng (Debian: libespeak-ng-dev); give the "
                     "phones as a TextGrid or HTK lab file instead");
#else
  std::filesystem::path table_path = options.mapping;
  if (table_path.empty()) {
    StatusOr<std::filesystem::path> found = find_data_file("espeak_arpabet.tsv");
    if (!found.ok()) return found.status();
    table_path = *found;
  }
  StatusOr<std::map<std::string, std::string>> table = read_mapping(table_path);
  if (!table.ok()) return table.status();

  std::lock_guard<std::mutex> lock(espeak_mutex());
  // Initialised once per process (espeak-ng's state is global); later calls reuse it.
  static const int rate = espeak_Initialize(
      AUDIO_OUTPUT_SYNCHRONOUS, 200, nullptr,
      espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
  if (rate <= 0) return not_found("espeak-ng: cannot initialise (is espeak-ng-data installed?)");
  if (espeak_SetVoiceByName(options.voice.c_str()) != EE_OK) {
    return invalid_input("espeak-ng: unknown voice '" + options.voice + "'");
  }
  espeak_SetParameter(espeakRATE, options.rate, 0);
  espeak_SetSynthCallback(on_synth);
  Capture capture;
  const espeak_ERROR err = espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0,
                                        espeakCHARS_UTF8, nullptr, &capture);
  espeak_Synchronize();
  if (err != EE_OK) return internal_error("espeak-ng: synthesis failed");

  SpokenText out;
  out.sample_rate = rate;
  out.samples = std::move(capture.samples);
  out.phones.name = "espeak-ng '" + text + "'";
  const double end = static_cast<double>(out.samples.size()) / rate;
  for (size_t i = 0; i < capture.events.size(); ++i) {
    const Event& e = capture.events[i];
    std::string phone;
    if (Status s = map_espeak_phoneme(e.phoneme, *table, table_path.string(), phone); !s.ok()) {
      return s;
    }
    const double start = e.ms / 1000.0;
    const double stop = i + 1 < capture.events.size() ? capture.events[i + 1].ms / 1000.0 : end;
    if (!(stop > start)) continue;  // zero-length events (stress marks, word boundaries)
    if (out.phones.segments.empty() && start > 0) {  // the lead-in before the first phoneme
      out.phones.segments.push_back({std::string(kSilence), 0.0, start});
    }
    if (!out.phones.segments.empty() && out.phones.segments.back().label == phone &&
        phone == kSilence) {
      out.phones.segments.back().end = stop;
      continue;
    }
    out.phones.segments.push_back({phone, start, stop});
  }
  if (out.phones.segments.empty()) return invalid_input("nothing to say: espeak-ng spoke no phonemes");
  if (out.phones.segments.back().end < end) {
    out.phones.segments.push_back({std::string(kSilence), out.phones.segments.back().end, end});
  }
  return out;
#endif
}

Status write_wav(const std::filesystem::path& file, const std::vector<int16_t>& samples,
                 int sample_rate) {
  std::string bytes;
  auto u32 = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes += static_cast<char>((v >> (8 * i)) & 0xff);
  };
  auto u16 = [&](uint16_t v) {
    bytes += static_cast<char>(v & 0xff);
    bytes += static_cast<char>(v >> 8);
  };
  const auto data = static_cast<uint32_t>(samples.size() * 2);
  bytes += "RIFF";
  u32(36 + data);
  bytes += "WAVEfmt ";
  u32(16);
  u16(1);  // PCM
  u16(1);  // mono
  u32(static_cast<uint32_t>(sample_rate));
  u32(static_cast<uint32_t>(sample_rate) * 2);
  u16(2);
  u16(16);
  bytes += "data";
  u32(data);
  for (int16_t s : samples) u16(static_cast<uint16_t>(s));
  return write_file_atomically(file, bytes);
}

}  // namespace exvis::viseme
