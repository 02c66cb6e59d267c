// Tests for the registry, contracts, static registration and the `exvis nodes` text.
#include "pipeline/registry.h"

#include <gtest/gtest.h>

#include <string>

#include "pipeline/describe.h"
#include "pipeline/executor.h"
#include "tests/pipeline/test_nodes.h"

namespace exvis::pipeline {

// Two C++ types that both claim the port type name "thing".
struct ThingA {};
struct ThingB {};
template <> struct PortType<ThingA> { static constexpr std::string_view kName = "thing"; };
template <> struct PortType<ThingB> { static constexpr std::string_view kName = "thing"; };

namespace {

using testing::make_registry;

Contract contract_with(std::function<void(Contract&)> edit) {
  Contract c("a test contract");
  edit(c);
  return c;
}

std::unique_ptr<Node> no_node() { return nullptr; }

std::string add_error(Contract contract) {
  Registry registry;
  Status status = registry.add("a.b", std::move(contract), no_node);
  return status.ok() ? std::string("<added>") : status.message();
}

TEST(RegistryTest, FindsAndListsNodes) {
  const Registry registry = make_registry();
  EXPECT_EQ(registry.size(), 6u);
  ASSERT_NE(registry.find("test.add"), nullptr);
  EXPECT_EQ(registry.find("test.add")->doc(), "adds two or three numbers");
  EXPECT_TRUE(registry.find("test.add")->origin.empty());
  EXPECT_EQ(registry.find("test"), nullptr);
  EXPECT_EQ(registry.known_types(),
            "test.add, test.constant, test.fail, test.kinds, test.sink, test.text");
  ASSERT_EQ(registry.nodes().size(), 6u);
  EXPECT_EQ(registry.nodes().front()->type, "test.add");
  EXPECT_EQ(registry.nodes().back()->type, "test.text");
  StatusOr<const NodeInfo*> unknown = registry.get("test.ad");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().code(), ErrorCode::kNotFound);
  EXPECT_EQ(unknown.status().message(),
            "unknown node type 'test.ad' (known: test.add, test.constant, test.fail, "
            "test.kinds, test.sink, test.text)");
  EXPECT_EQ(Registry().get("x").status().message(), "unknown node type 'x' (known: none)");
}

TEST(RegistryTest, DuplicateNameIsAnError) {
  Registry registry = make_registry();
  Status status = registry.add<testing::SinkNode>("test.add");
  EXPECT_EQ(status.message(),
            "node type 'test.add' is already registered (linked into the program)");
  status = registry.add("test.x", testing::SinkNode::contract(), no_node, "libmine.so");
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(registry.add<testing::SinkNode>("test.x").message(),
            "node type 'test.x' is already registered (from plugin 'libmine.so')");
  EXPECT_EQ(registry.find("test.add")->doc(), "adds two or three numbers");  // unchanged
}

TEST(RegistryTest, TypeNamesAreDottedLowerCase) {
  Registry registry;
  for (const char* bad : {"", "Align.dtw", "align..dtw", ".align", "align.", "align dtw"}) {
    EXPECT_EQ(registry.add<testing::SinkNode>(bad).message(),
              "invalid node type name '" + std::string(bad) +
                  "' (dot-separated lower-case letters, digits and '_', e.g. align.dtw)");
  }
  EXPECT_TRUE(registry.add<testing::SinkNode>("sink").ok());
  EXPECT_TRUE(registry.add<testing::SinkNode>("sink_2.open_face.v1").ok());
}

TEST(RegistryTest, BrokenContractsAreRefusedAtRegistration) {
  EXPECT_EQ(add_error(Contract()), "node type 'a.b': contract has no doc line");
  EXPECT_EQ(add_error(contract_with([](Contract& c) {
              c.input(Input<double>{"x"}, "").input(OptionalInput<double>{"x"}, "");
            })),
            "node type 'a.b': duplicate input port 'x'");
  EXPECT_EQ(add_error(contract_with([](Contract& c) { c.output(Output<double>{"Out"}, ""); })),
            "node type 'a.b': output port 'Out' is not a lower-case identifier");
  EXPECT_EQ(add_error(contract_with([](Contract& c) {
              c.param(Param<int>{"p"}, "");
              c.param(Param<double>{"p"}, "");
            })),
            "node type 'a.b': duplicate parameter 'p'");
  EXPECT_EQ(add_error(contract_with([](Contract& c) {
              c.param(Param<int>{"p"}, "").required().default_value(1);
            })),
            "node type 'a.b': parameter 'p' is required but has a default");
  EXPECT_EQ(add_error(contract_with([](Contract& c) {
              c.param(Param<double>{"p"}, "").greater_than(0).at_most(1).default_value(2.0);
            })),
            "node type 'a.b': parameter 'p': default 2 is not a number in (0, 1]");
  EXPECT_EQ(add_error(contract_with([](Contract& c) {
              c.param(Param<int>{"n"}, "").at_least(1).at_most(0);
            })),
            "node type 'a.b': parameter 'n': empty range in [1, 0]");
  EXPECT_EQ(add_error(contract_with([](Contract& c) {
              c.param(Param<double>{"x"}, "").greater_than(1).at_most(1);
            })),
            "node type 'a.b': parameter 'x': empty range in (1, 1]");
  EXPECT_EQ(add_error(contract_with([](Contract& c) {
              c.param(Param<std::string>{"mode"}, "").one_of({"a", "b"}).default_value("c");
            })),
            "node type 'a.b': parameter 'mode': default c is not one of 'a', 'b'");
  EXPECT_EQ(add_error(contract_with([](Contract& c) {
              c.param(Param<std::string>{"mode"}, "").one_of({"a", "a"});
            })),
            "node type 'a.b': parameter 'mode': duplicate choice 'a'");
  EXPECT_EQ(add_error(contract_with([](Contract& c) {
              c.param(Param<std::string>{"mode"}, "").one_of({});
            })),
            "node type 'a.b': parameter 'mode': enum without choices");
  EXPECT_EQ(add_error(contract_with([](Contract& c) { c.param(Param<bool>{"2x"}, ""); })),
            "node type 'a.b': parameter '2x' is not a lower-case identifier");
  Registry registry;
  EXPECT_EQ(registry.add("a.b", testing::SinkNode::contract(), nullptr).message(),
            "node type 'a.b' has no factory");
}

TEST(RegistryTest, OnePortTypeNameMeansOneCppType) {
  Registry registry;
  ASSERT_TRUE(registry
                  .add("a.make", contract_with([](Contract& c) {
                         c.output(Output<ThingA>{"thing"}, "");
                       }),
                       no_node)
                  .ok());
  EXPECT_EQ(registry
                .add("b.use", contract_with([](Contract& c) { c.input(Input<ThingB>{"in"}, ""); }),
                     no_node)
                .message(),
            "node type 'b.use': port 'in' has type 'thing', a name that node type 'a.make' uses "
            "for a different C++ type");
  const Contract same_type =
      contract_with([](Contract& c) { c.input(Input<ThingA>{"in"}, ""); });
  EXPECT_TRUE(registry.add("c.use", same_type, no_node).ok());
}

TEST(RegistryTest, LinkedNodesSurviveStaticLinking) {
  Registry registry;
  ASSERT_TRUE(add_linked_nodes(registry).ok());
  ASSERT_NE(registry.find("linked.source"), nullptr);
  ASSERT_NE(registry.find("linked.double"), nullptr);
  EXPECT_EQ(registry.find("linked.double")->doc(), "doubles a number");

  StatusOr<GraphConfig> config = parse_graph_config(
      "nodes:\n  - {id: answer, type: linked.source}\n"
      "  - {id: twice, type: linked.double, inputs: {value: answer.value}}\n",
      "g.yaml");
  ASSERT_TRUE(config.ok()) << config.status().message();
  StatusOr<Graph> graph = build_graph(*config, registry);
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  StatusOr<Outputs> outputs = run_graph(*graph);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  EXPECT_EQ(*outputs->get<double>("twice.twice"), 84.0);

  // Each registry is separate; adding the linked nodes twice to one is a duplicate.
  EXPECT_EQ(add_linked_nodes(registry).message(),
            "linked_nodes.cc: node type 'linked.source' is already registered (linked into the "
            "program)");
  Registry other;
  EXPECT_TRUE(add_linked_nodes(other).ok());
}

TEST(DescribeTest, RendersPortsAndParametersFromTheContract) {
  const Registry registry = make_registry();
  EXPECT_EQ(describe_node(*registry.find("test.add")),
            "test.add: adds two or three numbers\n"
            "  inputs:\n"
            "    a  double            first\n"
            "    b  double            second\n"
            "    c  double, optional  third, if any\n"
            "  outputs:\n"
            "    sum  double  a + b + c + offset\n"
            "  params:\n"
            "    offset  double in [-100, 100), default 0  added to the sum\n");
  EXPECT_EQ(describe_node(*registry.find("test.kinds")),
            "test.kinds: every kind of parameter\n"
            "  inputs: none\n"
            "  outputs:\n"
            "    summary  string  the values, as text\n"
            "  params:\n"
            "    flag    bool, default false                a switch\n"
            "    count   int in [1, 10], default 3          how many\n"
            "    rate    double in (0, 1], default 0.5      a fraction\n"
            "    name    string, optional                   a name\n"
            "    file    path, required                     a file\n"
            "    mode    one of paper|shift, default paper  how\n"
            "    labels  list of strings, default [x]       some labels\n");
}

TEST(DescribeTest, ListsEveryNodeAndItsOrigin) {
  Registry registry;
  ASSERT_TRUE(registry.add("b.sink", testing::SinkNode::contract(), no_node, "libb.so").ok());
  ASSERT_TRUE(registry.add<testing::TextNode>("a.text").ok());
  EXPECT_EQ(describe_nodes(registry),
            "a.text: a fixed string\n"
            "  inputs: none\n"
            "  outputs:\n"
            "    text  string  the string\n"
            "  params: none\n"
            "\n"
            "b.sink: consumes a number\n"
            "  from plugin 'libb.so'\n"
            "  inputs:\n"
            "    value  double  the number\n"
            "  outputs: none\n"
            "  params: none\n");
  EXPECT_EQ(describe_nodes(Registry()), "");
}

}  // namespace
}  // namespace exvis::pipeline
