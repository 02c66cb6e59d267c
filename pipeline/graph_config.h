// Graph files: the YAML a user writes, read into plain structs that remember where each value
// came from, and `--set node.param=value` overrides applied on top.
//
//   plugins: [../build/libmy_nodes.so]          # optional; relative to this file
//   nodes:
//     - id: neutral
//       type: source.openface_csv
//       params: {path: ../data/take_01.csv}       # path parameters: relative to this file
//     - id: align
//       type: align.dtw
//       inputs: {reference: neutral.sequence, query: expressive.sequence}
//       params: {band: 0.1}
//
// Every message starts with where: "configs/dub.yaml:14:9: nodes[2].params.band: ..." (line
// and column 1-based) or, for an override, "--set 'align.band=-3': ...".
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "base/status.h"

namespace exvis::pipeline {

// One YAML value as written, before it is checked against a parameter schema.
struct ConfigValue {
  enum class Kind { kNull, kScalar, kList, kMap };
  Kind kind = Kind::kNull;
  std::string text;                // kScalar: the scalar, unquoted
  std::vector<ConfigValue> items;  // kList; items of items are kept by kind only
  std::string where;               // "g.yaml:4:21: nodes[0].params.band" or "--set 'a.b=3'"
  // Relative path values are taken relative to this folder (the graph file's folder; empty
  // for overrides, which are relative to the working directory like any command-line path).
  std::filesystem::path base_dir;
};

struct ConfigParam {
  std::string name;
  std::string where;  // where the key is written (for "unknown parameter")
  ConfigValue value;
};

struct ConfigInput {
  std::string port;
  std::string source;        // "node.port" as written
  std::string where;         // the key
  std::string source_where;  // the value
};

struct NodeConfig {
  std::string id;
  std::string type;
  std::string location;    // "g.yaml:7:5": the node's first key
  std::string where;       // "g.yaml:7:5: nodes[1]"
  std::string id_where;
  std::string type_where;
  std::string params_where;  // the params map, or `where` when absent
  std::string inputs_where;  // the inputs map, or `where` when absent
  std::vector<ConfigParam> params;  // in file order, overrides applied
  std::vector<ConfigInput> inputs;  // in file order
};

struct PluginConfig {
  std::filesystem::path path;  // resolved against the graph file's folder
  std::string where;
};

struct GraphConfig {
  std::filesystem::path file;  // as given, for messages
  std::vector<PluginConfig> plugins;
  std::vector<NodeConfig> nodes;
};

// Reads and checks the file's structure (not yet the node types or parameters, which need a
// registry). Errors, all of them at once, one a line: unreadable or empty file, invalid YAML,
// wrong shapes (a list where a map is expected), missing or unknown keys, duplicate keys,
// malformed ids, types or input references.
StatusOr<GraphConfig> load_graph_config(const std::filesystem::path& file);

// The same from text; `file` names it in messages and anchors relative paths.
StatusOr<GraphConfig> parse_graph_config(std::string_view text, const std::filesystem::path& file);

// Sets a parameter of `node`: replaces the one of that name (value and where) or appends it.
void set_param(NodeConfig& node, ConfigParam param);

// Applies `node.param=value` overrides in order, each replacing or adding one parameter.
// The value is YAML (a scalar or a flow list: 0.2, paper, [a, b]). Unknown parameters and bad
// values are reported by graph validation, naming the override.
Status apply_overrides(GraphConfig& config, const std::vector<std::string>& overrides);

}  // namespace exvis::pipeline
