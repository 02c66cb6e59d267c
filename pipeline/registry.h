// Registry: maps node type names ("align.dtw") to {factory, contract, one-line doc}.
//
// There is no global registry. A program makes one, fills it explicitly and passes it on:
//   pipeline::Registry registry;
//   Status status = pipeline::add_linked_nodes(registry);   // node classes linked in
//   status = pipeline::load_plugin("plugins/libmy_nodes.so", registry);   // and from plugins
// Tests make their own with just the nodes they need.
//
// Node classes compiled into the program register with one line after the class:
//   EXVIS_REGISTER_NODE(DtwAlignNode, "align.dtw");
// which records a factory in the process-wide list of linked node classes before main();
// add_linked_nodes() copies that list into a registry. The list holds factories only, never
// model state. For this to survive static linking the object file holding the macro must be
// linked even though nothing calls into it: build node libraries with the CMake function
// exvis_add_node_library() (pipeline/CMakeLists.txt), which links them whole-archive.
// Plugins do not use the macro; they call Registry::add in exvis_plugin_register
// (pipeline/plugin.h).
#pragma once

#include <concepts>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "base/status.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"

namespace exvis::pipeline {

using NodeFactory = std::function<std::unique_ptr<Node>()>;

struct NodeInfo {
  std::string type;     // "align.dtw"
  Contract contract;    // ports and parameters; contract.doc() is the one-line doc
  NodeFactory factory;
  std::string origin;   // empty: linked into the program; else the plugin file it came from

  const std::string& doc() const { return contract.doc(); }
};

// What EXVIS_REGISTER_NODE and Registry::add<T> accept: a Node with a default constructor and
// a static `Contract contract()`.
template <typename T>
concept NodeClass = std::derived_from<T, Node> && std::default_initializable<T> && requires {
  { T::contract() } -> std::same_as<Contract>;
};

class Registry {
 public:
  Registry() = default;
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;
  Registry(Registry&&) = default;
  Registry& operator=(Registry&&) = default;

  // Errors: an invalid type name, a contract that fails Contract::check(), a name that is
  // already registered, or a port type name that another C++ type already uses.
  Status add(std::string type, Contract contract, NodeFactory factory, std::string origin = {});

  template <NodeClass T>
  Status add(std::string type, std::string origin = {}) {
    return add(std::move(type), T::contract(), [] { return std::unique_ptr<Node>(new T()); },
               std::move(origin));
  }

  const NodeInfo* find(std::string_view type) const;
  // Like find(), but an unknown name is an error that lists the known ones:
  // "unknown node type 'align.dwt' (known: align.dtw, sink.glb)".
  StatusOr<const NodeInfo*> get(std::string_view type) const;

  // Every node, sorted by type name.
  std::vector<const NodeInfo*> nodes() const;
  // "align.dtw, sink.glb", or "none" when empty.
  std::string known_types() const;
  std::size_t size() const { return nodes_.size(); }

 private:
  std::map<std::string, NodeInfo, std::less<>> nodes_;
  // Port type name -> the C++ type that claimed it first, and the node type that used it.
  struct PortTypeOwner {
    const std::type_info* info;
    std::string node_type;
  };
  std::map<std::string, PortTypeOwner, std::less<>> port_types_;
};

// One node class linked into this program; see EXVIS_REGISTER_NODE.
struct LinkedNode {
  const char* type;
  Contract (*contract)();
  std::unique_ptr<Node> (*make)();
  const char* file;  // source file of the registration, for duplicate-name messages
};

// Appends to the process-wide list of linked node classes. Returns true, so that it can
// initialise a namespace-scope constant before main().
bool link_node(const LinkedNode& node);

template <NodeClass T>
bool link_node(const char* type, const char* file) {
  return link_node(LinkedNode{type, &T::contract, [] { return std::unique_ptr<Node>(new T()); },
                              file});
}

// Adds every linked node class to `registry`, in link order; stops at the first error.
Status add_linked_nodes(Registry& registry);

}  // namespace exvis::pipeline

// Registers a node class compiled into the program under a type name. Use it once, at namespace
// scope in the node's .cc file, with the unqualified class name:
//   EXVIS_REGISTER_NODE(DtwAlignNode, "align.dtw");
#define EXVIS_REGISTER_NODE(NodeClass, type_name)                    \
  [[maybe_unused]] static const bool exvis_linked_node_##NodeClass = \
      ::exvis::pipeline::link_node<NodeClass>(type_name, __FILE__)
