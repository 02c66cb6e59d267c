// Batch manifests: CSV (RFC 4180 quoting) and JSON Lines, with file:line errors.
#include "pipeline/batch/manifest.h"

#include <algorithm>
#include <map>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "base/file_util.h"
#include "pipeline/error_list.h"

namespace exvis::batch {
namespace {

namespace fs = std::filesystem;
using pipeline::ErrorList;

std::string at(const fs::path& file, int line) {
  return file.string() + ":" + std::to_string(line);
}

Manifest empty_manifest(const fs::path& file) {
  Manifest m;
  m.file = file;
  m.base_dir = file.parent_path();
  return m;
}

void note_column(Manifest& m, const std::string& column) {
  if (std::find(m.columns.begin(), m.columns.end(), column) == m.columns.end()) {
    m.columns.push_back(column);
  }
}

bool valid_column(const std::string& name) {
  if (name.empty()) return false;
  int dots = 0;
  for (char c : name) {
    if (c == '.') {
      ++dots;
      continue;
    }
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return dots <= 1 && name.front() != '.' && name.back() != '.';
}

// Checks the ids of every item: present, non-empty, unique.
void check_ids(const Manifest& m, ErrorList& errors) {
  std::map<std::string, int, std::less<>> first;
  for (const ManifestItem& item : m.items) {
    auto [it, inserted] = first.emplace(item.id, item.line);
    if (!inserted) {
      errors.add(at(m.file, item.line) + ": duplicate id '" + item.id + "' (first on line " +
                 std::to_string(it->second) + ")");
    }
  }
}

// One CSV record: its cells and the line it starts on. Quoted cells may hold commas, quotes
// ("") and line breaks.
struct CsvRecord {
  std::vector<std::string> cells;
  int line = 0;
};

Status split_csv(std::string_view text, const fs::path& file, std::vector<CsvRecord>& records) {
  std::size_t i = 0;
  int line = 1;
  if (text.starts_with("\xEF\xBB\xBF")) i = 3;  // UTF-8 byte-order mark
  while (i < text.size()) {
    CsvRecord record;
    record.line = line;
    std::string cell;
    bool quoted_cell = false;
    bool blank = true;
    for (;;) {
      if (i >= text.size()) {
        record.cells.push_back(std::move(cell));
        break;
      }
      const char c = text[i];
      if (c == '"' && cell.empty() && !quoted_cell) {
        quoted_cell = true;
        blank = false;
        const int start_line = line;
        ++i;
        for (;;) {
          if (i >= text.size()) {
            return invalid_input(at(file, start_line) + ": a quoted cell is not closed");
          }
          if (text[i] == '"') {
            if (i + 1 < text.size() && text[i + 1] == '"') {
              cell += '"';
              i += 2;
              continue;
            }
            ++i;
            break;
          }
          if (text[i] == '\n') ++line;
          cell += text[i++];
        }
        if (i < text.size() && text[i] != ',' && text[i] != '\n' && text[i] != '\r') {
          return invalid_input(at(file, line) + ": text after a closing quote");
        }
        continue;
      }
      if (c == ',') {
        record.cells.push_back(std::move(cell));
        cell.clear();
        quoted_cell = false;
        blank = false;
        ++i;
        continue;
      }
      if (c == '\r' || c == '\n') {
        record.cells.push_back(std::move(cell));
        if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
        ++i;
        ++line;
        break;
      }
      if (c != ' ' && c != '\t') blank = false;
      cell += c;
      ++i;
    }
    const bool comment = !record.cells.empty() && !record.cells[0].empty() &&
                         record.cells[0][0] == '#' && !quoted_cell;
    if (!blank && !comment) records.push_back(std::move(record));
  }
  return ok_status();
}

std::string trim(std::string s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::string value_where(const fs::path& file, int line, const std::string& column) {
  return at(file, line) + ": column '" + column + "'";
}

}  // namespace

const ManifestValue* ManifestItem::find(std::string_view column) const {
  for (const ManifestValue& v : values) {
    if (v.column == column) return &v;
  }
  return nullptr;
}

StatusOr<Manifest> parse_csv_manifest(std::string_view text, const fs::path& file) {
  std::vector<CsvRecord> records;
  if (Status s = split_csv(text, file, records); !s.ok()) return s;
  if (records.empty()) return invalid_input(file.string() + ": empty manifest: expected a header line (id,input,...,output) and one line per item");
  Manifest m = empty_manifest(file);
  ErrorList errors;
  const CsvRecord& header = records.front();
  std::vector<std::string> names;
  int id_column = -1;
  for (std::size_t c = 0; c < header.cells.size(); ++c) {
    const std::string name = trim(header.cells[c]);
    if (!valid_column(name)) {
      errors.add(at(file, header.line) + ": header cell " + std::to_string(c + 1) + " '" + name +
                 "': expected a column name (id, input, text, phones, bundle, intensity, output or NODE.PARAM)");
    } else if (std::find(names.begin(), names.end(), name) != names.end()) {
      errors.add(at(file, header.line) + ": column '" + name + "' appears twice");
    }
    if (name == "id") id_column = static_cast<int>(c);
    names.push_back(name);
  }
  if (id_column < 0) errors.add(at(file, header.line) + ": the header has no 'id' column");
  if (!errors.empty()) return errors.status();
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (static_cast<int>(c) != id_column) note_column(m, names[c]);
  }
  if (records.size() == 1) return invalid_input(file.string() + ": the manifest has a header but no items");

  for (std::size_t r = 1; r < records.size(); ++r) {
    const CsvRecord& record = records[r];
    if (record.cells.size() != names.size()) {
      errors.add(at(file, record.line) + ": " + std::to_string(record.cells.size()) +
                 " cells, the header has " + std::to_string(names.size()));
      continue;
    }
    ManifestItem item;
    item.line = record.line;
    for (std::size_t c = 0; c < names.size(); ++c) {
      std::string cell = trim(record.cells[c]);
      if (static_cast<int>(c) == id_column) {
        item.id = std::move(cell);
        continue;
      }
      if (cell.empty()) continue;
      item.values.push_back(ManifestValue{names[c], {std::move(cell)}, false,
                                          value_where(file, record.line, names[c])});
    }
    if (item.id.empty()) {
      errors.add(at(file, record.line) + ": empty id");
      continue;
    }
    m.items.push_back(std::move(item));
  }
  check_ids(m, errors);
  if (!errors.empty()) return errors.status();
  return m;
}

StatusOr<Manifest> parse_jsonl_manifest(std::string_view text, const fs::path& file) {
  Manifest m = empty_manifest(file);
  ErrorList errors;
  int line = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view row = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (line == 1 && row.starts_with("\xEF\xBB\xBF")) row.remove_prefix(3);
    if (!row.empty() && row.back() == '\r') row.remove_suffix(1);
    if (row.find_first_not_of(" \t") == std::string_view::npos) continue;
    nlohmann::json object;
    try {
      object = nlohmann::json::parse(row);
    } catch (const nlohmann::json::exception& e) {
      errors.add(at(file, line) + ": invalid JSON: " + e.what());
      continue;
    }
    if (!object.is_object()) {
      errors.add(at(file, line) + ": expected a JSON object ({\"id\": ..., \"input\": ..., \"output\": ...}), got " +
                 std::string(object.type_name()));
      continue;
    }
    ManifestItem item;
    item.line = line;
    bool ok = true;
    auto scalar = [](const nlohmann::json& v, std::string& out) {
      if (v.is_string()) {
        out = v.get<std::string>();
      } else if (v.is_boolean()) {
        out = v.get<bool>() ? "true" : "false";
      } else if (v.is_number_integer()) {
        out = std::to_string(v.get<long long>());
      } else if (v.is_number()) {
        out = v.dump();
      } else {
        return false;
      }
      return true;
    };
    for (auto it = object.begin(); it != object.end(); ++it) {
      const std::string& key = it.key();
      if (!valid_column(key)) {
        errors.add(at(file, line) + ": key '" + key +
                   "': expected a column name (id, input, text, phones, bundle, intensity, output or NODE.PARAM)");
        ok = false;
        continue;
      }
      const nlohmann::json& v = it.value();
      if (key == "id") {
        if (!v.is_string() && !v.is_number_integer()) {
          errors.add(at(file, line) + ": id: expected a string, got " + std::string(v.type_name()));
          ok = false;
        } else {
          scalar(v, item.id);
        }
        continue;
      }
      if (v.is_null()) continue;
      ManifestValue value{key, {}, v.is_array(), value_where(file, line, key)};
      if (v.is_array()) {
        for (const nlohmann::json& element : v) {
          std::string text_value;
          if (!scalar(element, text_value)) {
            errors.add(value.where + ": expected a list of strings or numbers");
            ok = false;
            break;
          }
          value.items.push_back(std::move(text_value));
        }
      } else {
        std::string text_value;
        if (!scalar(v, text_value)) {
          errors.add(value.where + ": expected a string, a number, true/false or a list, got " +
                     std::string(v.type_name()));
          ok = false;
          continue;
        }
        value.items.push_back(std::move(text_value));
      }
      note_column(m, key);
      item.values.push_back(std::move(value));
    }
    if (!ok) continue;
    if (!object.contains("id")) {
      errors.add(at(file, line) + ": no \"id\"");
      continue;
    }
    if (item.id.empty()) {
      errors.add(at(file, line) + ": empty id");
      continue;
    }
    m.items.push_back(std::move(item));
  }
  if (errors.empty() && m.items.empty()) {
    return invalid_input(file.string() + ": empty manifest: expected one JSON object a line");
  }
  check_ids(m, errors);
  if (!errors.empty()) return errors.status();
  return m;
}

StatusOr<Manifest> load_manifest(const fs::path& file) {
  StatusOr<std::string> text = read_file(file);
  if (!text.ok()) return text.status();
  const std::string ext = file.extension().string();
  if (ext == ".jsonl" || ext == ".ndjson") return parse_jsonl_manifest(*text, file);
  return parse_csv_manifest(*text, file);
}

}  // namespace exvis::batch
