// Phone label normalisation, grouping tables and the viseme data folder.
#include "models/viseme/phone_set.h"

#include <cctype>
#include <cstdlib>
#include <sstream>
#include <system_error>

#include "base/file_util.h"

namespace exvis::viseme {
namespace {

namespace fs = std::filesystem;

// Splits a line at tabs, or at runs of blanks when it has no tab.
std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  if (line.find('\t') != std::string::npos) {
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, '\t')) {
      while (!field.empty() && std::isspace(static_cast<unsigned char>(field.back()))) field.pop_back();
      size_t b = 0;
      while (b < field.size() && std::isspace(static_cast<unsigned char>(field[b]))) ++b;
      fields.push_back(field.substr(b));
    }
  } else {
    std::istringstream in(line);
    std::string field;
    while (in >> field) fields.push_back(field);
  }
  return fields;
}

bool blank_or_comment(const std::string& line) {
  for (char c : line) {
    if (c == '#') return true;
    if (!std::isspace(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

}  // namespace

std::string normalize_phone(std::string_view label) {
  std::string out;
  for (char c : label) {
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  while (!out.empty() && std::isdigit(static_cast<unsigned char>(out.back()))) out.pop_back();
  if (out.empty() || out == "sil" || out == "sp" || out == "pau" || out == "#" || out == "_") {
    return std::string(kSilence);
  }
  return out;
}

StatusOr<Grouping> read_grouping(const fs::path& table, const std::string& column) {
  StatusOr<std::string> text = read_file(table);
  if (!text.ok()) return text.status();
  const std::vector<std::string> lines = lines_of(*text);
  Grouping grouping;
  int index = -1;
  std::vector<std::string> header;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (blank_or_comment(lines[i])) continue;
    const std::vector<std::string> fields = split_fields(lines[i]);
    const std::string where = table.string() + ":" + std::to_string(i + 1);
    if (index < 0) {
      header = fields;
      for (size_t c = 1; c < fields.size(); ++c) {
        if (fields[c] == column) index = static_cast<int>(c);
      }
      if (index < 0) {
        std::string known;
        for (size_t c = 1; c < fields.size(); ++c) known += (c > 1 ? " " : "") + fields[c];
        return invalid_input(where + ": no grouping column '" + column + "'; the table has: " +
                             known);
      }
      continue;
    }
    if (fields.size() != header.size()) {
      return invalid_input(where + ": " + std::to_string(header.size()) +
                           " tab-separated fields expected, found " +
                           std::to_string(fields.size()) + ": '" + lines[i] + "'");
    }
    // An empty phone would normalise to silence and the row would vanish without a word.
    if (fields[0].empty()) return invalid_input(where + ": empty phone, got '" + lines[i] + "'");
    const std::string phone = normalize_phone(fields[0]);
    const std::string& cls = fields[static_cast<size_t>(index)];
    if (cls.empty()) return invalid_input(where + ": empty class for phone '" + fields[0] + "'");
    if (cls == "-" || phone == kSilence) continue;
    if (!grouping.emplace(phone, cls).second) {
      return invalid_input(where + ": phone '" + fields[0] + "' is listed twice");
    }
  }
  if (index < 0) return invalid_input(table.string() + ": no header line with grouping columns");
  return grouping;
}

std::string class_of(const Grouping& grouping, std::string_view phone) {
  const std::string p = normalize_phone(phone);
  if (p == kSilence) return p;
  auto it = grouping.find(p);
  return it == grouping.end() ? p : it->second;
}

StatusOr<std::map<std::string, std::string>> read_mapping(const fs::path& table) {
  StatusOr<std::string> text = read_file(table);
  if (!text.ok()) return text.status();
  const std::vector<std::string> lines = lines_of(*text);
  std::map<std::string, std::string> mapping;
  std::map<std::string, size_t> line_of;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (blank_or_comment(lines[i])) continue;
    const std::vector<std::string> fields = split_fields(lines[i]);
    const std::string where = table.string() + ":" + std::to_string(i + 1);
    if (fields.size() != 2 || fields[0].empty()) {
      return invalid_input(where + ": expected 'key<TAB>value', got '" + lines[i] + "'");
    }
    if (auto [it, fresh] = line_of.emplace(fields[0], i + 1); !fresh) {
      return invalid_input(where + ": '" + fields[0] + "' is already mapped on line " +
                           std::to_string(it->second));
    }
    mapping.emplace(fields[0], fields[1]);
  }
  if (mapping.empty()) return invalid_input(table.string() + ": no mappings");
  return mapping;
}

StatusOr<fs::path> find_data_file(const std::string& name) {
  std::vector<fs::path> places;
  if (const char* env = std::getenv("EXVIS_VISEME_DATA"); env != nullptr && *env != '\0') {
    places.emplace_back(env);
  }
#ifdef EXVIS_VISEME_SOURCE_DATA
  places.emplace_back(EXVIS_VISEME_SOURCE_DATA);
#endif
#ifdef EXVIS_VISEME_INSTALL_DATA
  places.emplace_back(EXVIS_VISEME_INSTALL_DATA);
#endif
  std::string searched;
  for (const fs::path& dir : places) {
    std::error_code ec;
    if (fs::is_regular_file(dir / name, ec)) return dir / name;
    searched += (searched.empty() ? "" : ", ") + dir.string();
  }
  return not_found("viseme data file '" + name + "' not found in: " +
                   (searched.empty() ? std::string("(no places configured)") : searched) +
                   " (set EXVIS_VISEME_DATA to the folder that holds it)");
}

}  // namespace exvis::viseme
