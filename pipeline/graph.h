// Graph: the nodes of a graph file, configured and wired, validated as a whole before any runs.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "base/status.h"
#include "pipeline/contract.h"
#include "pipeline/graph_config.h"
#include "pipeline/node.h"
#include "pipeline/params.h"
#include "pipeline/registry.h"

namespace exvis::pipeline {

struct GraphNode {
  // Where an input gets its value: output `port` of node `node` (indices into Graph::nodes()
  // and that node's contract().outputs()); node < 0: an optional input left unconnected.
  struct Source {
    int node = -1;
    int port = -1;
  };

  std::string id;
  std::string type;
  std::string where;  // "g.yaml:7:5", where the node is written, for messages
  Contract contract;
  Params params;
  std::unique_ptr<Node> node;
  std::vector<Source> inputs;  // one per contract.inputs()
};

// Owns its configured nodes. Runs on one thread at a time (nodes keep their configuration as
// members); a parallel batch builds one graph per worker from the same registry.
class Graph {
 public:
  Graph() = default;
  Graph(std::vector<GraphNode> nodes, std::vector<int> order)
      : nodes_(std::move(nodes)), order_(std::move(order)) {}

  const std::vector<GraphNode>& nodes() const { return nodes_; }
  GraphNode& node(int index) { return nodes_[static_cast<std::size_t>(index)]; }
  // Node indices in execution order: a topological order of the data flow that follows the
  // file's order where the dependencies allow.
  const std::vector<int>& order() const { return order_; }
  std::vector<std::string> order_ids() const;
  // Index of the node with this id, or -1.
  int find(std::string_view id) const;

 private:
  std::vector<GraphNode> nodes_;
  std::vector<int> order_;
};

// Validates the whole graph against the registry's contracts and configures every node; nothing
// runs. Reports every error found, one a line, each starting with where it is: unknown node
// type (listing the known ones), duplicate id, unknown, mistyped, out-of-range or missing
// parameters, unknown input ports, unknown source nodes or output ports, type mismatches
// (naming both nodes, both ports and both types), missing required inputs, errors from
// Node::configure, and a cycle (naming its nodes in data-flow order).
StatusOr<Graph> build_graph(const GraphConfig& config, const Registry& registry);

// Loads the plugins a graph file lists into `registry`.
Status load_plugins(const GraphConfig& config, Registry& registry);

// The whole front half: read `file`, apply `overrides` (see apply_overrides), load the file's
// plugins into `registry`, build and validate the graph.
StatusOr<Graph> load_graph(const std::filesystem::path& file, Registry& registry,
                           const std::vector<std::string>& overrides = {});

}  // namespace exvis::pipeline
