// Text descriptions of node types for `exvis nodes`.
#include "pipeline/describe.h"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace exvis::pipeline {
namespace {

struct Row {
  std::string name;
  std::string type;
  std::string doc;
};

// "  title:" followed by aligned rows, or "  title: none".
void section(std::string& text, std::string_view title, const std::vector<Row>& rows) {
  text += "  " + std::string(title) + ":";
  if (rows.empty()) {
    text += " none\n";
    return;
  }
  text += "\n";
  std::size_t name_width = 0;
  std::size_t type_width = 0;
  for (const Row& row : rows) {
    name_width = std::max(name_width, row.name.size());
    type_width = std::max(type_width, row.type.size());
  }
  for (const Row& row : rows) {
    std::string line = "    " + row.name + std::string(name_width - row.name.size() + 2, ' ') +
                       row.type;
    if (!row.doc.empty()) line += std::string(type_width - row.type.size() + 2, ' ') + row.doc;
    text += line + "\n";
  }
}

}  // namespace

std::string describe_node(const NodeInfo& info) {
  const Contract& contract = info.contract;
  std::string text = info.type + ": " + contract.doc() + "\n";
  if (!info.origin.empty()) text += "  from plugin '" + info.origin + "'\n";
  std::vector<Row> rows;
  for (const PortSpec& port : contract.inputs()) {
    rows.push_back(Row{port.name, std::string(port.type.name) + (port.optional ? ", optional" : ""),
                       port.doc});
  }
  section(text, "inputs", rows);
  rows.clear();
  for (const PortSpec& port : contract.outputs()) {
    rows.push_back(Row{port.name, std::string(port.type.name), port.doc});
  }
  section(text, "outputs", rows);
  rows.clear();
  for (const ParamSpec& param : contract.params()) {
    rows.push_back(Row{param.name, param.summary(), param.doc});
  }
  section(text, "params", rows);
  return text;
}

std::string describe_nodes(const Registry& registry) {
  std::string text;
  for (const NodeInfo* info : registry.nodes()) {
    if (!text.empty()) text += "\n";
    text += describe_node(*info);
  }
  return text;
}

}  // namespace exvis::pipeline
