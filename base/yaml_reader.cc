// YAML reading with located messages.
#include "base/yaml_reader.h"

#include <charconv>
#include <limits>

#include "base/file_util.h"

namespace exvis::yaml {
namespace {

std::string shown(const YAML::Node& value) {
  if (value.IsScalar()) return "'" + value.Scalar() + "'";
  if (value.IsSequence()) return "a list";
  if (value.IsMap()) return "a map";
  return "nothing";
}

std::optional<double> to_double(const std::string& s) {
  double v = 0.0;
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || p != end) {
    if (s == ".inf" || s == ".Inf") return std::numeric_limits<double>::infinity();
    if (s == "-.inf" || s == "-.Inf") return -std::numeric_limits<double>::infinity();
    if (s == ".nan" || s == ".NaN") return std::numeric_limits<double>::quiet_NaN();
    return std::nullopt;
  }
  return v;
}

std::optional<int64_t> to_int(const std::string& s) {
  int64_t v = 0;
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || p != end) return std::nullopt;
  return v;
}

}  // namespace

std::string location(const std::string& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null() || mark.line < 0 || mark.column < 0) return file;
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

StatusOr<MapReader> MapReader::load_file(const std::filesystem::path& path) {
  StatusOr<std::string> text = read_file(path);
  if (!text.ok()) return text.status();
  return parse(*text, path.string());
}

StatusOr<MapReader> MapReader::parse(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    const std::string at = e.mark.is_null() ? file
                                            : file + ":" + std::to_string(e.mark.line + 1) + ":" +
                                                  std::to_string(e.mark.column + 1);
    return invalid_input(at + ": invalid yaml: " + e.msg);
  }
  if (!root || root.IsNull()) return invalid_input(file + ": empty file, expected a YAML map");
  if (!root.IsMap()) {
    return invalid_input(location(file, root) + ": expected a YAML map at the top, got " + shown(root));
  }
  return MapReader(file, root, "");
}

bool MapReader::has(std::string_view key) const {
  return static_cast<bool>(node_[std::string(key)]);
}

std::string MapReader::path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string MapReader::where(std::string_view key) const {
  const YAML::Node value = node_[std::string(key)];
  return location(file_, value ? value : node_) + ": " + path(key);
}

StatusOr<YAML::Node> MapReader::required(std::string_view key) const {
  const YAML::Node value = node_[std::string(key)];
  if (!value) {
    return invalid_input(location(file_, node_) + ": " + (path_.empty() ? "" : path_ + ": ") +
                         "missing key '" + std::string(key) + "'");
  }
  return value;
}

Status MapReader::expected(std::string_view key, const YAML::Node& value,
                           std::string_view what) const {
  return invalid_input(where(key) + ": expected " + std::string(what) + ", got " + shown(value));
}

StatusOr<std::string> MapReader::string(std::string_view key) const {
  StatusOr<YAML::Node> v = required(key);
  if (!v.ok()) return v.status();
  if (!v->IsScalar()) return expected(key, *v, "a string");
  return v->Scalar();
}

std::optional<std::string> MapReader::optional_string(std::string_view key) const {
  const YAML::Node value = node_[std::string(key)];
  if (!value || !value.IsScalar()) return std::nullopt;
  return value.Scalar();
}

StatusOr<double> MapReader::number(std::string_view key) const {
  StatusOr<YAML::Node> v = required(key);
  if (!v.ok()) return v.status();
  if (!v->IsScalar()) return expected(key, *v, "a number");
  std::optional<double> d = to_double(v->Scalar());
  if (!d) return expected(key, *v, "a number");
  return *d;
}

StatusOr<int64_t> MapReader::integer(std::string_view key) const {
  StatusOr<YAML::Node> v = required(key);
  if (!v.ok()) return v.status();
  if (!v->IsScalar()) return expected(key, *v, "an integer");
  std::optional<int64_t> i = to_int(v->Scalar());
  if (!i) return expected(key, *v, "an integer");
  return *i;
}

StatusOr<bool> MapReader::boolean(std::string_view key) const {
  StatusOr<YAML::Node> v = required(key);
  if (!v.ok()) return v.status();
  if (v->IsScalar()) {
    const std::string& s = v->Scalar();
    if (s == "true" || s == "True" || s == "yes") return true;
    if (s == "false" || s == "False" || s == "no") return false;
  }
  return expected(key, *v, "true or false");
}

StatusOr<std::vector<double>> MapReader::numbers(std::string_view key) const {
  StatusOr<YAML::Node> v = required(key);
  if (!v.ok()) return v.status();
  if (!v->IsSequence()) return expected(key, *v, "a list of numbers");
  std::vector<double> out;
  for (size_t i = 0; i < v->size(); ++i) {
    const YAML::Node item = (*v)[i];
    std::optional<double> d = item.IsScalar() ? to_double(item.Scalar()) : std::nullopt;
    if (!d) {
      return invalid_input(location(file_, item) + ": " + path(key) + "[" + std::to_string(i) +
                           "]: expected a number, got " + shown(item));
    }
    out.push_back(*d);
  }
  return out;
}

StatusOr<std::vector<int64_t>> MapReader::integers(std::string_view key) const {
  StatusOr<YAML::Node> v = required(key);
  if (!v.ok()) return v.status();
  if (!v->IsSequence()) return expected(key, *v, "a list of integers");
  std::vector<int64_t> out;
  for (size_t i = 0; i < v->size(); ++i) {
    const YAML::Node item = (*v)[i];
    std::optional<int64_t> n = item.IsScalar() ? to_int(item.Scalar()) : std::nullopt;
    if (!n) {
      return invalid_input(location(file_, item) + ": " + path(key) + "[" + std::to_string(i) +
                           "]: expected an integer, got " + shown(item));
    }
    out.push_back(*n);
  }
  return out;
}

StatusOr<std::vector<std::string>> MapReader::strings(std::string_view key) const {
  StatusOr<YAML::Node> v = required(key);
  if (!v.ok()) return v.status();
  if (v->IsScalar()) return std::vector<std::string>{v->Scalar()};
  if (!v->IsSequence()) return expected(key, *v, "a string or a list of strings");
  std::vector<std::string> out;
  for (size_t i = 0; i < v->size(); ++i) {
    const YAML::Node item = (*v)[i];
    if (!item.IsScalar()) {
      return invalid_input(location(file_, item) + ": " + path(key) + "[" + std::to_string(i) +
                           "]: expected a string, got " + shown(item));
    }
    out.push_back(item.Scalar());
  }
  return out;
}

StatusOr<MapReader> MapReader::map(std::string_view key) const {
  StatusOr<YAML::Node> v = required(key);
  if (!v.ok()) return v.status();
  if (!v->IsMap()) return expected(key, *v, "a map");
  return MapReader(file_, *v, path(key));
}

StatusOr<std::vector<MapReader>> MapReader::maps(std::string_view key) const {
  StatusOr<YAML::Node> v = required(key);
  if (!v.ok()) return v.status();
  if (!v->IsSequence()) return expected(key, *v, "a list");
  std::vector<MapReader> out;
  for (size_t i = 0; i < v->size(); ++i) {
    const YAML::Node item = (*v)[i];
    const std::string item_path = path(key) + "[" + std::to_string(i) + "]";
    if (!item.IsMap()) {
      return invalid_input(location(file_, item) + ": " + item_path + ": expected a map, got " +
                           shown(item));
    }
    out.push_back(MapReader(file_, item, item_path));
  }
  return out;
}

Status MapReader::check_keys(std::initializer_list<std::string_view> known) const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    bool found = false;
    for (std::string_view k : known) found = found || k == key;
    if (!found) {
      std::string list;
      for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      return invalid_input(location(file_, it->first) + ": " + path(key) + ": unknown key '" + key +
                           "', expected one of " + list);
    }
  }
  return ok_status();
}

}  // namespace exvis::yaml
