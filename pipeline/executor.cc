// Executor: one pass over the graph in topological order, packets shared from producer to consumer.
#include "pipeline/executor.h"

#include <chrono>
#include <exception>
#include <vector>

namespace exvis::pipeline {
namespace {

std::string node_label(const GraphNode& node) {
  return "node '" + node.id + "' (" + node.type + ")";
}

// Puts the caller's preset outputs into their slots, checking each against its contract.
Status apply_presets(const Graph& graph, const RunOptions& options,
                     std::vector<std::vector<Packet>>& values) {
  for (const auto& [ref, packet] : options.preset) {
    const std::string at = "preset '" + ref + "'";
    const std::size_t dot = ref.find('.');
    if (dot == std::string::npos) return invalid_input(at + ": expected 'node.port'");
    const int index = graph.find(ref.substr(0, dot));
    if (index < 0) {
      return invalid_input(at + ": unknown node '" + ref.substr(0, dot) + "'");
    }
    const GraphNode& node = graph.nodes()[static_cast<std::size_t>(index)];
    const int port = node.contract.find_output(ref.substr(dot + 1));
    if (port < 0) {
      return invalid_input(at + ": " + node_label(node) + " has no output '" +
                           ref.substr(dot + 1) + "'");
    }
    const PortSpec& spec = node.contract.outputs()[static_cast<std::size_t>(port)];
    if (packet.empty() || !packet.type().is(*spec.type.info)) {
      return invalid_input(at + ": " + (packet.empty() ? std::string("empty packet")
                                                       : std::string(packet.type_name())) +
                           " given, output '" + spec.name + "' is " + std::string(spec.type.name));
    }
    values[static_cast<std::size_t>(index)][static_cast<std::size_t>(port)] = packet;
  }
  return ok_status();
}

// Runs one node; the message says what went wrong, without the node's name.
Status run_node(GraphNode& node, Context& context) {
  if (node.node == nullptr) return internal_error("node was not built");
  Status status;
  try {
    status = node.node->run(context);
  } catch (const std::exception& e) {
    status = internal_error(std::string("run() threw: ") + e.what());
  }
  if (!status.ok()) return status;
  if (!context.misuse().ok()) return context.misuse();
  return ok_status();
}

}  // namespace

const Packet* Outputs::find(std::string_view ref) const {
  auto it = packets_.find(ref);
  return it == packets_.end() ? nullptr : &it->second;
}

StatusOr<Outputs> run_graph(Graph& graph, const RunOptions& options) {
  const std::size_t n = graph.nodes().size();
  // values[i][k]: output k of node i. Sized once, so pointers into it stay valid.
  std::vector<std::vector<Packet>> values(n);
  for (std::size_t i = 0; i < n; ++i) values[i].resize(graph.nodes()[i].contract.outputs().size());
  if (Status status = apply_presets(graph, options, values); !status.ok()) return status;

  const int count = static_cast<int>(graph.order().size());
  int position = 0;
  for (int index : graph.order()) {
    GraphNode& node = graph.node(index);
    ++position;
    std::vector<const Packet*> inputs;
    inputs.reserve(node.inputs.size());
    for (const GraphNode::Source& source : node.inputs) {
      inputs.push_back(source.node < 0 ? nullptr
                                       : &values[static_cast<std::size_t>(source.node)]
                                                [static_cast<std::size_t>(source.port)]);
    }
    std::vector<Packet>& outputs = values[static_cast<std::size_t>(index)];
    Context context(node.id, node.contract, std::move(inputs), outputs);
    if (options.progress) {
      options.progress(NodeEvent{NodeEvent::Kind::kStarted, node.id, node.type, position, count});
    }
    const auto start = std::chrono::steady_clock::now();
    Status status = run_node(node, context);
    for (std::size_t k = 0; status.ok() && k < outputs.size(); ++k) {
      if (outputs[k].empty()) {
        status = internal_error("finished without writing output '" +
                                node.contract.outputs()[k].name + "'");
      }
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options.progress) {
      options.progress(NodeEvent{NodeEvent::Kind::kFinished, node.id, node.type, position, count,
                                 seconds, status.ok()});
    }
    if (!status.ok()) return std::move(status).with_context(node.where + ": " + node_label(node));
  }

  Outputs result;
  for (std::size_t i = 0; i < n; ++i) {
    const GraphNode& node = graph.nodes()[i];
    for (std::size_t k = 0; k < values[i].size(); ++k) {
      result.add(node.id + "." + node.contract.outputs()[k].name, std::move(values[i][k]));
    }
  }
  return result;
}

}  // namespace exvis::pipeline
