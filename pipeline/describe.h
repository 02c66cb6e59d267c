// Text descriptions of node types, rendered from their contracts (`exvis nodes`).
#pragma once

#include <string>

#include "pipeline/registry.h"

namespace exvis::pipeline {

// One node type: its name, doc, input and output ports with types, and parameters with type,
// range, default and doc. Ends with a newline.
std::string describe_node(const NodeInfo& info);

// Every node in the registry, sorted by type name, separated by blank lines.
std::string describe_nodes(const Registry& registry);

}  // namespace exvis::pipeline
