// Registry: adding, finding and listing node types; the list of node classes linked in.
#include "pipeline/registry.h"

#include <cctype>
#include <filesystem>

namespace exvis::pipeline {
namespace {

// "align.dtw": dot-separated parts of lower-case letters, digits and '_'.
bool is_type_name(std::string_view name) {
  if (name.empty() || name.front() == '.' || name.back() == '.') return false;
  char previous = '.';
  for (char c : name) {
    const bool part_char = std::islower(static_cast<unsigned char>(c)) ||
                           std::isdigit(static_cast<unsigned char>(c)) || c == '_';
    if (!part_char && c != '.') return false;
    if (c == '.' && previous == '.') return false;
    previous = c;
  }
  return true;
}

std::string origin_text(const std::string& origin) {
  return origin.empty() ? "linked into the program" : "from plugin '" + origin + "'";
}

// The factories of the node classes linked into this program. Filled by EXVIS_REGISTER_NODE
// during static initialisation; a function-local static so that its construction comes before
// the first registration whatever the order of the object files.
std::vector<LinkedNode>& linked_nodes() {
  static std::vector<LinkedNode> nodes;
  return nodes;
}

}  // namespace

Status Registry::add(std::string type, Contract contract, NodeFactory factory,
                     std::string origin) {
  if (!is_type_name(type)) {
    return invalid_input("invalid node type name '" + type +
                         "' (dot-separated lower-case letters, digits and '_', e.g. align.dtw)");
  }
  if (const NodeInfo* existing = find(type)) {
    return invalid_input("node type '" + type + "' is already registered (" +
                         origin_text(existing->origin) + ")");
  }
  if (!factory) return invalid_input("node type '" + type + "' has no factory");
  if (Status status = contract.check(); !status.ok()) {
    return std::move(status).with_context("node type '" + type + "'");
  }
  // One C++ type per port type name, so that equal names on two ports mean equal types.
  for (const auto* ports : {&contract.inputs(), &contract.outputs()}) {
    for (const PortSpec& port : *ports) {
      auto it = port_types_.find(port.type.name);
      if (it != port_types_.end() && !(*it->second.info == *port.type.info)) {
        return invalid_input("node type '" + type + "': port '" + port.name + "' has type '" +
                             std::string(port.type.name) +
                             "', a name that node type '" + it->second.node_type +
                             "' uses for a different C++ type");
      }
    }
  }
  for (const auto* ports : {&contract.inputs(), &contract.outputs()}) {
    for (const PortSpec& port : *ports) {
      port_types_.try_emplace(std::string(port.type.name), PortTypeOwner{port.type.info, type});
    }
  }
  NodeInfo info{type, std::move(contract), std::move(factory), std::move(origin)};
  nodes_.emplace(std::move(type), std::move(info));
  return ok_status();
}

const NodeInfo* Registry::find(std::string_view type) const {
  auto it = nodes_.find(type);
  return it == nodes_.end() ? nullptr : &it->second;
}

StatusOr<const NodeInfo*> Registry::get(std::string_view type) const {
  if (const NodeInfo* info = find(type)) return info;
  return not_found("unknown node type '" + std::string(type) + "' (known: " + known_types() +
                   ")");
}

std::vector<const NodeInfo*> Registry::nodes() const {
  std::vector<const NodeInfo*> result;
  result.reserve(nodes_.size());
  for (const auto& [name, info] : nodes_) result.push_back(&info);
  return result;
}

std::string Registry::known_types() const {
  std::string text;
  for (const auto& [name, info] : nodes_) {
    if (!text.empty()) text += ", ";
    text += name;
  }
  return text.empty() ? "none" : text;
}

bool link_node(const LinkedNode& node) {
  linked_nodes().push_back(node);
  return true;
}

Status add_linked_nodes(Registry& registry) {
  for (const LinkedNode& node : linked_nodes()) {
    Status status = registry.add(node.type, node.contract(), node.make);
    if (!status.ok()) {
      return std::move(status).with_context(std::filesystem::path(node.file).filename().string());
    }
  }
  return ok_status();
}

}  // namespace exvis::pipeline
