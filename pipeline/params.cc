// Params: storage and the record of a node's misuse.
#include "pipeline/params.h"

namespace exvis::pipeline {

void Params::set(std::string name, ParamValue value) {
  for (auto& [existing, old_value] : values_) {
    if (existing == name) {
      old_value = std::move(value);
      return;
    }
  }
  values_.emplace_back(std::move(name), std::move(value));
}

const ParamValue* Params::find_entry(std::string_view name) const {
  for (const auto& [existing, value] : values_) {
    if (existing == name) return &value;
  }
  return nullptr;
}

bool Params::check_declared(std::string_view name, ParamType type) const {
  for (const auto& [declared, declared_type] : declared_) {
    if (declared != name) continue;
    // An enum is read as a std::string.
    const bool same = declared_type == type ||
                      (type == ParamType::kString && declared_type == ParamType::kEnum);
    if (!same && misuse_.ok()) {
      misuse_ = internal_error("reads parameter '" + std::string(name) + "' (" +
                               std::string(param_type_name(declared_type)) + ") as " +
                               std::string(param_type_name(type)));
    }
    return same;
  }
  if (misuse_.ok()) {
    misuse_ = internal_error("reads parameter '" + std::string(name) +
                             "', which its contract does not declare");
  }
  return false;
}

void Params::record_absent(std::string_view name) const {
  if (misuse_.ok()) {
    misuse_ = internal_error("reads optional parameter '" + std::string(name) +
                             "' with get() but it has no value; use find()");
  }
}

}  // namespace exvis::pipeline
