// An expression bundle as a port value ("expression_bundle"): transform.expression hands the
// bundle it loaded to nodes that show or check it (sink.viewer's figures), so a graph names the
// bundle folder once.
#pragma once

#include <string_view>

#include "models/bundle/bundle.h"
#include "pipeline/packet.h"

template <>
struct exvis::pipeline::PortType<exvis::bundle::Bundle> {
  static constexpr std::string_view kName = "expression_bundle";
};
