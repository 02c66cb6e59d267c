// Tests for running graphs: order, packets shared without copies, first failure, presets.
#include "pipeline/executor.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/sequence.h"
#include "tests/pipeline/test_nodes.h"

namespace exvis::pipeline {
namespace {

using testing::add_logging;
using testing::build;
using testing::Log;
using testing::LoggingNode;
using testing::make_registry;

// test.frames: a sequence of `frames` frames of 2 points, value = frame index.
class FramesNode final : public LoggingNode {
 public:
  static constexpr Output<Sequence> kSequence{"sequence"};
  static constexpr Param<int> kFrames{"frames"};
  explicit FramesNode(Log* log = nullptr) : LoggingNode(log) {}
  static Contract contract() {
    Contract c("a made-up sequence");
    c.output(kSequence, "T x 6 frames");
    c.param(kFrames, "T").at_least(1).default_value(4);
    return c;
  }
  Status configure(const Params& params) override {
    frames_ = params.get(kFrames);
    return ok_status();
  }
  Status run(Context& ctx) override {
    Sequence sequence;
    sequence.frames.resize(frames_, 6);
    for (int t = 0; t < frames_; ++t) sequence.frames.row(t).setConstant(static_cast<float>(t));
    sequence.name = ctx.node_id();
    ctx.set(kSequence, std::move(sequence));
    return ok_status();
  }

 private:
  int frames_ = 4;
};

// test.pass: forwards its sequence untouched, sharing it.
class PassNode final : public LoggingNode {
 public:
  static constexpr Input<Sequence> kIn{"sequence"};
  static constexpr Output<Sequence> kOut{"sequence"};
  explicit PassNode(Log* log = nullptr) : LoggingNode(log) {}
  static Contract contract() {
    Contract c("passes a sequence on");
    c.input(kIn, "any").output(kOut, "the same");
    return c;
  }
  Status run(Context& ctx) override {
    note("pass " + std::to_string(reinterpret_cast<std::uintptr_t>(&ctx.get(kIn))));
    ctx.set(kOut, ctx.share(kIn));
    return ok_status();
  }
};

// test.cached: 7, unless its output is already there (Festival style).
class CachedNode final : public LoggingNode {
 public:
  static constexpr Output<double> kValue{"value"};
  explicit CachedNode(Log* log = nullptr) : LoggingNode(log) {}
  static Contract contract() {
    Contract c("seven, or what is already there");
    c.output(kValue, "the number");
    return c;
  }
  Status run(Context& ctx) override {
    if (ctx.has(kValue)) {
      note("skip " + ctx.node_id());
      return ok_status();
    }
    note("run " + ctx.node_id());
    ctx.set(kValue, 7.0);
    return ok_status();
  }
};

// test.buggy: misuses its context in the way `mode` says.
class BuggyNode final : public LoggingNode {
 public:
  static constexpr Input<double> kValue{"value"};
  static constexpr Input<double> kUndeclared{"nope"};
  static constexpr OptionalInput<double> kValueAsOptional{"value"};
  static constexpr Output<double> kOut{"out"};
  static constexpr Output<double> kUndeclaredOut{"other"};
  static constexpr Output<std::string> kOutAsText{"out"};
  explicit BuggyNode(Log* log = nullptr) : LoggingNode(log) {}
  static Contract contract() {
    Contract c("misbehaves");
    c.input(kValue, "a number").output(kOut, "a number");
    return c;
  }
  Status run(Context& ctx) override {
    switch (mode) {
      case 0: ctx.set(kOut, ctx.get(kUndeclared)); break;
      case 1: ctx.set(kOut, 1.0); ctx.set(kOut, 2.0); break;
      case 2: ctx.set(kUndeclaredOut, 1.0); break;
      case 3: ctx.set(kOutAsText, std::string("x")); break;
      case 4: break;  // writes nothing
      case 5: throw std::runtime_error("out of cheese");
      case 6: {
        const double* value = ctx.get(kValueAsOptional);  // null: misused
        ctx.set(kOut, value != nullptr ? *value : 0.0);
        break;
      }
    }
    return ok_status();
  }
  static inline int mode = 0;
};

Registry full_registry(Log* log) {
  Registry registry = make_registry(log);
  add_logging<FramesNode>(registry, "test.frames", log);
  add_logging<PassNode>(registry, "test.pass", log);
  add_logging<CachedNode>(registry, "test.cached", log);
  add_logging<BuggyNode>(registry, "test.buggy", log);
  return registry;
}

constexpr const char* kSumGraph = R"(nodes:
  - {id: out, type: test.sink, inputs: {value: sum.sum}}
  - id: sum
    type: test.add
    inputs: {a: one.value, b: two.value, c: two.value}
    params: {offset: 0.5}
  - {id: one, type: test.constant, params: {number: 1}}
  - {id: two, type: test.constant, params: {number: 2}}
)";

TEST(ExecutorTest, RunsInTopologicalOrderAndCollectsOutputs) {
  Log log;
  const Registry registry = full_registry(&log);
  StatusOr<Graph> graph = build(kSumGraph, registry);
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  StatusOr<Outputs> outputs = run_graph(*graph);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  EXPECT_EQ(log, (Log{"run one", "run two", "run sum", "run out got 5.500000"}));
  ASSERT_EQ(outputs->size(), 3u);
  EXPECT_EQ(*outputs->get<double>("sum.sum"), 5.5);
  EXPECT_EQ(*outputs->get<double>("one.value"), 1.0);
  EXPECT_EQ(outputs->get<std::string>("sum.sum"), nullptr);  // another type
  EXPECT_EQ(outputs->find("sum.nope"), nullptr);
  EXPECT_EQ(outputs->find("sum.sum")->type_name(), "double");
}

TEST(ExecutorTest, ReportsProgress) {
  const Registry registry = full_registry(nullptr);
  StatusOr<Graph> graph = build(kSumGraph, registry);
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  std::vector<std::string> events;
  RunOptions options;
  options.progress = [&](const NodeEvent& event) {
    events.push_back(std::string(event.kind == NodeEvent::Kind::kStarted ? "start " : "done ") +
                     std::string(event.id) + " " + std::string(event.type) + " " +
                     std::to_string(event.position) + "/" + std::to_string(event.count) +
                     (event.kind == NodeEvent::Kind::kFinished && event.ok ? " ok" : "") +
                     (event.seconds < 0 ? " negative time" : ""));
  };
  ASSERT_TRUE(run_graph(*graph, options).ok());
  EXPECT_EQ(events, (std::vector<std::string>{
                        "start one test.constant 1/4", "done one test.constant 1/4 ok",
                        "start two test.constant 2/4", "done two test.constant 2/4 ok",
                        "start sum test.add 3/4", "done sum test.add 3/4 ok",
                        "start out test.sink 4/4", "done out test.sink 4/4 ok"}));
}

TEST(ExecutorTest, StopsAtTheFirstFailingNode) {
  Log log;
  const Registry registry = full_registry(&log);
  StatusOr<Graph> graph = build(R"(nodes:
  - {id: one, type: test.constant, params: {number: 1}}
  - id: bad
    type: test.fail
    inputs: {value: one.value}
    params: {message: "component 3 has zero neutral energy"}
  - {id: out, type: test.sink, inputs: {value: bad.value}}
  - {id: later, type: test.constant, params: {number: 2}}
)",
                                registry);
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  std::vector<std::string> finished;
  RunOptions options;
  options.progress = [&](const NodeEvent& event) {
    if (event.kind == NodeEvent::Kind::kFinished) {
      finished.push_back(std::string(event.id) + (event.ok ? " ok" : " failed"));
    }
  };
  StatusOr<Outputs> outputs = run_graph(*graph, options);
  ASSERT_FALSE(outputs.ok());
  EXPECT_EQ(outputs.status().code(), ErrorCode::kNumerical);  // the node's own code
  EXPECT_EQ(outputs.status().message(),
            "g.yaml:3:5: node 'bad' (test.fail): component 3 has zero neutral energy");
  EXPECT_EQ(log, (Log{"run one", "run bad"}));
  EXPECT_EQ(finished, (std::vector<std::string>{"one ok", "bad failed"}));
}

TEST(ExecutorTest, PacketsAreSharedNotCopied) {
  Log log;
  const Registry registry = full_registry(&log);
  StatusOr<Graph> graph = build(R"(nodes:
  - {id: take, type: test.frames, params: {frames: 1000}}
  - {id: p1, type: test.pass, inputs: {sequence: take.sequence}}
  - {id: p2, type: test.pass, inputs: {sequence: p1.sequence}}
)",
                                registry);
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  StatusOr<Outputs> outputs = run_graph(*graph);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  std::shared_ptr<const Sequence> first = outputs->get<Sequence>("take.sequence");
  std::shared_ptr<const Sequence> last = outputs->get<Sequence>("p2.sequence");
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first.get(), last.get());
  EXPECT_EQ(first->num_frames(), 1000);
  EXPECT_EQ(first->frames(999, 5), 999.0f);
  const std::string address = std::to_string(reinterpret_cast<std::uintptr_t>(first.get()));
  EXPECT_EQ(log, (Log{"pass " + address, "pass " + address}));
}

TEST(ExecutorTest, PresetOutputsLetNodesReturnEarly) {
  Log log;
  const Registry registry = full_registry(&log);
  const std::string yaml = R"(nodes:
  - {id: cache, type: test.cached}
  - {id: out, type: test.sink, inputs: {value: cache.value}}
)";
  StatusOr<Graph> graph = build(yaml, registry);
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  ASSERT_TRUE(run_graph(*graph).ok());
  EXPECT_EQ(log, (Log{"run cache", "run out got 7.000000"}));

  log.clear();
  RunOptions options;
  options.preset["cache.value"] = Packet::of(3.0);
  StatusOr<Outputs> outputs = run_graph(*graph, options);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  EXPECT_EQ(log, (Log{"skip cache", "run out got 3.000000"}));
  EXPECT_EQ(*outputs->get<double>("cache.value"), 3.0);
}

TEST(ExecutorTest, BadPresetsAreRefusedBeforeAnythingRuns) {
  Log log;
  const Registry registry = full_registry(&log);
  StatusOr<Graph> graph = build("nodes:\n  - {id: cache, type: test.cached}\n", registry);
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  auto error = [&](const std::string& ref, Packet packet) {
    RunOptions options;
    options.preset[ref] = std::move(packet);
    StatusOr<Outputs> outputs = run_graph(*graph, options);
    return outputs.ok() ? std::string("<ran>") : outputs.status().message();
  };
  EXPECT_EQ(error("cache", Packet::of(1.0)), "preset 'cache': expected 'node.port'");
  EXPECT_EQ(error("nope.value", Packet::of(1.0)), "preset 'nope.value': unknown node 'nope'");
  EXPECT_EQ(error("cache.v", Packet::of(1.0)),
            "preset 'cache.v': node 'cache' (test.cached) has no output 'v'");
  EXPECT_EQ(error("cache.value", Packet::of(std::string("7"))),
            "preset 'cache.value': string given, output 'value' is double");
  EXPECT_EQ(error("cache.value", Packet()),
            "preset 'cache.value': empty packet given, output 'value' is double");
  EXPECT_TRUE(log.empty());
}

TEST(ExecutorTest, ContextMisuseFailsTheNode) {
  const Registry registry = full_registry(nullptr);
  StatusOr<Graph> graph = build(R"(nodes:
  - {id: one, type: test.constant, params: {number: 1}}
  - {id: b, type: test.buggy, inputs: {value: one.value}}
)",
                                registry);
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  const std::vector<std::string> expected = {
      "reads input 'nope', which its contract does not declare",
      "writes output 'out' twice",
      "writes output 'other', which its contract does not declare",
      "writes string to output 'out', which is double",
      "finished without writing output 'out'",
      "run() threw: out of cheese",
      "reads input 'value' as optional, but it is required",
  };
  for (int mode = 0; mode < static_cast<int>(expected.size()); ++mode) {
    BuggyNode::mode = mode;
    StatusOr<Outputs> outputs = run_graph(*graph);
    ASSERT_FALSE(outputs.ok()) << "mode " << mode;
    EXPECT_EQ(outputs.status().code(), ErrorCode::kInternal) << "mode " << mode;
    EXPECT_EQ(outputs.status().message(), "g.yaml:3:5: node 'b' (test.buggy): " + expected[mode]);
  }
}

TEST(ExecutorTest, AGraphRunsAgainWithFreshValues) {
  Log log;
  const Registry registry = full_registry(&log);
  StatusOr<Graph> graph = build(kSumGraph, registry);
  ASSERT_TRUE(graph.ok()) << graph.status().message();
  StatusOr<Outputs> first = run_graph(*graph);
  StatusOr<Outputs> second = run_graph(*graph);
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ(*first->get<double>("sum.sum"), *second->get<double>("sum.sum"));
  EXPECT_NE(first->get<double>("sum.sum").get(), second->get<double>("sum.sum").get());
  EXPECT_EQ(log.size(), 8u);
}

TEST(PacketTest, HoldsSharesAndChecksTypes) {
  Packet empty;
  EXPECT_TRUE(empty.empty());
  EXPECT_EQ(empty.type_name(), "");
  EXPECT_EQ(empty.get_if<double>(), nullptr);
  Packet number = Packet::of(2.5);
  EXPECT_TRUE(number.holds<double>());
  EXPECT_FALSE(number.holds<std::int64_t>());
  EXPECT_EQ(*number.get_if<double>(), 2.5);
  EXPECT_EQ(number.get_if<std::string>(), nullptr);
  Packet copy = number;  // shares the value
  EXPECT_EQ(copy.get_if<double>(), number.get_if<double>());
  EXPECT_EQ(Packet::of(Annotation{}).type_name(), "annotation");
  EXPECT_EQ(Packet::of(std::filesystem::path("a")).type_name(), "path");
  EXPECT_TRUE(Packet(std::shared_ptr<const double>()).empty());
}

}  // namespace
}  // namespace exvis::pipeline
