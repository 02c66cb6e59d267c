// Tiny nodes for the pipeline tests: numbers in, numbers out, a log of what ran.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "base/status.h"
#include "pipeline/contract.h"
#include "pipeline/graph.h"
#include "pipeline/graph_config.h"
#include "pipeline/node.h"
#include "pipeline/registry.h"

namespace exvis::pipeline::testing {

// What the nodes of one test did, in order: "run a", "skip b", ...
using Log = std::vector<std::string>;

class LoggingNode : public Node {
 public:
  explicit LoggingNode(Log* log) : log_(log) {}

 protected:
  void note(const std::string& what) {
    if (log_ != nullptr) log_->push_back(what);
  }

 private:
  Log* log_;
};

// test.constant: a number from a parameter.
class ConstantNode final : public LoggingNode {
 public:
  static constexpr Output<double> kValue{"value"};
  static constexpr Param<double> kNumber{"number"};

  explicit ConstantNode(Log* log = nullptr) : LoggingNode(log) {}
  static Contract contract() {
    Contract c("a number from a parameter");
    c.output(kValue, "the number");
    c.param(kNumber, "the number").required();
    return c;
  }
  Status configure(const Params& params) override {
    number_ = params.get(kNumber);
    return ok_status();
  }
  Status run(Context& ctx) override {
    note("run " + ctx.node_id());
    ctx.set(kValue, number_);
    return ok_status();
  }

 private:
  double number_ = 0.0;
};

// test.add: a + b (+ c when connected) + offset.
class AddNode final : public LoggingNode {
 public:
  static constexpr Input<double> kA{"a"};
  static constexpr Input<double> kB{"b"};
  static constexpr OptionalInput<double> kC{"c"};
  static constexpr Output<double> kSum{"sum"};
  static constexpr Param<double> kOffset{"offset"};

  explicit AddNode(Log* log = nullptr) : LoggingNode(log) {}
  static Contract contract() {
    Contract c("adds two or three numbers");
    c.input(kA, "first").input(kB, "second").input(kC, "third, if any");
    c.output(kSum, "a + b + c + offset");
    c.param(kOffset, "added to the sum").at_least(-100).less_than(100).default_value(0.0);
    return c;
  }
  Status configure(const Params& params) override {
    offset_ = params.get(kOffset);
    return ok_status();
  }
  Status run(Context& ctx) override {
    note("run " + ctx.node_id());
    const double* c = ctx.get(kC);
    ctx.set(kSum, ctx.get(kA) + ctx.get(kB) + (c != nullptr ? *c : 0.0) + offset_);
    return ok_status();
  }

 private:
  double offset_ = 0.0;
};

// test.sink: takes a number, produces nothing; remembers what it saw.
class SinkNode final : public LoggingNode {
 public:
  static constexpr Input<double> kValue{"value"};

  explicit SinkNode(Log* log = nullptr) : LoggingNode(log) {}
  static Contract contract() {
    Contract c("consumes a number");
    c.input(kValue, "the number");
    return c;
  }
  Status run(Context& ctx) override {
    note("run " + ctx.node_id() + " got " + std::to_string(ctx.get(kValue)));
    return ok_status();
  }
};

// test.text: a string output, for type mismatches.
class TextNode final : public LoggingNode {
 public:
  static constexpr Output<std::string> kText{"text"};

  explicit TextNode(Log* log = nullptr) : LoggingNode(log) {}
  static Contract contract() {
    Contract c("a fixed string");
    c.output(kText, "the string");
    return c;
  }
  Status run(Context& ctx) override {
    note("run " + ctx.node_id());
    ctx.set(kText, std::string("hello"));
    return ok_status();
  }
};

// test.fail: fails with its message; takes an optional number so it can sit mid-graph.
class FailNode final : public LoggingNode {
 public:
  static constexpr OptionalInput<double> kValue{"value"};
  static constexpr Output<double> kValueOut{"value"};
  static constexpr Param<std::string> kMessage{"message"};

  explicit FailNode(Log* log = nullptr) : LoggingNode(log) {}
  static Contract contract() {
    Contract c("always fails");
    c.input(kValue, "ignored").output(kValueOut, "never written");
    c.param(kMessage, "the error message").default_value("boom");
    return c;
  }
  Status configure(const Params& params) override {
    message_ = params.get(kMessage);
    return ok_status();
  }
  Status run(Context& ctx) override {
    note("run " + ctx.node_id());
    return numerical_error(message_);
  }

 private:
  std::string message_;
};

// test.kinds: one parameter of every kind; `summary` echoes the values it was configured with.
class KindsNode final : public LoggingNode {
 public:
  static constexpr Output<std::string> kSummary{"summary"};
  static constexpr Param<bool> kFlag{"flag"};
  static constexpr Param<int> kCount{"count"};
  static constexpr Param<double> kRate{"rate"};
  static constexpr Param<std::string> kName{"name"};
  static constexpr Param<std::filesystem::path> kFile{"file"};
  static constexpr Param<std::string> kMode{"mode"};
  static constexpr Param<std::vector<std::string>> kLabels{"labels"};

  explicit KindsNode(Log* log = nullptr) : LoggingNode(log) {}
  static Contract contract() {
    Contract c("every kind of parameter");
    c.output(kSummary, "the values, as text");
    c.param(kFlag, "a switch").default_value(false);
    c.param(kCount, "how many").at_least(1).at_most(10).default_value(3);
    c.param(kRate, "a fraction").greater_than(0).at_most(1).default_value(0.5);
    c.param(kName, "a name");
    c.param(kFile, "a file").required();
    c.param(kMode, "how").one_of({"paper", "shift"}).default_value("paper");
    c.param(kLabels, "some labels").default_value({"x"});
    return c;
  }
  Status configure(const Params& params) override {
    summary_ = std::string(params.get(kFlag) ? "true" : "false") + " " +
               std::to_string(params.get(kCount)) + " " + std::to_string(params.get(kRate)) +
               " " + params.find(kName).value_or("-") + " " + params.get(kFile).string() + " " +
               params.get(kMode);
    for (const std::string& label : params.get(kLabels)) summary_ += " " + label;
    return ok_status();
  }
  Status run(Context& ctx) override {
    ctx.set(kSummary, summary_);
    return ok_status();
  }

 private:
  std::string summary_;
};

template <NodeClass T>
void add_logging(Registry& registry, const std::string& type, Log* log) {
  Status status = registry.add(type, T::contract(), [log] { return std::make_unique<T>(log); });
  ASSERT_TRUE(status.ok()) << status.message();
}

// A registry with the test nodes above, all logging to `log` (may be null).
inline Registry make_registry(Log* log = nullptr) {
  Registry registry;
  add_logging<ConstantNode>(registry, "test.constant", log);
  add_logging<AddNode>(registry, "test.add", log);
  add_logging<SinkNode>(registry, "test.sink", log);
  add_logging<TextNode>(registry, "test.text", log);
  add_logging<FailNode>(registry, "test.fail", log);
  add_logging<KindsNode>(registry, "test.kinds", log);
  return registry;
}

// Parses `yaml` as if it were the file "g.yaml", applies `overrides` and builds the graph.
inline StatusOr<Graph> build(const std::string& yaml, const Registry& registry,
                             const std::vector<std::string>& overrides = {}) {
  StatusOr<GraphConfig> config = parse_graph_config(yaml, "g.yaml");
  if (!config.ok()) return config.status();
  if (Status status = apply_overrides(*config, overrides); !status.ok()) return status;
  return build_graph(*config, registry);
}

// The error message of a build that must fail ("<built>" if it did not).
inline std::string build_error(const std::string& yaml, const Registry& registry,
                               const std::vector<std::string>& overrides = {}) {
  StatusOr<Graph> graph = build(yaml, registry, overrides);
  return graph.ok() ? std::string("<built>") : graph.status().message();
}

}  // namespace exvis::pipeline::testing
