// The built-in sentences of the synthetic corpus: short English sentences with their ARPAbet
// phones (CMU Pronouncing Dictionary, stress removed), chosen to cover bilabial closures,
// labiodentals, rounded and spread vowels. The first two are the RAVDESS statements.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace exvis::synthetic {

struct Sentence {
  std::string_view id;      // "s01"
  std::string_view text;    // "kids are talking by the door"
  std::string_view phones;  // "k ih d z aa r t ao k ih ng b ay dh ah d ao r"
};

std::span<const Sentence> builtin_sentences();

// Whitespace-separated labels of a phone string, in order.
std::vector<std::string> split_phones(std::string_view phones);

}  // namespace exvis::synthetic
