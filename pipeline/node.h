// Node: the unit of work in an exvis graph, and Context: what a node sees while it runs.
//
// A node class, as exvis writes them (see pipeline/examples/example_plugin.cc for a whole one):
//
//   // Example config:
//   //   - id: louder
//   //     type: example.scale
//   //     inputs: {value: source.value}
//   //     params: {factor: 2}
//   class ScaleNode final : public pipeline::Node {
//    public:
//     static constexpr pipeline::Input<double> kValue{"value"};
//     static constexpr pipeline::Output<double> kScaled{"scaled"};
//     static constexpr pipeline::Param<double> kFactor{"factor"};
//
//     static pipeline::Contract contract() {
//       pipeline::Contract c("multiplies a number by a factor");
//       c.input(kValue, "the number").output(kScaled, "factor x value");
//       c.param(kFactor, "the factor").greater_than(0).default_value(1.0);
//       return c;
//     }
//     Status configure(const pipeline::Params& params) override {
//       factor_ = params.get(kFactor);
//       return ok_status();
//     }
//     Status run(pipeline::Context& ctx) override {
//       ctx.set(kScaled, factor_ * ctx.get(kValue));
//       return ok_status();
//     }
//    private:
//     double factor_ = 1.0;
//   };
//   EXVIS_REGISTER_NODE(ScaleNode, "example.scale");   // pipeline/registry.h
//
// Files: a node that writes files writes them atomically (base/file_util.h: AtomicFile,
// write_file_atomically), so a run that fails anywhere leaves no half-written output; the
// executor does not clean up after a failed run.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

#include "base/status.h"
#include "pipeline/contract.h"
#include "pipeline/packet.h"
#include "pipeline/params.h"

namespace exvis::pipeline {

class Context;

class Node {
 public:
  virtual ~Node() = default;

  // Called once, during graph validation, before any node runs: check and keep the parameters.
  // The values already satisfy the contract; check what the schema cannot say (combinations).
  virtual Status configure(const Params& params);

  // Reads the inputs and writes every output. The inputs are present and typed as the contract
  // says. A node that finds its outputs already present (Context::has) may return early.
  virtual Status run(Context& ctx) = 0;
};

// The ports of one node during one run. Inputs are shared with their producers; outputs are
// shared with consumers and with the run's results: nothing is deep-copied.
//
// Reading a port the contract does not declare, or with another C++ type, writing an output
// twice, or writing an undeclared one is a bug in the node: get() then returns a
// default-constructed value, the write is ignored, and the executor fails the node with an
// internal error naming the port, even when run() returned ok.
class Context {
 public:
  // inputs[i] feeds contract.inputs()[i] (nullptr: optional and unconnected); outputs[i] holds
  // contract.outputs()[i] (may arrive filled: a preset output).
  Context(std::string_view node_id, const Contract& contract, std::vector<const Packet*> inputs,
          std::vector<Packet>& outputs);

  template <PortValue T>
  const T& get(const Input<T>& port) {
    static_assert(std::is_default_constructible_v<T>,
                  "Context::get needs a default-constructible type; use share()");
    if (const Packet* packet = input(port.name, typeid(T), /*optional=*/false)) {
      return *packet->get_if<T>();
    }
    return fallback<T>();
  }
  // nullptr when the input is not connected.
  template <PortValue T>
  const T* get(const OptionalInput<T>& port) {
    const Packet* packet = input(port.name, typeid(T), /*optional=*/true);
    return packet != nullptr ? packet->get_if<T>() : nullptr;
  }
  // Shares the input value, e.g. to pass it on as an output without a copy.
  template <PortValue T>
  std::shared_ptr<const T> share(const Input<T>& port) {
    const Packet* packet = input(port.name, typeid(T), false);
    return packet != nullptr ? packet->share<T>() : nullptr;
  }
  template <PortValue T>
  std::shared_ptr<const T> share(const OptionalInput<T>& port) {
    const Packet* packet = input(port.name, typeid(T), true);
    return packet != nullptr ? packet->share<T>() : nullptr;
  }

  template <PortValue T>
  void set(const Output<T>& port, std::type_identity_t<T> value) {
    store(port.name, Packet::of<T>(std::move(value)));
  }
  template <PortValue T>
  void set(const Output<T>& port, std::shared_ptr<const T> value) {
    store(port.name, Packet(std::move(value)));
  }
  // Whether the output already holds a value (preset by the caller, or written in this run).
  template <PortValue T>
  bool has(const Output<T>& port) const {
    return has_output(port.name);
  }

  const std::string& node_id() const { return node_id_; }
  const Status& misuse() const { return misuse_; }

 private:
  const Packet* input(std::string_view port, const std::type_info& type, bool optional);
  void store(std::string_view port, Packet packet);
  bool has_output(std::string_view port) const;
  void record(std::string message);

  template <typename T>
  const T& fallback() {
    std::shared_ptr<const T> value = std::make_shared<T>();
    const T& ref = *value;
    fallbacks_.push_back(std::move(value));
    return ref;
  }

  std::string node_id_;
  const Contract* contract_;
  std::vector<const Packet*> inputs_;
  std::vector<Packet>* outputs_;
  std::vector<bool> written_;
  std::vector<std::shared_ptr<const void>> fallbacks_;
  Status misuse_;
};

}  // namespace exvis::pipeline
