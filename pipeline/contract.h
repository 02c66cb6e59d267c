// Contracts: the typed ports and the parameter schema a node class declares once, in contract().
//
// A node class names its ports and parameters as static constexpr handles and lists them, with a
// one-line doc each, in `static Contract contract()`. Graph validation checks every edge and
// every parameter against the contract before anything runs.
#pragma once

#include <concepts>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "base/status.h"
#include "pipeline/packet.h"

namespace exvis::pipeline {

// Port handles, declared once per node class, e.g.
//   static constexpr Input<Sequence> kReference{"reference"};
// Nodes read and write through them (Context::get, Context::set), so the C++ type is checked
// at compile time and the name is written once.
template <PortValue T>
struct Input {
  std::string_view name;
};
template <PortValue T>
struct OptionalInput {
  std::string_view name;
};
template <PortValue T>
struct Output {
  std::string_view name;
};

enum class ParamType { kBool, kInt, kDouble, kString, kPath, kEnum, kStringList };

// "bool", "int", "double", "string", "path", "enum", "list of strings".
std::string_view param_type_name(ParamType type);

// The C++ types a parameter can have: bool, int, double, std::string (plain or enum, see
// ParamBuilder::one_of), std::filesystem::path and std::vector<std::string>.
using ParamValue =
    std::variant<bool, int, double, std::string, std::filesystem::path, std::vector<std::string>>;

template <typename T>
concept ParamValueType = std::same_as<T, bool> || std::same_as<T, int> ||
                         std::same_as<T, double> || std::same_as<T, std::string> ||
                         std::same_as<T, std::filesystem::path> ||
                         std::same_as<T, std::vector<std::string>>;

// Parameter handle, declared once per node class, e.g.
//   static constexpr Param<double> kBand{"band"};
// and read in configure() with params.get(kBand).
template <ParamValueType T>
struct Param {
  std::string_view name;
};

// One end of a numeric range; `open` excludes the value itself.
struct Bound {
  double value = 0.0;
  bool open = false;
};

struct PortSpec {
  std::string name;
  TypeTag type;
  bool optional = false;  // inputs only: may stay unconnected
  std::string doc;
};

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kString;
  std::string doc;
  bool required = false;
  std::optional<ParamValue> default_value;
  std::optional<Bound> min;       // kInt, kDouble
  std::optional<Bound> max;       // kInt, kDouble
  std::vector<std::string> choices;  // kEnum

  // What a value must look like, for messages: "a number in (0, 1]", "an integer >= 1",
  // "one of 'paper', 'shift'", "true or false", "a list of strings".
  std::string expectation() const;
  // One line for `exvis nodes`: "double in (0, 1], default 0.1".
  std::string summary() const;
  // Whether a number satisfies [min, max] with their open or closed ends.
  bool in_range(double value) const;
  // Whether an enum admits `choice`.
  bool allows(std::string_view choice) const;
};

// A parameter value as a user would write it in a graph file: 0.1, true, paper, [a, b].
std::string format_param_value(const ParamValue& value);

class Contract;

// Refines the parameter just added by Contract::param(); valid until the next param() call.
template <ParamValueType T>
class ParamBuilder {
 public:
  ParamBuilder(Contract& contract, std::size_t index) : contract_(&contract), index_(index) {}

  ParamBuilder& required();
  ParamBuilder& default_value(T value);
  ParamBuilder& at_least(double value)
    requires std::same_as<T, int> || std::same_as<T, double>
  {
    return bound(/*is_min=*/true, value, /*open=*/false);
  }
  ParamBuilder& greater_than(double value)
    requires std::same_as<T, int> || std::same_as<T, double>
  {
    return bound(true, value, true);
  }
  ParamBuilder& at_most(double value)
    requires std::same_as<T, int> || std::same_as<T, double>
  {
    return bound(false, value, false);
  }
  ParamBuilder& less_than(double value)
    requires std::same_as<T, int> || std::same_as<T, double>
  {
    return bound(false, value, true);
  }
  // Makes a string parameter an enum: the value must be one of `choices`.
  ParamBuilder& one_of(std::vector<std::string> choices)
    requires std::same_as<T, std::string>;

 private:
  ParamSpec& spec();
  ParamBuilder& bound(bool is_min, double value, bool open);

  Contract* contract_;
  std::size_t index_;
};

class Contract {
 public:
  Contract() = default;  // empty; check() refuses it
  explicit Contract(std::string doc) : doc_(std::move(doc)) {}

  template <PortValue T>
  Contract& input(const Input<T>& port, std::string doc) {
    inputs_.push_back(PortSpec{std::string(port.name), TypeTag::of<T>(), false, std::move(doc)});
    return *this;
  }
  template <PortValue T>
  Contract& input(const OptionalInput<T>& port, std::string doc) {
    inputs_.push_back(PortSpec{std::string(port.name), TypeTag::of<T>(), true, std::move(doc)});
    return *this;
  }
  template <PortValue T>
  Contract& output(const Output<T>& port, std::string doc) {
    outputs_.push_back(PortSpec{std::string(port.name), TypeTag::of<T>(), false, std::move(doc)});
    return *this;
  }
  template <ParamValueType T>
  ParamBuilder<T> param(const Param<T>& param, std::string doc);

  const std::string& doc() const { return doc_; }
  const std::vector<PortSpec>& inputs() const { return inputs_; }
  const std::vector<PortSpec>& outputs() const { return outputs_; }
  const std::vector<ParamSpec>& params() const { return params_; }

  // Index into inputs()/outputs()/params(), or -1.
  int find_input(std::string_view name) const;
  int find_output(std::string_view name) const;
  int find_param(std::string_view name) const;

  // Checks that the contract itself is well formed: names are identifiers and unique, bounds
  // are ordered, defaults have the declared type and satisfy the range or the choices.
  // The registry calls it, so a broken contract is an error at registration, not at run time.
  Status check() const;

 private:
  template <ParamValueType T>
  friend class ParamBuilder;

  std::string doc_;
  std::vector<PortSpec> inputs_;
  std::vector<PortSpec> outputs_;
  std::vector<ParamSpec> params_;
};

// ---- implementation of the templates ----

template <ParamValueType T>
constexpr ParamType param_type_of() {
  if constexpr (std::same_as<T, bool>) return ParamType::kBool;
  if constexpr (std::same_as<T, int>) return ParamType::kInt;
  if constexpr (std::same_as<T, double>) return ParamType::kDouble;
  if constexpr (std::same_as<T, std::string>) return ParamType::kString;
  if constexpr (std::same_as<T, std::filesystem::path>) return ParamType::kPath;
  if constexpr (std::same_as<T, std::vector<std::string>>) return ParamType::kStringList;
}

template <ParamValueType T>
ParamBuilder<T> Contract::param(const Param<T>& param, std::string doc) {
  ParamSpec spec;
  spec.name = std::string(param.name);
  spec.type = param_type_of<T>();
  spec.doc = std::move(doc);
  params_.push_back(std::move(spec));
  return ParamBuilder<T>(*this, params_.size() - 1);
}

template <ParamValueType T>
ParamSpec& ParamBuilder<T>::spec() {
  return contract_->params_[index_];
}

template <ParamValueType T>
ParamBuilder<T>& ParamBuilder<T>::required() {
  spec().required = true;
  return *this;
}

template <ParamValueType T>
ParamBuilder<T>& ParamBuilder<T>::default_value(T value) {
  spec().default_value = ParamValue(std::in_place_type<T>, std::move(value));
  return *this;
}

template <ParamValueType T>
ParamBuilder<T>& ParamBuilder<T>::bound(bool is_min, double value, bool open) {
  (is_min ? spec().min : spec().max) = Bound{value, open};
  return *this;
}

template <ParamValueType T>
ParamBuilder<T>& ParamBuilder<T>::one_of(std::vector<std::string> choices)
  requires std::same_as<T, std::string>
{
  spec().type = ParamType::kEnum;
  spec().choices = std::move(choices);
  return *this;
}

}  // namespace exvis::pipeline
