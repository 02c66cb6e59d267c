// Executor: runs a validated graph once, node by node in topological order.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "base/status.h"
#include "pipeline/graph.h"
#include "pipeline/packet.h"

namespace exvis::pipeline {

// What the progress hook hears about: a node about to run, or done (ok or failed).
struct NodeEvent {
  enum class Kind { kStarted, kFinished };
  Kind kind = Kind::kStarted;
  std::string_view id;
  std::string_view type;
  int position = 0;      // 1-based place in the execution order
  int count = 0;         // nodes in the graph
  double seconds = 0.0;  // kFinished: wall-clock time of run()
  bool ok = true;        // kFinished: whether run() succeeded
};

using ProgressCallback = std::function<void(const NodeEvent&)>;

struct RunOptions {
  ProgressCallback progress;  // may be empty
  // Output values known before the run, keyed "node.port": a node whose outputs are all
  // present may return early (Context::has). Checked against the contracts before the run.
  std::map<std::string, Packet, std::less<>> preset;
};

// Every output of a run, keyed "node.port". Holding the Outputs keeps the values alive.
class Outputs {
 public:
  const Packet* find(std::string_view ref) const;
  // The value of output `ref`, or nullptr when absent or of another type.
  template <PortValue T>
  std::shared_ptr<const T> get(std::string_view ref) const {
    const Packet* packet = find(ref);
    return packet != nullptr ? packet->share<T>() : nullptr;
  }
  const std::map<std::string, Packet, std::less<>>& packets() const { return packets_; }
  std::size_t size() const { return packets_.size(); }

  void add(std::string ref, Packet packet) { packets_[std::move(ref)] = std::move(packet); }

 private:
  std::map<std::string, Packet, std::less<>> packets_;
};

// Runs every node of `graph` once, in graph.order(), passing packets from producers to
// consumers. Stops at the first node that fails, with the node's id and type in the message:
//   "g.yaml:9:5: node 'align' (align.dtw): query has 0 frames"
// A node also fails when it leaves an output unwritten or misuses its Context. Nodes that
// write files write them atomically; nothing is cleaned up after a failure.
StatusOr<Outputs> run_graph(Graph& graph, const RunOptions& options = {});

}  // namespace exvis::pipeline
