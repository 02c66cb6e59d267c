// Reading YAML documents (bundle.yaml, corpus manifests) with messages that say where:
// "happy.bundle/bundle.yaml:14:9: ica.unmixing.shape: expected a list of 2 integers, got 'x'".
// yaml-cpp exceptions stop here and become Status values.
#pragma once

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "base/status.h"

namespace exvis::yaml {

// "file:line:column" of a node (1-based), or just the file when the node has no mark.
std::string location(const std::string& file, const YAML::Node& node);

// A map inside a document, with the dotted key path that leads to it ("" at the root).
class MapReader {
 public:
  // Loads a whole file; its root must be a map. Empty files and invalid YAML are errors.
  static StatusOr<MapReader> load_file(const std::filesystem::path& path);
  static StatusOr<MapReader> parse(const std::string& text, const std::string& file);

  const std::string& file() const { return file_; }
  const YAML::Node& node() const { return node_; }
  bool has(std::string_view key) const;
  // "file:line:column: path.key" of a key's value (or of this map when the key is absent).
  std::string where(std::string_view key) const;
  std::string path(std::string_view key) const;

  StatusOr<std::string> string(std::string_view key) const;
  std::optional<std::string> optional_string(std::string_view key) const;
  StatusOr<double> number(std::string_view key) const;
  StatusOr<int64_t> integer(std::string_view key) const;
  StatusOr<bool> boolean(std::string_view key) const;
  StatusOr<std::vector<double>> numbers(std::string_view key) const;
  StatusOr<std::vector<int64_t>> integers(std::string_view key) const;
  StatusOr<std::vector<std::string>> strings(std::string_view key) const;
  StatusOr<MapReader> map(std::string_view key) const;
  // The items of a list of maps.
  StatusOr<std::vector<MapReader>> maps(std::string_view key) const;
  // Error for any key not in `known`, naming the key and listing the known ones.
  Status check_keys(std::initializer_list<std::string_view> known) const;

 private:
  MapReader(std::string file, YAML::Node node, std::string path)
      : file_(std::move(file)), node_(std::move(node)), path_(std::move(path)) {}
  StatusOr<YAML::Node> required(std::string_view key) const;
  Status expected(std::string_view key, const YAML::Node& value, std::string_view what) const;

  std::string file_;
  YAML::Node node_;
  std::string path_;
};

}  // namespace exvis::yaml
