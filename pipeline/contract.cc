// Contracts: names, expectations for messages, and the well-formedness check.
#include "pipeline/contract.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <set>
#include <system_error>

namespace exvis::pipeline {
namespace {

std::string format_number(double value) {
  char buffer[64];
  auto [end, error] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return error == std::errc() ? std::string(buffer, end) : std::string("?");
}

// " in (0, 1]", " > 0", " <= 1", or "".
std::string range_text(const ParamSpec& spec) {
  if (spec.min && spec.max) {
    return " in " + std::string(spec.min->open ? "(" : "[") + format_number(spec.min->value) +
           ", " + format_number(spec.max->value) + (spec.max->open ? ")" : "]");
  }
  if (spec.min) return (spec.min->open ? " > " : " >= ") + format_number(spec.min->value);
  if (spec.max) return (spec.max->open ? " < " : " <= ") + format_number(spec.max->value);
  return "";
}

std::string quoted_list(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) {
    if (!text.empty()) text += ", ";
    text += "'" + name + "'";
  }
  return text;
}

// Ports and parameters: lower-case identifiers, as they appear in graph files.
bool is_identifier(std::string_view name) {
  if (name.empty() || !(std::islower(static_cast<unsigned char>(name[0])) || name[0] == '_')) {
    return false;
  }
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::islower(static_cast<unsigned char>(c)) ||
           std::isdigit(static_cast<unsigned char>(c)) || c == '_';
  });
}

Status check_ports(const std::vector<PortSpec>& ports, std::string_view kind) {
  std::set<std::string_view> seen;
  for (const PortSpec& port : ports) {
    if (!is_identifier(port.name)) {
      return invalid_input(std::string(kind) + " port '" + port.name +
                           "' is not a lower-case identifier");
    }
    if (!seen.insert(port.name).second) {
      return invalid_input("duplicate " + std::string(kind) + " port '" + port.name + "'");
    }
  }
  return ok_status();
}

Status check_default(const ParamSpec& spec) {
  const ParamValue& value = *spec.default_value;
  const std::string context = "parameter '" + spec.name + "': default " +
                              format_param_value(value) + " is not " + spec.expectation();
  if (const int* i = std::get_if<int>(&value); i != nullptr && !spec.in_range(*i)) {
    return invalid_input(context);
  }
  if (const double* d = std::get_if<double>(&value); d != nullptr && !spec.in_range(*d)) {
    return invalid_input(context);
  }
  if (spec.type == ParamType::kEnum && !spec.allows(std::get<std::string>(value))) {
    return invalid_input(context);
  }
  return ok_status();
}

Status check_param(const ParamSpec& spec) {
  if (!is_identifier(spec.name)) {
    return invalid_input("parameter '" + spec.name + "' is not a lower-case identifier");
  }
  if (spec.required && spec.default_value) {
    return invalid_input("parameter '" + spec.name + "' is required but has a default");
  }
  if (spec.min && spec.max &&
      (spec.min->value > spec.max->value ||
       (spec.min->value == spec.max->value && (spec.min->open || spec.max->open)))) {
    return invalid_input("parameter '" + spec.name + "': empty range" + range_text(spec));
  }
  if (spec.type == ParamType::kEnum) {
    if (spec.choices.empty()) {
      return invalid_input("parameter '" + spec.name + "': enum without choices");
    }
    std::set<std::string_view> seen;
    for (const std::string& choice : spec.choices) {
      if (!seen.insert(choice).second) {
        return invalid_input("parameter '" + spec.name + "': duplicate choice '" + choice + "'");
      }
    }
  }
  if (spec.default_value) return check_default(spec);
  return ok_status();
}

}  // namespace

std::string_view param_type_name(ParamType type) {
  switch (type) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "int";
    case ParamType::kDouble: return "double";
    case ParamType::kString: return "string";
    case ParamType::kPath: return "path";
    case ParamType::kEnum: return "enum";
    case ParamType::kStringList: return "list of strings";
  }
  return "unknown";
}

std::string ParamSpec::expectation() const {
  switch (type) {
    case ParamType::kBool: return "true or false";
    case ParamType::kInt: return "an integer" + range_text(*this);
    case ParamType::kDouble: return "a number" + range_text(*this);
    case ParamType::kString: return "a string";
    case ParamType::kPath: return "a path";
    case ParamType::kEnum: return "one of " + quoted_list(choices);
    case ParamType::kStringList: return "a list of strings";
  }
  return "a value";
}

std::string ParamSpec::summary() const {
  std::string text;
  if (type == ParamType::kEnum) {
    text = "one of ";
    for (std::size_t i = 0; i < choices.size(); ++i) text += (i > 0 ? "|" : "") + choices[i];
  } else {
    text = std::string(param_type_name(type)) + range_text(*this);
  }
  if (required) {
    text += ", required";
  } else if (default_value) {
    text += ", default " + format_param_value(*default_value);
  } else {
    text += ", optional";
  }
  return text;
}

bool ParamSpec::in_range(double value) const {
  if (min && (min->open ? !(value > min->value) : !(value >= min->value))) return false;
  if (max && (max->open ? !(value < max->value) : !(value <= max->value))) return false;
  return true;
}

bool ParamSpec::allows(std::string_view choice) const {
  return std::find(choices.begin(), choices.end(), choice) != choices.end();
}

std::string format_param_value(const ParamValue& value) {
  struct Formatter {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(int i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_number(d); }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const std::filesystem::path& p) const { return p.string(); }
    std::string operator()(const std::vector<std::string>& list) const {
      std::string text = "[";
      for (std::size_t i = 0; i < list.size(); ++i) text += (i > 0 ? ", " : "") + list[i];
      return text + "]";
    }
  };
  return std::visit(Formatter{}, value);
}

int Contract::find_input(std::string_view name) const {
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    if (inputs_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int Contract::find_output(std::string_view name) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    if (outputs_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int Contract::find_param(std::string_view name) const {
  for (std::size_t i = 0; i < params_.size(); ++i) {
    if (params_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Status Contract::check() const {
  if (doc_.empty()) return invalid_input("contract has no doc line");
  if (Status status = check_ports(inputs_, "input"); !status.ok()) return status;
  if (Status status = check_ports(outputs_, "output"); !status.ok()) return status;
  std::set<std::string_view> seen;
  for (const ParamSpec& spec : params_) {
    if (!seen.insert(spec.name).second) {
      return invalid_input("duplicate parameter '" + spec.name + "'");
    }
    if (Status status = check_param(spec); !status.ok()) return status;
  }
  return ok_status();
}

}  // namespace exvis::pipeline
