// Phone labels and phone-to-viseme groupings: how annotation labels map onto the classes a
// viseme model learns a target for.
//
// Labels are normalised before lookup: lower case, ARPAbet stress digits dropped ("AA1" -> "aa"),
// and the silence spellings "", "sil", "sp", "pau", "#" all become "sil".
//
// A grouping is read from a tab-separated table whose first column is the phone and whose other
// columns are named groupings (the layout of the published tables exvis ships with its data):
//   # comment lines
//   phoneme   neti2003   jeffers_barley1971   lee_yook2002
//   aa        V1         I                    AA
// "-" in a column means the phone is not listed in that grouping; such a phone keeps its own
// class. Silence is always its own class, "sil".
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "base/status.h"

namespace exvis::viseme {

inline constexpr std::string_view kSilence = "sil";

// "AA1" -> "aa", "SP" -> "sil".
std::string normalize_phone(std::string_view label);

// Phone -> class label (normalised phones on both sides). An empty grouping means every phone is
// its own class.
using Grouping = std::map<std::string, std::string>;

// Reads column `column` of a grouping table. Errors name the file and line, or the column and the
// columns the header has.
StatusOr<Grouping> read_grouping(const std::filesystem::path& table, const std::string& column);

// The class of a phone under a grouping: the grouped label, or the phone itself.
std::string class_of(const Grouping& grouping, std::string_view phone);

// A two-column mapping table (tab or space separated, '#' comments): key -> value, e.g. the
// espeak-ng phoneme -> ARPAbet table. A repeated key is an error naming both lines.
StatusOr<std::map<std::string, std::string>> read_mapping(const std::filesystem::path& table);

// Where exvis finds its viseme data files (espeak_arpabet.tsv, ...): $EXVIS_VISEME_DATA, then the
// source tree's models/viseme/data (compiled in), then <install prefix>/share/exvis/viseme.
// not_found names every place searched.
StatusOr<std::filesystem::path> find_data_file(const std::string& name);

}  // namespace exvis::viseme
