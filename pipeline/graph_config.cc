// Graph files: YAML to GraphConfig with file:line:column on every message; --set overrides.
#include "pipeline/graph_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <exception>
#include <map>
#include <utility>

#include "base/file_util.h"
#include "pipeline/error_list.h"

namespace exvis::pipeline {
namespace {

// yaml-cpp marks are 0-based; messages are 1-based like every editor.
std::string location(const std::string& file, const YAML::Mark& mark) {
  if (mark.is_null() || mark.line < 0 || mark.column < 0) return file;
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

std::string shape(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined: return "nothing";
  }
  return "nothing";
}

// Node ids appear in references "node.port", so no dots.
bool is_node_id(std::string_view id) {
  if (id.empty() || std::isdigit(static_cast<unsigned char>(id[0])) || id[0] == '-') return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

// A YAML value as a ConfigValue; `where_of(item, path)` says where a list item is. Only one
// level of items is kept (no parameter type needs more), which also makes a self-referencing
// alias such as `&a [*a]` harmless.
template <typename WhereOf>
ConfigValue to_value(const YAML::Node& node, const std::string& where_text,
                     const std::string& path, const std::filesystem::path& base_dir,
                     const WhereOf& where_of, bool with_items = true) {
  ConfigValue result;
  result.where = where_text;
  result.base_dir = base_dir;
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      result.kind = ConfigValue::Kind::kScalar;
      result.text = node.Scalar();
      break;
    case YAML::NodeType::Sequence: {
      result.kind = ConfigValue::Kind::kList;
      if (!with_items) break;
      std::size_t i = 0;
      for (const YAML::Node& item : node) {
        const std::string item_path = path + "[" + std::to_string(i++) + "]";
        result.items.push_back(
            to_value(item, where_of(item, item_path), item_path, base_dir, where_of, false));
      }
      break;
    }
    case YAML::NodeType::Map: result.kind = ConfigValue::Kind::kMap; break;
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined: result.kind = ConfigValue::Kind::kNull; break;
  }
  return result;
}

struct MapEntry {
  std::string key;
  YAML::Node key_node;
  YAML::Node value;
};

class Parser {
 public:
  Parser(std::string file, std::filesystem::path base_dir)
      : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  GraphConfig parse(const YAML::Node& root);
  ErrorList& errors() { return errors_; }

 private:
  std::string where(const YAML::Node& node, const std::string& path) const {
    const std::string at = location(file_, node.Mark());
    return path.empty() ? at : at + ": " + path;
  }
  // A null value has no position of its own (yaml-cpp gives the next token's); use its key's.
  std::string value_where(const MapEntry& entry, const std::string& path) const {
    return where(entry.value.IsNull() ? entry.key_node : entry.value, path);
  }
  std::vector<MapEntry> entries(const YAML::Node& map, const std::string& path,
                                std::initializer_list<std::string_view> allowed = {});
  ConfigValue value(const YAML::Node& node, const std::string& where_text,
                    const std::string& path) const {
    return to_value(node, where_text, path, base_dir_,
                    [this](const YAML::Node& item, const std::string& item_path) {
                      return where(item, item_path);
                    });
  }
  void parse_node(const YAML::Node& node, std::size_t index, GraphConfig& config);
  void parse_plugins(const MapEntry& entry, GraphConfig& config);

  std::string file_;
  std::filesystem::path base_dir_;
  ErrorList errors_;
  std::map<std::string, std::size_t> id_marks_;  // node id -> index of its first node
};

std::vector<MapEntry> Parser::entries(const YAML::Node& map, const std::string& path,
                                      std::initializer_list<std::string_view> allowed) {
  std::vector<MapEntry> result;
  for (const auto& pair : map) {
    // Copies: YAML::Node is a handle, and `pair` (a proxy yaml-cpp builds per step) owns them.
    const YAML::Node key = pair.first;
    const YAML::Node value = pair.second;
    const std::string prefix = path.empty() ? "" : path + ".";
    if (!key.IsScalar()) {
      errors_.add(where(key, path) + ": expected a name as key, got " + shape(key));
      continue;
    }
    const std::string name = key.Scalar();
    auto previous = std::find_if(result.begin(), result.end(),
                                 [&](const MapEntry& e) { return e.key == name; });
    if (previous != result.end()) {
      const YAML::Mark first = previous->key_node.Mark();
      errors_.add(where(key, prefix + name) + ": duplicate key '" + name + "' (first at " +
                  std::to_string(first.line + 1) + ":" + std::to_string(first.column + 1) + ")");
      continue;
    }
    if (allowed.size() > 0 &&
        std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string keys;
      for (std::string_view k : allowed) keys += (keys.empty() ? "" : ", ") + std::string(k);
      errors_.add(where(key, prefix + name) + ": unknown key '" + name + "' (keys: " + keys +
                  ")");
      continue;
    }
    result.push_back(MapEntry{name, key, value});
  }
  return result;
}

void Parser::parse_node(const YAML::Node& node, std::size_t index, GraphConfig& config) {
  const std::string path = "nodes[" + std::to_string(index) + "]";
  if (!node.IsMap()) {
    errors_.add(where(node, path) + ": expected a map with id, type, params, inputs, got " +
                shape(node));
    return;
  }
  NodeConfig result;
  result.location = location(file_, node.Mark());
  result.where = where(node, path);
  result.params_where = result.where;
  result.inputs_where = result.where;
  bool has_id = false;
  bool has_type = false;
  for (const MapEntry& entry : entries(node, path, {"id", "type", "params", "inputs"})) {
    const std::string key_path = path + "." + entry.key;
    const std::string at = value_where(entry, key_path);
    if (entry.key == "id" || entry.key == "type") {
      (entry.key == "id" ? has_id : has_type) = true;  // present, even if malformed
      if (!entry.value.IsScalar()) {
        errors_.add(at + ": expected a name, got " + shape(entry.value));
        continue;
      }
      if (entry.key == "id") {
        result.id = entry.value.Scalar();
        result.id_where = at;
        if (!is_node_id(result.id)) {
          errors_.add(at + ": invalid id '" + result.id +
                      "' (letters, digits, '_' and '-', not starting with a digit or '-')");
        }
      } else {
        result.type = entry.value.Scalar();
        result.type_where = at;
      }
    } else if (entry.key == "params") {
      result.params_where = at;
      if (entry.value.IsNull()) continue;
      if (!entry.value.IsMap()) {
        errors_.add(at + ": expected a map of parameter: value, got " + shape(entry.value));
        continue;
      }
      for (const MapEntry& param : entries(entry.value, key_path)) {
        const std::string param_path = key_path + "." + param.key;
        result.params.push_back(ConfigParam{
            param.key, where(param.key_node, param_path),
            value(param.value, value_where(param, param_path), param_path)});
      }
    } else {  // inputs
      result.inputs_where = at;
      if (entry.value.IsNull()) continue;
      if (!entry.value.IsMap()) {
        errors_.add(at + ": expected a map of port: node.port, got " + shape(entry.value));
        continue;
      }
      for (const MapEntry& input : entries(entry.value, key_path)) {
        const std::string input_path = key_path + "." + input.key;
        const std::string source_at = value_where(input, input_path);
        const std::string source = input.value.IsScalar() ? input.value.Scalar() : "";
        const std::size_t dot = source.find('.');
        if (!input.value.IsScalar() || dot == std::string::npos || dot == 0 ||
            dot + 1 == source.size() || source.find('.', dot + 1) != std::string::npos) {
          errors_.add(source_at + ": expected 'node.port', got " + shape(input.value));
          continue;
        }
        result.inputs.push_back(
            ConfigInput{input.key, source, where(input.key_node, input_path), source_at});
      }
    }
  }
  if (!has_id) errors_.add(result.where + ": missing 'id'");
  if (!has_type) errors_.add(result.where + ": missing 'type'");
  if (!result.id.empty()) {
    auto [first, inserted] = id_marks_.try_emplace(result.id, index);
    if (!inserted) {
      errors_.add(result.id_where + ": duplicate id '" + result.id + "' (first: nodes[" +
                  std::to_string(first->second) + "])");
    }
  }
  config.nodes.push_back(std::move(result));
}

void Parser::parse_plugins(const MapEntry& entry, GraphConfig& config) {
  const std::string at = value_where(entry, "plugins");
  if (entry.value.IsNull()) return;
  if (!entry.value.IsSequence()) {
    errors_.add(at + ": expected a list of plugin files, got " + shape(entry.value));
    return;
  }
  std::size_t i = 0;
  for (const YAML::Node& item : entry.value) {
    const std::string item_at = where(item, "plugins[" + std::to_string(i++) + "]");
    if (!item.IsScalar() || item.Scalar().empty()) {
      errors_.add(item_at + ": expected a plugin file, got " + shape(item));
      continue;
    }
    std::filesystem::path path = item.Scalar();
    if (path.is_relative() && !base_dir_.empty()) path = base_dir_ / path;
    config.plugins.push_back(PluginConfig{path, item_at});
  }
}

GraphConfig Parser::parse(const YAML::Node& root) {
  GraphConfig config;
  if (root.IsNull() || !root.IsDefined()) {
    errors_.add(file_ + ": empty graph file, expected a map with 'nodes'");
    return config;
  }
  if (!root.IsMap()) {
    errors_.add(where(root, "") + ": expected a map with 'nodes', got " + shape(root));
    return config;
  }
  bool has_nodes = false;
  for (const MapEntry& entry : entries(root, "", {"nodes", "plugins"})) {
    if (entry.key == "plugins") {
      parse_plugins(entry, config);
      continue;
    }
    has_nodes = true;
    const std::string at = value_where(entry, "nodes");
    if (!entry.value.IsSequence()) {
      errors_.add(at + ": expected a list of nodes, got " + shape(entry.value));
      continue;
    }
    if (entry.value.size() == 0) {
      errors_.add(at + ": expected at least one node");
      continue;
    }
    std::size_t index = 0;
    for (const YAML::Node& node : entry.value) parse_node(node, index++, config);
  }
  if (!has_nodes) errors_.add(where(root, "") + ": missing 'nodes'");
  return config;
}

}  // namespace

StatusOr<GraphConfig> parse_graph_config(std::string_view text,
                                         const std::filesystem::path& file) {
  const std::string name = file.string();
  try {
    const YAML::Node root = YAML::Load(std::string(text));
    Parser parser(name, file.parent_path());
    GraphConfig config = parser.parse(root);
    if (!parser.errors().empty()) return parser.errors().status();
    config.file = file;
    return config;
  } catch (const YAML::Exception& e) {
    return invalid_input(location(name, e.mark) + ": invalid yaml: " + e.msg);
  } catch (const std::exception& e) {
    return invalid_input(name + ": cannot read graph: " + e.what());
  }
}

StatusOr<GraphConfig> load_graph_config(const std::filesystem::path& file) {
  StatusOr<std::string> text = read_file(file);
  if (!text.ok()) return text.status();
  return parse_graph_config(*text, file);
}

void set_param(NodeConfig& node, ConfigParam param) {
  auto it = std::find_if(node.params.begin(), node.params.end(),
                         [&](const ConfigParam& p) { return p.name == param.name; });
  if (it != node.params.end()) {
    it->where = std::move(param.where);
    it->value = std::move(param.value);
  } else {
    node.params.push_back(std::move(param));
  }
}

Status apply_overrides(GraphConfig& config, const std::vector<std::string>& overrides) {
  ErrorList errors;
  for (const std::string& text : overrides) {
    const std::string at = "--set '" + text + "'";
    const std::size_t equals = text.find('=');
    const std::string target = text.substr(0, equals);
    const std::size_t dot = target.find('.');
    if (equals == std::string::npos || dot == std::string::npos || dot == 0 ||
        dot + 1 == target.size() || target.find('.', dot + 1) != std::string::npos) {
      errors.add(at + ": expected node.param=value");
      continue;
    }
    const std::string id = target.substr(0, dot);
    const std::string name = target.substr(dot + 1);
    auto node = std::find_if(config.nodes.begin(), config.nodes.end(),
                             [&](const NodeConfig& n) { return n.id == id; });
    if (node == config.nodes.end()) {
      std::string ids;
      for (const NodeConfig& n : config.nodes) ids += (ids.empty() ? "" : ", ") + n.id;
      errors.add(at + ": unknown node '" + id + "' (nodes: " + ids + ")");
      continue;
    }
    YAML::Node parsed;
    try {
      parsed = YAML::Load(text.substr(equals + 1));
    } catch (const YAML::Exception& e) {
      errors.add(at + ": invalid value: " + e.msg);
      continue;
    } catch (const std::exception& e) {
      errors.add(at + ": invalid value: " + e.what());
      continue;
    }
    // Overrides come from a shell: relative paths are relative to the working directory.
    ConfigValue value =
        to_value(parsed, at, name, {}, [&](const YAML::Node&, const std::string& path) {
          return at + ": " + path;
        });
    set_param(*node, ConfigParam{name, at, std::move(value)});
  }
  return errors.empty() ? ok_status() : errors.status();
}

}  // namespace exvis::pipeline
