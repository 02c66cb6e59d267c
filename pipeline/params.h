// Params: a node's validated parameter values, handed to Node::configure().
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "base/status.h"
#include "pipeline/contract.h"

namespace exvis::pipeline {

// Every value here has already been checked against the node's contract (type, range, choices)
// and defaults are filled in, so configure() reads plain values:
//   band_ = params.get(kBand);
//   if (auto names = params.find(kNames)) names_ = *names;
// Reading a parameter the contract does not declare, or with another C++ type, is a bug in the
// node; it returns a default-constructed value and is recorded in misuse(), which graph
// validation reports as an internal error after configure().
class Params {
 public:
  Params() = default;

  // A required parameter or one with a default.
  template <ParamValueType T>
  T get(const Param<T>& param) const {
    if (const T* value = lookup<T>(param.name, /*must_exist=*/true)) return *value;
    return T{};
  }
  // An optional parameter without default: nullopt when the graph does not set it.
  template <ParamValueType T>
  std::optional<T> find(const Param<T>& param) const {
    if (const T* value = lookup<T>(param.name, /*must_exist=*/false)) return *value;
    return std::nullopt;
  }

  // Whether `name` has a value (given in the graph, by an override, or by default).
  bool has(std::string_view name) const { return find_entry(name) != nullptr; }
  const Status& misuse() const { return misuse_; }

  // Used by graph validation. `declared` lists the names the contract declares.
  void set(std::string name, ParamValue value);
  void declare(std::string name, ParamType type) { declared_.emplace_back(std::move(name), type); }
  const std::vector<std::pair<std::string, ParamValue>>& values() const { return values_; }

 private:
  template <ParamValueType T>
  const T* lookup(std::string_view name, bool must_exist) const {
    if (!check_declared(name, param_type_of<T>())) return nullptr;
    const ParamValue* value = find_entry(name);
    if (value == nullptr) {
      if (must_exist) record_absent(name);
      return nullptr;
    }
    return std::get_if<T>(value);
  }
  const ParamValue* find_entry(std::string_view name) const;
  bool check_declared(std::string_view name, ParamType type) const;
  void record_absent(std::string_view name) const;

  std::vector<std::pair<std::string, ParamValue>> values_;
  std::vector<std::pair<std::string, ParamType>> declared_;
  mutable Status misuse_;  // first misuse by the node; see the class comment
};

}  // namespace exvis::pipeline
