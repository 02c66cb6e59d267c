// Tests for reading graph files: structure, positions in messages, overrides.
#include "pipeline/graph_config.h"

#include <gtest/gtest.h>

#include <string>

#include "base/file_util.h"
#include "tests/support/test_data.h"

namespace exvis::pipeline {
namespace {

std::string parse_error(const std::string& yaml) {
  StatusOr<GraphConfig> config = parse_graph_config(yaml, "g.yaml");
  return config.ok() ? std::string("<parsed>") : config.status().message();
}

TEST(GraphConfigTest, ReadsNodesParamsAndInputsWithPositions) {
  StatusOr<GraphConfig> config = parse_graph_config(R"(nodes:
  - id: one
    type: test.constant
    params: {number: 1, labels: [a, b]}
  - id: sum
    type: test.add
    inputs:
      a: one.value
      b: one.value
)",
                                                    "configs/g.yaml");
  ASSERT_TRUE(config.ok()) << config.status().message();
  ASSERT_EQ(config->nodes.size(), 2u);
  const NodeConfig& one = config->nodes[0];
  EXPECT_EQ(one.id, "one");
  EXPECT_EQ(one.type, "test.constant");
  EXPECT_EQ(one.where, "configs/g.yaml:2:5: nodes[0]");
  EXPECT_EQ(one.location, "configs/g.yaml:2:5");
  EXPECT_EQ(one.type_where, "configs/g.yaml:3:11: nodes[0].type");
  EXPECT_EQ(one.params_where, "configs/g.yaml:4:13: nodes[0].params");
  ASSERT_EQ(one.params.size(), 2u);
  EXPECT_EQ(one.params[0].name, "number");
  EXPECT_EQ(one.params[0].where, "configs/g.yaml:4:14: nodes[0].params.number");
  EXPECT_EQ(one.params[0].value.kind, ConfigValue::Kind::kScalar);
  EXPECT_EQ(one.params[0].value.text, "1");
  EXPECT_EQ(one.params[0].value.where, "configs/g.yaml:4:22: nodes[0].params.number");
  EXPECT_EQ(one.params[0].value.base_dir, "configs");
  const ConfigValue& labels = one.params[1].value;
  ASSERT_EQ(labels.kind, ConfigValue::Kind::kList);
  ASSERT_EQ(labels.items.size(), 2u);
  EXPECT_EQ(labels.items[1].text, "b");
  EXPECT_EQ(labels.items[1].where, "configs/g.yaml:4:37: nodes[0].params.labels[1]");
  const NodeConfig& sum = config->nodes[1];
  EXPECT_EQ(sum.inputs_where, "configs/g.yaml:8:7: nodes[1].inputs");
  ASSERT_EQ(sum.inputs.size(), 2u);
  EXPECT_EQ(sum.inputs[1].port, "b");
  EXPECT_EQ(sum.inputs[1].source, "one.value");
  EXPECT_EQ(sum.inputs[1].where, "configs/g.yaml:9:7: nodes[1].inputs.b");
  EXPECT_EQ(sum.inputs[1].source_where, "configs/g.yaml:9:10: nodes[1].inputs.b");
}

TEST(GraphConfigTest, EmptyFileIsAnError) {
  EXPECT_EQ(parse_error(""), "g.yaml: empty graph file, expected a map with 'nodes'");
  EXPECT_EQ(parse_error("# only a comment\n"),
            "g.yaml: empty graph file, expected a map with 'nodes'");
}

TEST(GraphConfigTest, MissingFileIsAnError) {
  exvis::testing::TempDir dir;
  StatusOr<GraphConfig> config = load_graph_config(dir / "nope.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_EQ(config.status().code(), ErrorCode::kNotFound);
  EXPECT_EQ(config.status().message(), "no such file '" + (dir / "nope.yaml").string() + "'");
}

TEST(GraphConfigTest, LoadsFromFile) {
  exvis::testing::TempDir dir;
  ASSERT_TRUE(write_file_atomically(dir / "g.yaml", "nodes:\n  - {id: a, type: t.x}\n").ok());
  StatusOr<GraphConfig> config = load_graph_config(dir / "g.yaml");
  ASSERT_TRUE(config.ok()) << config.status().message();
  EXPECT_EQ(config->file, dir / "g.yaml");
  EXPECT_EQ(config->nodes.at(0).where, (dir / "g.yaml").string() + ":2:5: nodes[0]");
}

TEST(GraphConfigTest, InvalidYamlGivesItsPosition) {
  // Truncated inside a flow map.
  EXPECT_EQ(parse_error("nodes:\n  - id: a\n    params: {number: 0."),
            "g.yaml:3:1: invalid yaml: end of map flow not found");
  EXPECT_EQ(parse_error("nodes:\n  - id: a\n    inputs: [a, b\n"),
            "g.yaml:4:1: invalid yaml: end of sequence flow not found");
  EXPECT_EQ(parse_error("nodes:\n\t- id: a\n"), "g.yaml:2:2: invalid yaml: illegal block entry");
  // Nesting deep enough to exhaust a recursive parser is refused, not a crash.
  EXPECT_NE(parse_error("nodes: " + std::string(100000, '[')).find("g.yaml:1:1: invalid yaml: "),
            std::string::npos);
}

TEST(GraphConfigTest, SelfReferencingAliasAndGarbageDoNotCrash) {
  StatusOr<GraphConfig> config =
      parse_graph_config("nodes:\n  - id: a\n    type: t.x\n    params: {x: &a [*a]}\n", "g.yaml");
  ASSERT_TRUE(config.ok()) << config.status().message();
  const ConfigValue& x = config->nodes[0].params[0].value;
  ASSERT_EQ(x.kind, ConfigValue::Kind::kList);
  ASSERT_EQ(x.items.size(), 1u);
  EXPECT_EQ(x.items[0].kind, ConfigValue::Kind::kList);
  EXPECT_TRUE(x.items[0].items.empty());  // one level only
  EXPECT_EQ(parse_error(std::string("\x01\x02\xff\x00nodes", 9)).substr(0, 7), "g.yaml:");
}

TEST(GraphConfigTest, TruncatedFileReportsWhatIsMissing) {
  // Valid YAML cut after a key: "ty" is a key without value.
  EXPECT_EQ(parse_error("nodes:\n  - id: a\n    ty"),
            "g.yaml:3:5: nodes[0].ty: unknown key 'ty' (keys: id, type, params, inputs)\n"
            "g.yaml:2:5: nodes[0]: missing 'type'");
}

TEST(GraphConfigTest, WrongShapesAreNamed) {
  EXPECT_EQ(parse_error("- a\n- b\n"), "g.yaml:1:1: expected a map with 'nodes', got a list");
  EXPECT_EQ(parse_error("just text"),
            "g.yaml:1:1: expected a map with 'nodes', got 'just text'");
  EXPECT_EQ(parse_error("plugins: []\n"), "g.yaml:1:1: missing 'nodes'");
  EXPECT_EQ(parse_error("nodes: {a: 1}\n"),
            "g.yaml:1:8: nodes: expected a list of nodes, got a map");
  EXPECT_EQ(parse_error("nodes:\n"), "g.yaml:1:1: nodes: expected a list of nodes, got nothing");
  EXPECT_EQ(parse_error("nodes: []\n"), "g.yaml:1:8: nodes: expected at least one node");
  EXPECT_EQ(parse_error("nodes:\n  - foo\n"),
            "g.yaml:2:5: nodes[0]: expected a map with id, type, params, inputs, got 'foo'");
  EXPECT_EQ(parse_error("nodes:\n  - id: [a]\n    type: {x: 1}\n"),
            "g.yaml:2:9: nodes[0].id: expected a name, got a list\n"
            "g.yaml:3:11: nodes[0].type: expected a name, got a map");
  EXPECT_EQ(parse_error("nodes:\n  - id: a\n    type: t.x\n    params: [1, 2]\n"),
            "g.yaml:4:13: nodes[0].params: expected a map of parameter: value, got a list");
  EXPECT_EQ(parse_error("nodes:\n  - id: a\n    type: t.x\n    inputs: a.b\n"),
            "g.yaml:4:13: nodes[0].inputs: expected a map of port: node.port, got 'a.b'");
  EXPECT_EQ(parse_error("nodes:\n  - id: a\n    type: t.x\n    params:\n      ? [k]\n      : v\n"),
            "g.yaml:5:9: nodes[0].params: expected a name as key, got a list");
}

TEST(GraphConfigTest, MissingAndUnknownKeys) {
  EXPECT_EQ(parse_error("nodes:\n  - params: {}\n"),
            "g.yaml:2:5: nodes[0]: missing 'id'\ng.yaml:2:5: nodes[0]: missing 'type'");
  EXPECT_EQ(parse_error("nodes:\n  - id: a\n    type: t.x\n    parms: {}\n"),
            "g.yaml:4:5: nodes[0].parms: unknown key 'parms' (keys: id, type, params, inputs)");
  EXPECT_EQ(parse_error("nodes:\n  - {id: a, type: t.x}\nnode: 1\n"),
            "g.yaml:3:1: node: unknown key 'node' (keys: nodes, plugins)");
}

TEST(GraphConfigTest, EmptyParamsAndInputsAreAllowed) {
  StatusOr<GraphConfig> config =
      parse_graph_config("nodes:\n  - id: a\n    type: t.x\n    params:\n    inputs:\n", "g.yaml");
  ASSERT_TRUE(config.ok()) << config.status().message();
  EXPECT_TRUE(config->nodes[0].params.empty());
  EXPECT_EQ(config->nodes[0].params_where, "g.yaml:4:5: nodes[0].params");
}

TEST(GraphConfigTest, BadIdsAndDuplicates) {
  EXPECT_EQ(parse_error("nodes:\n  - {id: a.b, type: t.x}\n  - {id: 1a, type: t.x}\n"),
            "g.yaml:2:10: nodes[0].id: invalid id 'a.b' (letters, digits, '_' and '-', not "
            "starting with a digit or '-')\n"
            "g.yaml:3:10: nodes[1].id: invalid id '1a' (letters, digits, '_' and '-', not "
            "starting with a digit or '-')");
  EXPECT_EQ(parse_error("nodes:\n  - {id: a, type: t.x}\n  - {id: b, type: t.x}\n"
                        "  - {id: a, type: t.y}\n"),
            "g.yaml:4:10: nodes[2].id: duplicate id 'a' (first: nodes[0])");
  EXPECT_EQ(parse_error("nodes:\n  - id: a\n    type: t.x\n    params: {x: 1, y: 2, x: 3}\n"),
            "g.yaml:4:26: nodes[0].params.x: duplicate key 'x' (first at 4:14)");
  EXPECT_EQ(parse_error("nodes:\n  - id: a\n    id: b\n    type: t.x\n"),
            "g.yaml:3:5: nodes[0].id: duplicate key 'id' (first at 2:5)");
}

TEST(GraphConfigTest, BadInputReferences) {
  EXPECT_EQ(parse_error("nodes:\n  - id: a\n    type: t.x\n"
                        "    inputs: {p: b, q: [b.c], r: b.c.d, s: .c, t: b.}\n"),
            "g.yaml:4:17: nodes[0].inputs.p: expected 'node.port', got 'b'\n"
            "g.yaml:4:23: nodes[0].inputs.q: expected 'node.port', got a list\n"
            "g.yaml:4:33: nodes[0].inputs.r: expected 'node.port', got 'b.c.d'\n"
            "g.yaml:4:43: nodes[0].inputs.s: expected 'node.port', got '.c'\n"
            "g.yaml:4:50: nodes[0].inputs.t: expected 'node.port', got 'b.'");
  // A missing value is reported at its key.
  EXPECT_EQ(parse_error("nodes:\n  - id: a\n    type: t.x\n    inputs:\n      p:\n"),
            "g.yaml:5:7: nodes[0].inputs.p: expected 'node.port', got nothing");
}

TEST(GraphConfigTest, PluginsAreRelativeToTheFile) {
  StatusOr<GraphConfig> config = parse_graph_config(
      "plugins: [../lib/libp.so, /opt/libq.so]\nnodes:\n  - {id: a, type: t.x}\n",
      "configs/g.yaml");
  ASSERT_TRUE(config.ok()) << config.status().message();
  ASSERT_EQ(config->plugins.size(), 2u);
  EXPECT_EQ(config->plugins[0].path, std::filesystem::path("configs/../lib/libp.so"));
  EXPECT_EQ(config->plugins[0].where, "configs/g.yaml:1:11: plugins[0]");
  EXPECT_EQ(config->plugins[1].path, std::filesystem::path("/opt/libq.so"));
  EXPECT_EQ(parse_error("plugins: libp.so\nnodes:\n  - {id: a, type: t.x}\n"),
            "g.yaml:1:10: plugins: expected a list of plugin files, got 'libp.so'");
  EXPECT_EQ(parse_error("plugins: [{a: 1}]\nnodes:\n  - {id: a, type: t.x}\n"),
            "g.yaml:1:11: plugins[0]: expected a plugin file, got a map");
}

TEST(GraphConfigTest, ReportsEveryStructuralErrorAtOnce) {
  std::string yaml = "nodes:\n";
  for (int i = 0; i < 25; ++i) yaml += "  - x\n";
  const std::string message = parse_error(yaml);
  EXPECT_EQ(message.substr(0, message.find('\n')),
            "g.yaml:2:5: nodes[0]: expected a map with id, type, params, inputs, got 'x'");
  EXPECT_NE(message.find("g.yaml:21:5: nodes[19]:"), std::string::npos);
  EXPECT_EQ(message.find("nodes[20]"), std::string::npos);
  EXPECT_EQ(message.substr(message.rfind('\n') + 1), "... and 5 more errors");
}

GraphConfig two_nodes() {
  StatusOr<GraphConfig> config = parse_graph_config(
      "nodes:\n  - id: a\n    type: t.x\n    params: {band: 0.1}\n  - {id: b, type: t.y}\n",
      "configs/g.yaml");
  EXPECT_TRUE(config.ok()) << config.status().message();
  return config.ok() ? *config : GraphConfig{};
}

TEST(GraphConfigTest, OverridesReplaceOrAddParameters) {
  GraphConfig config = two_nodes();
  ASSERT_TRUE(apply_overrides(config, {"a.band=0.2", "b.names=[x, 'y z']", "a.band=0.3"}).ok());
  ASSERT_EQ(config.nodes[0].params.size(), 1u);
  const ConfigParam& band = config.nodes[0].params[0];
  EXPECT_EQ(band.value.text, "0.3");
  EXPECT_EQ(band.where, "--set 'a.band=0.3'");
  EXPECT_EQ(band.value.where, "--set 'a.band=0.3'");
  // Relative paths in overrides are relative to the working directory, not the file.
  EXPECT_TRUE(band.value.base_dir.empty());
  ASSERT_EQ(config.nodes[1].params.size(), 1u);
  const ConfigValue& names = config.nodes[1].params[0].value;
  ASSERT_EQ(names.kind, ConfigValue::Kind::kList);
  ASSERT_EQ(names.items.size(), 2u);
  EXPECT_EQ(names.items[1].text, "y z");
  EXPECT_EQ(names.items[1].where, "--set 'b.names=[x, 'y z']': names[1]");
}

TEST(GraphConfigTest, BadOverridesNameTheOverride) {
  GraphConfig config = two_nodes();
  Status status = apply_overrides(
      config, {"a.band", "band=1", "a.=1", "a.b.c=1", "c.band=1", "a.band=[1,"});
  EXPECT_EQ(status.message(),
            "--set 'a.band': expected node.param=value\n"
            "--set 'band=1': expected node.param=value\n"
            "--set 'a.=1': expected node.param=value\n"
            "--set 'a.b.c=1': expected node.param=value\n"
            "--set 'c.band=1': unknown node 'c' (nodes: a, b)\n"
            "--set 'a.band=[1,': invalid value: end of sequence flow not found");
  EXPECT_EQ(config.nodes[0].params[0].value.text, "0.1");  // untouched
}

}  // namespace
}  // namespace exvis::pipeline
