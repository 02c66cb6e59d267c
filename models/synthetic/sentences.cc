// The table of built-in sentences (sentences.h).
#include "models/synthetic/sentences.h"

#include <array>

namespace exvis::synthetic {
namespace {

constexpr std::array<Sentence, 14> kSentences = {{
    {"s01", "kids are talking by the door", "k ih d z aa r t ao k ih ng b ay dh ah d ao r"},
    {"s02", "dogs are sitting by the door", "d aa g z aa r s ih t ih ng b ay dh ah d ao r"},
    {"s03", "bob bought a map", "b aa b b ao t ah m ae p"},
    {"s04", "please pass the peas", "p l iy z p ae s dh ah p iy z"},
    {"s05", "my mother made jam", "m ay m ah dh er m ey d jh ae m"},
    {"s06", "we will move by noon", "w iy w ih l m uw v b ay n uw n"},
    {"s07", "five fine fish", "f ay v f ay n f ih sh"},
    {"s08", "the boy wore blue boots", "dh ah b oy w ao r b l uw b uw t s"},
    {"s09", "she sells sea shells", "sh iy s eh l z s iy sh eh l z"},
    {"s10", "a big brown cow", "ah b ih g b r aw n k aw"},
    {"s11", "open the window", "ow p ah n dh ah w ih n d ow"},
    {"s12", "we eat fresh apples", "w iy iy t f r eh sh ae p ah l z"},
    {"s13", "maybe tomorrow", "m ey b iy t ah m aa r ow"},
    {"s14", "the ship was made of wood", "dh ah sh ih p w aa z m ey d ah v w uh d"},
}};

}  // namespace

std::span<const Sentence> builtin_sentences() { return kSentences; }

std::vector<std::string> split_phones(std::string_view phones) {
  std::vector<std::string> labels;
  size_t i = 0;
  while (i < phones.size()) {
    while (i < phones.size() && (phones[i] == ' ' || phones[i] == '\t' || phones[i] == '\n')) ++i;
    size_t j = i;
    while (j < phones.size() && phones[j] != ' ' && phones[j] != '\t' && phones[j] != '\n') ++j;
    if (j > i) labels.emplace_back(phones.substr(i, j - i));
    i = j;
  }
  return labels;
}

}  // namespace exvis::synthetic
