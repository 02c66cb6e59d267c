// Tests for whole-graph validation: every error with its file:line:column, cycles, order,
// parameter conversion and overrides.
#include "pipeline/graph.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "base/file_util.h"
#include "pipeline/executor.h"
#include "tests/support/test_data.h"
#include "tests/pipeline/test_nodes.h"

namespace exvis::pipeline {
namespace {

using testing::build;
using testing::Log;
using testing::build_error;
using testing::make_registry;

constexpr const char* kKnown =
    "test.add, test.constant, test.fail, test.kinds, test.sink, test.text";

TEST(GraphTest, UnknownNodeTypeListsTheKnownOnes) {
  const Registry registry = make_registry();
  EXPECT_EQ(build_error("nodes:\n  - id: a\n    type: test.cnst\n", registry),
            std::string("g.yaml:3:11: nodes[0].type: unknown node type 'test.cnst' (known: ") +
                kKnown + ")");
}

TEST(GraphTest, UnknownTypeDoesNotCascade) {
  const Registry registry = make_registry();
  EXPECT_EQ(build_error(R"(nodes:
  - id: a
    type: test.nope
  - id: s
    type: test.sink
    inputs: {value: a.value}
)",
                        registry),
            std::string("g.yaml:3:11: nodes[0].type: unknown node type 'test.nope' (known: ") +
                kKnown + ")");
}

TEST(GraphTest, ParameterTypeErrors) {
  const Registry registry = make_registry();
  EXPECT_EQ(build_error(R"(nodes:
  - id: k
    type: test.kinds
    params:
      flag: yes
      count: 2.5
      rate: -3
      name: [a]
      mode: fancy
      labels: x
      file:
      colour: red
)",
                        registry),
            "g.yaml:5:13: nodes[0].params.flag: expected true or false, got 'yes'\n"
            "g.yaml:6:14: nodes[0].params.count: expected an integer in [1, 10], got 2.5\n"
            "g.yaml:7:13: nodes[0].params.rate: expected a number in (0, 1], got -3\n"
            "g.yaml:8:13: nodes[0].params.name: expected a string, got a list\n"
            "g.yaml:9:13: nodes[0].params.mode: expected one of 'paper', 'shift', got 'fancy'\n"
            "g.yaml:10:15: nodes[0].params.labels: expected a list of strings, got 'x'\n"
            "g.yaml:11:7: nodes[0].params.file: expected a path, got nothing\n"
            "g.yaml:12:7: nodes[0].params.colour: unknown parameter 'colour' of test.kinds "
            "(parameters: flag, count, rate, name, file, mode, labels)");
}

TEST(GraphTest, ParameterConversionEdgeCases) {
  const Registry registry = make_registry();
  const std::string yaml = "nodes:\n  - {id: k, type: test.kinds, params: {file: f}}\n";
  auto error = [&](const std::string& set) { return build_error(yaml, registry, {set}); };
  EXPECT_EQ(error("k.count=abc"), "--set 'k.count=abc': expected an integer in [1, 10], got 'abc'");
  EXPECT_EQ(error("k.count=1e3"), "--set 'k.count=1e3': expected an integer in [1, 10], got 1e3");
  EXPECT_EQ(error("k.count=99999999999"),
            "--set 'k.count=99999999999': expected an integer in [1, 10], got 99999999999");
  EXPECT_EQ(error("k.rate=nan"), "--set 'k.rate=nan': expected a number in (0, 1], got nan");
  EXPECT_EQ(error("k.rate=0x1"), "--set 'k.rate=0x1': expected a number in (0, 1], got '0x1'");
  EXPECT_EQ(error("k.rate={a: 1}"),
            "--set 'k.rate={a: 1}': expected a number in (0, 1], got a map");
  EXPECT_EQ(error("k.flag=1"), "--set 'k.flag=1': expected true or false, got 1");
  EXPECT_EQ(error("k.labels=[a, {b: 1}]"),
            "--set 'k.labels=[a, {b: 1}]': labels[1]: expected a string, got a map");
  EXPECT_EQ(error("k.file="), "--set 'k.file=': expected a path, got nothing");
}

TEST(GraphTest, RangesHonourOpenAndClosedEnds) {
  const Registry registry = make_registry();
  const std::string kinds = "nodes:\n  - {id: k, type: test.kinds, params: {file: f}}\n";
  EXPECT_EQ(build_error(kinds, registry, {"k.rate=0"}),
            "--set 'k.rate=0': expected a number in (0, 1], got 0");
  EXPECT_EQ(build_error(kinds, registry, {"k.rate=1.0000001"}),
            "--set 'k.rate=1.0000001': expected a number in (0, 1], got 1.0000001");
  EXPECT_EQ(build_error(kinds, registry, {"k.count=0"}),
            "--set 'k.count=0': expected an integer in [1, 10], got 0");
  EXPECT_EQ(build_error(kinds, registry, {"k.count=11"}),
            "--set 'k.count=11': expected an integer in [1, 10], got 11");
  EXPECT_TRUE(build(kinds, registry, {"k.rate=1", "k.count=1"}).ok());
  EXPECT_TRUE(build(kinds, registry, {"k.rate=1e-9", "k.count=10"}).ok());

  const std::string add =
      "nodes:\n  - {id: c, type: test.constant, params: {number: 1}}\n"
      "  - {id: s, type: test.add, inputs: {a: c.value, b: c.value}}\n";
  EXPECT_TRUE(build(add, registry, {"s.offset=-100"}).ok());
  EXPECT_EQ(build_error(add, registry, {"s.offset=100"}),
            "--set 's.offset=100': expected a number in [-100, 100), got 100");
  EXPECT_EQ(build_error(add, registry, {"s.offset=-100.5"}),
            "--set 's.offset=-100.5': expected a number in [-100, 100), got -100.5");
}

// The values configure() sees, through the node's own summary of them.
std::string summary_of(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  const Registry registry = make_registry();
  StatusOr<Graph> graph = build(yaml, registry, overrides);
  if (!graph.ok()) return graph.status().message();
  StatusOr<Outputs> outputs = run_graph(*graph);
  if (!outputs.ok()) return outputs.status().message();
  return *outputs->get<std::string>("k.summary");
}

TEST(GraphTest, ParametersReachConfigureWithDefaults) {
  EXPECT_EQ(summary_of("nodes:\n  - {id: k, type: test.kinds, params: {file: f.npy}}\n"),
            "false 3 0.500000 - f.npy paper x");
  EXPECT_EQ(summary_of(R"(nodes:
  - id: k
    type: test.kinds
    params: {flag: True, count: +7, rate: .25, name: 42, file: /abs/f.npy, mode: shift,
             labels: [a, "b c"]}
)"),
            "true 7 0.250000 42 /abs/f.npy shift a b c");
}

TEST(GraphTest, PathParametersAreRelativeToTheGraphFile) {
  const Registry registry = make_registry();
  StatusOr<GraphConfig> config = parse_graph_config(
      "nodes:\n  - {id: k, type: test.kinds, params: {file: data/f.npy}}\n", "configs/g.yaml");
  ASSERT_TRUE(config.ok()) << config.status().message();
  StatusOr<Graph> graph = build_graph(*config, registry);
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  StatusOr<Outputs> outputs = run_graph(*graph);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  EXPECT_EQ(*outputs->get<std::string>("k.summary"),
            "false 3 0.500000 - configs/data/f.npy paper x");
  // An override is a command-line path: relative to the working directory.
  ASSERT_TRUE(apply_overrides(*config, {"k.file=out/f.npy"}).ok());
  graph = build_graph(*config, registry);
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  outputs = run_graph(*graph);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  EXPECT_EQ(*outputs->get<std::string>("k.summary"), "false 3 0.500000 - out/f.npy paper x");
}

TEST(GraphTest, MissingRequiredParameter) {
  const Registry registry = make_registry();
  EXPECT_EQ(build_error("nodes:\n  - id: k\n    type: test.kinds\n", registry),
            "g.yaml:2:5: nodes[0]: missing required parameter 'file' of test.kinds (a path)");
  EXPECT_EQ(build_error("nodes:\n  - id: k\n    type: test.kinds\n    params: {flag: true}\n",
                        registry),
            "g.yaml:4:13: nodes[0].params: missing required parameter 'file' of test.kinds "
            "(a path)");
}

TEST(GraphTest, NodesWithoutParametersOrPorts) {
  const Registry registry = make_registry();
  EXPECT_EQ(build_error(R"(nodes:
  - id: c
    type: test.constant
    params: {number: 1}
    inputs: {x: c.value}
  - id: s
    type: test.sink
    params: {x: 1}
    inputs: {value: c.value}
  - id: t
    type: test.sink
    inputs: {value: s.value}
)",
                        registry),
            "g.yaml:8:14: nodes[1].params.x: unknown parameter 'x' of test.sink (it has no "
            "parameters)\n"
            "g.yaml:5:14: nodes[0].inputs.x: test.constant has no input 'x' (it has no inputs)\n"
            "g.yaml:12:21: nodes[2].inputs.value: node 's' (test.sink) has no output 'value' (it "
            "has no outputs)");
}

TEST(GraphTest, InputErrorsNameNodesPortsAndTypes) {
  const Registry registry = make_registry();
  EXPECT_EQ(build_error(R"(nodes:
  - id: one
    type: test.constant
    params: {number: 1}
  - id: words
    type: test.text
  - id: sum
    type: test.add
    inputs:
      a: one.valu
      b: words.text
      d: one.value
      c: two.value
  - id: out
    type: test.sink
)",
                        registry),
            "g.yaml:10:10: nodes[2].inputs.a: node 'one' (test.constant) has no output 'valu' "
            "(outputs: value)\n"
            "g.yaml:11:10: nodes[2].inputs.b: type mismatch: 'words.text' (test.text) is string, "
            "'sum.b' (test.add) expects double\n"
            "g.yaml:12:7: nodes[2].inputs.d: test.add has no input 'd' (inputs: a, b, c)\n"
            "g.yaml:13:10: nodes[2].inputs.c: unknown node 'two' (nodes: one, words, sum, out)\n"
            "g.yaml:14:5: nodes[3]: missing required input 'value' of test.sink (double)");
}

TEST(GraphTest, MissingRequiredInputAtTheInputsMap) {
  const Registry registry = make_registry();
  EXPECT_EQ(build_error(R"(nodes:
  - {id: one, type: test.constant, params: {number: 1}}
  - id: sum
    type: test.add
    inputs: {a: one.value}
)",
                        registry),
            "g.yaml:5:13: nodes[1].inputs: missing required input 'b' of test.add (double)");
}

TEST(GraphTest, OptionalInputMayStayUnconnected) {
  const Registry registry = make_registry();
  StatusOr<Graph> graph = build(R"(nodes:
  - {id: one, type: test.constant, params: {number: 1}}
  - {id: sum, type: test.add, inputs: {a: one.value, b: one.value}}
)",
                                registry);
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  const GraphNode& sum = graph->nodes()[1];
  ASSERT_EQ(sum.inputs.size(), 3u);
  EXPECT_EQ(sum.inputs[0].node, 0);
  EXPECT_EQ(sum.inputs[0].port, 0);
  EXPECT_EQ(sum.inputs[2].node, -1);  // c
}

TEST(GraphTest, CycleIsNamedInDataFlowOrder) {
  const Registry registry = make_registry();
  EXPECT_EQ(build_error(R"(nodes:
  - id: a
    type: test.add
    inputs: {a: c.sum, b: k.value}
  - id: b
    type: test.add
    inputs: {a: a.sum, b: k.value}
  - id: c
    type: test.add
    inputs: {a: b.sum, b: k.value}
  - id: k
    type: test.constant
    params: {number: 1}
)",
                        registry),
            "g.yaml:4:17: nodes[0].inputs.a: cycle: a -> b -> c -> a");
}

TEST(GraphTest, CycleFoundFromAnyStartIsRotatedToItsFirstNode) {
  const Registry registry = make_registry();
  // The search starts at 'k', enters the cycle at 'z' and must still report it from 'x'.
  EXPECT_EQ(build_error(R"(nodes:
  - {id: k, type: test.sink, inputs: {value: z.sum}}
  - {id: x, type: test.add, inputs: {a: y.sum, b: y.sum}}
  - {id: y, type: test.add, inputs: {a: one.value, b: z.sum}}
  - {id: z, type: test.add, inputs: {a: one.value, b: x.sum}}
  - {id: one, type: test.constant, params: {number: 1}}
)",
                        registry),
            "g.yaml:3:41: nodes[1].inputs.a: cycle: x -> z -> y -> x");
}

TEST(GraphTest, SelfLoopIsACycle) {
  const Registry registry = make_registry();
  EXPECT_EQ(build_error("nodes:\n  - id: s\n    type: test.add\n    inputs: {a: s.sum, b: s.sum}\n",
                        registry),
            "g.yaml:4:17: nodes[0].inputs.a: cycle: s -> s");
}

TEST(GraphTest, OrderIsTopologicalAndFollowsTheFile) {
  const Registry registry = make_registry();
  StatusOr<Graph> graph = build(R"(nodes:
  - {id: sink, type: test.sink, inputs: {value: sum.sum}}
  - {id: sum, type: test.add, inputs: {a: c1.value, b: c2.value}}
  - {id: c1, type: test.constant, params: {number: 1}}
  - {id: c2, type: test.constant, params: {number: 2}}
  - {id: c3, type: test.constant, params: {number: 3}}
)",
                                registry);
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  EXPECT_EQ(graph->order_ids(), (std::vector<std::string>{"c1", "c2", "sum", "sink", "c3"}));

  graph = build(R"(nodes:
  - {id: a, type: test.constant, params: {number: 1}}
  - {id: b, type: test.constant, params: {number: 2}}
  - {id: left, type: test.add, inputs: {a: b.value, b: a.value}}
  - {id: right, type: test.add, inputs: {a: a.value, b: left.sum}}
  - {id: top, type: test.add, inputs: {a: right.sum, b: left.sum}}
)",
                registry);
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  EXPECT_EQ(graph->order_ids(), (std::vector<std::string>{"a", "b", "left", "right", "top"}));
  EXPECT_EQ(graph->find("right"), 3);
  EXPECT_EQ(graph->find("nope"), -1);
}

// Fails configure() when its bounds are the wrong way round, a check no schema can express.
class RangeNode final : public Node {
 public:
  static constexpr Param<double> kLow{"low"};
  static constexpr Param<double> kHigh{"high"};
  static Contract contract() {
    Contract c("a range");
    c.param(kLow, "low end").default_value(0.0);
    c.param(kHigh, "high end").default_value(1.0);
    return c;
  }
  Status configure(const Params& params) override {
    if (params.get(kLow) >= params.get(kHigh)) {
      return invalid_input("low (" + std::to_string(params.get(kLow)) + ") must be below high");
    }
    return ok_status();
  }
  Status run(Context&) override { return ok_status(); }
};

// Reads parameters its contract does not declare, or with the wrong C++ type.
class SloppyNode final : public Node {
 public:
  static constexpr Param<double> kDeclared{"declared"};
  static constexpr Param<int> kDeclaredAsInt{"declared"};
  static constexpr Param<double> kOther{"other"};
  static constexpr Param<std::string> kOptional{"optional"};
  static Contract contract() {
    Contract c("reads parameters badly");
    c.param(kDeclared, "a number").default_value(1.0);
    c.param(kOptional, "optional, no default");
    return c;
  }
  Status configure(const Params& params) override {
    if (mode == 0) (void)params.get(kOther);
    if (mode == 1) (void)params.get(kDeclaredAsInt);
    if (mode == 2) (void)params.get(kOptional);
    if (mode == 3 && params.find(kOptional).has_value()) return invalid_input("unexpected");
    return ok_status();
  }
  Status run(Context&) override { return ok_status(); }
  static inline int mode = 0;
};

TEST(GraphTest, ConfigureErrorsNameTheNode) {
  Registry registry;
  ASSERT_TRUE(registry.add<RangeNode>("test.range").ok());
  EXPECT_EQ(build_error("nodes:\n  - id: r\n    type: test.range\n    params: {low: 2}\n",
                        registry),
            "g.yaml:2:5: node 'r' (test.range): low (2.000000) must be below high");
  EXPECT_TRUE(build("nodes:\n  - {id: r, type: test.range, params: {high: 3, low: 2}}\n",
                    registry)
                  .ok());
}

TEST(GraphTest, ParameterMisuseIsAnInternalError) {
  Registry registry;
  ASSERT_TRUE(registry.add<SloppyNode>("test.sloppy").ok());
  const std::string yaml = "nodes:\n  - {id: s, type: test.sloppy}\n";
  SloppyNode::mode = 0;
  EXPECT_EQ(build_error(yaml, registry),
            "g.yaml:2:5: node 's' (test.sloppy): reads parameter 'other', which its contract "
            "does not declare");
  SloppyNode::mode = 1;
  EXPECT_EQ(build_error(yaml, registry),
            "g.yaml:2:5: node 's' (test.sloppy): reads parameter 'declared' (double) as int");
  SloppyNode::mode = 2;
  EXPECT_EQ(build_error(yaml, registry),
            "g.yaml:2:5: node 's' (test.sloppy): reads optional parameter 'optional' with get() "
            "but it has no value; use find()");
  SloppyNode::mode = 3;
  EXPECT_TRUE(build(yaml, registry).ok());
}

TEST(GraphTest, OverridesAreAppliedBeforeValidation) {
  Log log;
  const Registry registry = make_registry(&log);
  const std::string yaml = R"(nodes:
  - {id: one, type: test.constant, params: {number: 1}}
  - {id: out, type: test.sink, inputs: {value: one.value}}
)";
  StatusOr<Graph> graph = build(yaml, registry, {"one.number=5"});
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  ASSERT_TRUE(run_graph(*graph).ok());
  EXPECT_EQ(log, (Log{"run one", "run out got 5.000000"}));

  EXPECT_EQ(build_error(yaml, registry, {"one.nmber=5"}),
            "--set 'one.nmber=5': unknown parameter 'nmber' of test.constant (parameters: "
            "number)");
  EXPECT_EQ(build_error(yaml, registry, {"one.number=five"}),
            "--set 'one.number=five': expected a number, got 'five'");
  EXPECT_EQ(build_error(yaml, registry, {"out.number=1"}),
            "--set 'out.number=1': unknown parameter 'number' of test.sink (it has no "
            "parameters)");
}

TEST(GraphTest, LoadGraphReadsOverridesAndValidates) {
  exvis::testing::TempDir dir;
  ASSERT_TRUE(write_file_atomically(dir / "g.yaml",
                                    "nodes:\n  - {id: k, type: test.kinds, params: {file: f}}\n")
                  .ok());
  Registry registry = make_registry();
  StatusOr<Graph> graph = load_graph(dir / "g.yaml", registry, {"k.count=4"});
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  EXPECT_EQ(graph->nodes()[0].params.values().size(), 6u);  // all but the optional 'name'
  graph = load_graph(dir / "g.yaml", registry, {"k.count=40"});
  ASSERT_FALSE(graph.ok());
  EXPECT_EQ(graph.status().message(), "--set 'k.count=40': expected an integer in [1, 10], got 40");
}

}  // namespace
}  // namespace exvis::pipeline
