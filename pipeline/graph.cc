// Graph validation and construction: contracts against the graph file, Boost.Graph for order.
#include "pipeline/graph.h"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/depth_first_search.hpp>
#include <boost/graph/topological_sort.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <exception>
#include <iterator>
#include <system_error>

#include "pipeline/error_list.h"
#include "pipeline/plugin.h"

namespace exvis::pipeline {
namespace {

// Edges point from a consumer to the producer it depends on, so that a depth-first search
// started at the first node of the file finishes producers first: topological_sort then
// emits an execution order that follows the file wherever the data flow allows.
using DependencyGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;
using Vertex = DependencyGraph::vertex_descriptor;
using Edge = DependencyGraph::edge_descriptor;

// "'-3'" for text, but numbers as written ("-3"), so that range errors read naturally.
std::string echo(const ConfigValue& value) {
  switch (value.kind) {
    case ConfigValue::Kind::kScalar: {
      double number = 0.0;
      const char* begin = value.text.data();
      const char* end = begin + value.text.size();
      auto [ptr, error] = std::from_chars(begin, end, number);
      if (error == std::errc() && ptr == end && !value.text.empty()) return value.text;
      return "'" + value.text + "'";
    }
    case ConfigValue::Kind::kList: return "a list";
    case ConfigValue::Kind::kMap: return "a map";
    case ConfigValue::Kind::kNull: return "nothing";
  }
  return "nothing";
}

// YAML 1.2 core schema booleans; yaml-cpp's yes/no/on/off (YAML 1.1) are refused on purpose.
bool parse_bool(std::string_view text, bool& value) {
  if (text == "true" || text == "True" || text == "TRUE") {
    value = true;
    return true;
  }
  if (text == "false" || text == "False" || text == "FALSE") {
    value = false;
    return true;
  }
  return false;
}

template <typename T>
bool parse_number(std::string_view text, T& value) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  auto [ptr, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && ptr == text.data() + text.size();
}

StatusOr<ParamValue> convert(const ParamSpec& spec, const ConfigValue& value) {
  const Status type_error =
      invalid_input(value.where + ": expected " + spec.expectation() + ", got " + echo(value));
  const bool scalar = value.kind == ConfigValue::Kind::kScalar;
  switch (spec.type) {
    case ParamType::kBool: {
      bool b = false;
      if (!scalar || !parse_bool(value.text, b)) return type_error;
      return ParamValue(b);
    }
    case ParamType::kInt: {
      int i = 0;
      if (!scalar || !parse_number(value.text, i) || !spec.in_range(i)) return type_error;
      return ParamValue(i);
    }
    case ParamType::kDouble: {
      double d = 0.0;
      if (!scalar || !parse_number(value.text, d) || !std::isfinite(d) || !spec.in_range(d)) {
        return type_error;
      }
      return ParamValue(d);
    }
    case ParamType::kString:
      if (!scalar) return type_error;
      return ParamValue(value.text);
    case ParamType::kPath: {
      if (!scalar || value.text.empty()) return type_error;
      std::filesystem::path path = value.text;
      if (path.is_relative() && !value.base_dir.empty()) path = value.base_dir / path;
      return ParamValue(std::move(path));
    }
    case ParamType::kEnum:
      if (!scalar || !spec.allows(value.text)) return type_error;
      return ParamValue(value.text);
    case ParamType::kStringList: {
      if (value.kind != ConfigValue::Kind::kList) return type_error;
      std::vector<std::string> list;
      for (const ConfigValue& item : value.items) {
        if (item.kind != ConfigValue::Kind::kScalar) {
          return invalid_input(item.where + ": expected a string, got " + echo(item));
        }
        list.push_back(item.text);
      }
      return ParamValue(std::move(list));
    }
  }
  return internal_error(value.where + ": unhandled parameter type");
}

std::string port_names(const std::vector<PortSpec>& ports) {
  std::string text;
  for (const PortSpec& port : ports) text += (text.empty() ? "" : ", ") + port.name;
  return text;
}

std::string node_label(const GraphNode& node) {
  return "node '" + node.id + "' (" + node.type + ")";
}

// Builds the node's Params from the file (and overrides) and the contract's defaults.
bool collect_params(const NodeConfig& config, const NodeInfo& info, Params& params,
                    ErrorList& errors) {
  const Contract& contract = info.contract;
  for (const ParamSpec& spec : contract.params()) params.declare(spec.name, spec.type);
  bool ok = true;
  std::vector<std::string_view> given;  // given but invalid counts: "missing" would mislead
  for (const ConfigParam& param : config.params) {
    given.push_back(param.name);
    const int index = contract.find_param(param.name);
    if (index < 0) {
      std::string known;
      for (const ParamSpec& spec : contract.params()) {
        known += (known.empty() ? "" : ", ") + spec.name;
      }
      errors.add(param.where + ": unknown parameter '" + param.name + "' of " + info.type +
                 (known.empty() ? " (it has no parameters)" : " (parameters: " + known + ")"));
      ok = false;
      continue;
    }
    StatusOr<ParamValue> value =
        convert(contract.params()[static_cast<std::size_t>(index)], param.value);
    if (!value.ok()) {
      errors.add(value.status().message());
      ok = false;
      continue;
    }
    params.set(param.name, std::move(*value));
  }
  for (const ParamSpec& spec : contract.params()) {
    if (std::find(given.begin(), given.end(), spec.name) != given.end()) continue;
    if (spec.default_value) {
      params.set(spec.name, *spec.default_value);
    } else if (spec.required) {
      errors.add(config.params_where + ": missing required parameter '" + spec.name + "' of " +
                 info.type + " (" + spec.expectation() + ")");
      ok = false;
    }
  }
  return ok;
}

// Records the DFS stack and, at the first back edge, the vertices on the cycle it closes.
class CycleFinder : public boost::default_dfs_visitor {
 public:
  CycleFinder(std::vector<Vertex>& stack, std::vector<Vertex>& cycle)
      : stack_(&stack), cycle_(&cycle) {}
  void discover_vertex(Vertex u, const DependencyGraph&) { stack_->push_back(u); }
  void finish_vertex(Vertex, const DependencyGraph&) { stack_->pop_back(); }
  void back_edge(Edge e, const DependencyGraph& g) {
    if (!cycle_->empty()) return;
    auto start = std::find(stack_->begin(), stack_->end(), boost::target(e, g));
    cycle_->assign(start, stack_->end());
  }

 private:
  std::vector<Vertex>* stack_;  // copies of the visitor share these
  std::vector<Vertex>* cycle_;
};

// Dependency cycle -> data-flow cycle starting at its earliest node in the file, with the
// input that closes it: "g.yaml:4:20: nodes[0].inputs.x: cycle: a -> b -> c -> a".
std::string describe_cycle(std::vector<Vertex> cycle, const GraphConfig& config) {
  // On the stack each node consumes the next (and the last consumes the first); data flows
  // the other way.
  std::reverse(cycle.begin(), cycle.end());
  std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
  std::string names;
  for (Vertex v : cycle) names += config.nodes[v].id + " -> ";
  names += config.nodes[cycle.front()].id;
  const NodeConfig& first = config.nodes[cycle.front()];
  const std::string& last_id = config.nodes[cycle.back()].id;
  std::string where = first.inputs_where;
  for (const ConfigInput& input : first.inputs) {
    if (input.source.substr(0, input.source.find('.')) == last_id) {
      where = input.source_where;
      break;
    }
  }
  return where + ": cycle: " + names;
}

}  // namespace

std::vector<std::string> Graph::order_ids() const {
  std::vector<std::string> ids;
  ids.reserve(order_.size());
  for (int index : order_) ids.push_back(nodes_[static_cast<std::size_t>(index)].id);
  return ids;
}

int Graph::find(std::string_view id) const {
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

StatusOr<Graph> build_graph(const GraphConfig& config, const Registry& registry) {
  ErrorList errors;
  const std::size_t n = config.nodes.size();
  std::vector<GraphNode> nodes(n);
  std::vector<bool> known(n, false);

  // Pass 1, each node alone: its type, its parameters, configure().
  for (std::size_t i = 0; i < n; ++i) {
    const NodeConfig& node_config = config.nodes[i];
    GraphNode& node = nodes[i];
    node.id = node_config.id;
    node.type = node_config.type;
    node.where = node_config.location;
    const NodeInfo* info = registry.find(node_config.type);
    if (info == nullptr) {
      errors.add(node_config.type_where + ": " + registry.get(node_config.type).status().message());
      continue;
    }
    known[i] = true;
    node.contract = info->contract;
    if (!collect_params(node_config, *info, node.params, errors)) continue;
    // Nodes report errors as Status; an exception escaping one stops here all the same.
    try {
      node.node = info->factory();
      if (node.node == nullptr) {
        errors.add(node.where + ": " + node_label(node) + ": the factory made no node");
        continue;
      }
      Status status = node.node->configure(node.params);
      if (!status.ok()) errors.add(node.where + ": " + node_label(node) + ": " + status.message());
    } catch (const std::exception& e) {
      errors.add(node.where + ": " + node_label(node) + ": " + e.what());
    }
    if (!node.params.misuse().ok()) {
      errors.add(node.where + ": " + node_label(node) + ": " + node.params.misuse().message());
    }
  }

  // Pass 2, the edges: every input against both contracts.
  std::string all_ids;
  for (const NodeConfig& node : config.nodes) all_ids += (all_ids.empty() ? "" : ", ") + node.id;
  DependencyGraph dependencies(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!known[i]) continue;
    const NodeConfig& node_config = config.nodes[i];
    GraphNode& node = nodes[i];
    node.inputs.assign(node.contract.inputs().size(), GraphNode::Source{});
    // Inputs with a reference, good or bad: only the others can be "missing".
    std::vector<bool> referenced(node.inputs.size(), false);
    for (const ConfigInput& input : node_config.inputs) {
      const int port = node.contract.find_input(input.port);
      if (port >= 0) referenced[static_cast<std::size_t>(port)] = true;
      if (port < 0) {
        const std::string known_ports = port_names(node.contract.inputs());
        errors.add(input.where + ": " + node.type + " has no input '" + input.port + "' " +
                   (known_ports.empty() ? "(it has no inputs)" : "(inputs: " + known_ports + ")"));
        continue;
      }
      const std::size_t dot = input.source.find('.');
      const std::string source_id = input.source.substr(0, dot);
      const std::string source_port = input.source.substr(dot + 1);
      auto source_it = std::find_if(config.nodes.begin(), config.nodes.end(),
                                    [&](const NodeConfig& c) { return c.id == source_id; });
      if (source_it == config.nodes.end()) {
        errors.add(input.source_where + ": unknown node '" + source_id + "' (nodes: " + all_ids +
                   ")");
        continue;
      }
      const auto source = static_cast<std::size_t>(source_it - config.nodes.begin());
      if (!known[source]) continue;  // its unknown type is already reported
      const GraphNode& producer = nodes[source];
      const int output = producer.contract.find_output(source_port);
      if (output < 0) {
        const std::string known_ports = port_names(producer.contract.outputs());
        errors.add(input.source_where + ": " + node_label(producer) + " has no output '" +
                   source_port + "' " +
                   (known_ports.empty() ? "(it has no outputs)"
                                        : "(outputs: " + known_ports + ")"));
        continue;
      }
      const PortSpec& in = node.contract.inputs()[static_cast<std::size_t>(port)];
      const PortSpec& out = producer.contract.outputs()[static_cast<std::size_t>(output)];
      if (in.type.name != out.type.name) {
        errors.add(input.source_where + ": type mismatch: '" + producer.id + "." + out.name +
                   "' (" + producer.type + ") is " + std::string(out.type.name) + ", '" +
                   node.id + "." + in.name + "' (" + node.type + ") expects " +
                   std::string(in.type.name));
        continue;
      }
      node.inputs[static_cast<std::size_t>(port)] =
          GraphNode::Source{static_cast<int>(source), output};
      boost::add_edge(i, source, dependencies);
    }
    for (std::size_t port = 0; port < node.inputs.size(); ++port) {
      const PortSpec& spec = node.contract.inputs()[port];
      if (!spec.optional && !referenced[port]) {
        errors.add(node_config.inputs_where + ": missing required input '" + spec.name + "' of " +
                   node.type + " (" + std::string(spec.type.name) + ")");
      }
    }
  }
  if (!errors.empty()) return errors.status();

  // Pass 3, the whole: no cycles, then the execution order.
  std::vector<Vertex> stack;
  std::vector<Vertex> cycle;
  boost::depth_first_search(dependencies, boost::visitor(CycleFinder(stack, cycle)));
  if (!cycle.empty()) return invalid_input(describe_cycle(cycle, config));
  std::vector<Vertex> finished;
  try {
    boost::topological_sort(dependencies, std::back_inserter(finished));
  } catch (const std::exception& e) {  // boost::not_a_dag; the search above rules it out
    return internal_error(config.file.string() + ": graph order: " + e.what());
  }
  // Finish order of the dependency graph = producers before consumers.
  std::vector<int> order(finished.begin(), finished.end());
  return Graph(std::move(nodes), std::move(order));
}

Status load_plugins(const GraphConfig& config, Registry& registry) {
  for (const PluginConfig& plugin : config.plugins) {
    if (Status status = load_plugin(plugin.path, registry); !status.ok()) {
      return std::move(status).with_context(plugin.where);
    }
  }
  return ok_status();
}

StatusOr<Graph> load_graph(const std::filesystem::path& file, Registry& registry,
                           const std::vector<std::string>& overrides) {
  StatusOr<GraphConfig> config = load_graph_config(file);
  if (!config.ok()) return config.status();
  if (Status status = apply_overrides(*config, overrides); !status.ok()) return status;
  if (Status status = load_plugins(*config, registry); !status.ok()) return status;
  return build_graph(*config, registry);
}

}  // namespace exvis::pipeline
