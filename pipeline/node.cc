// Node defaults and the Context that binds a node's ports during one run.
#include "pipeline/node.h"

namespace exvis::pipeline {

Status Node::configure(const Params& /*params*/) { return ok_status(); }

Context::Context(std::string_view node_id, const Contract& contract,
                 std::vector<const Packet*> inputs, std::vector<Packet>& outputs)
    : node_id_(node_id),
      contract_(&contract),
      inputs_(std::move(inputs)),
      outputs_(&outputs),
      written_(outputs.size(), false) {}

const Packet* Context::input(std::string_view port, const std::type_info& type, bool optional) {
  const int index = contract_->find_input(port);
  if (index < 0) {
    record("reads input '" + std::string(port) + "', which its contract does not declare");
    return nullptr;
  }
  const PortSpec& spec = contract_->inputs()[static_cast<std::size_t>(index)];
  if (spec.optional != optional) {
    record("reads input '" + std::string(port) + "' as " +
           (optional ? "optional, but it is required" : "required, but it is optional"));
    return nullptr;
  }
  const Packet* packet = inputs_[static_cast<std::size_t>(index)];
  if (packet == nullptr || packet->empty()) {
    if (!optional) record("required input '" + std::string(port) + "' has no value");
    return nullptr;
  }
  if (!packet->type().is(type)) {
    record("reads input '" + std::string(port) + "' (" + std::string(packet->type_name()) +
           ") as another C++ type");
    return nullptr;
  }
  return packet;
}

void Context::store(std::string_view port, Packet packet) {
  const int index = contract_->find_output(port);
  if (index < 0) {
    record("writes output '" + std::string(port) + "', which its contract does not declare");
    return;
  }
  const auto i = static_cast<std::size_t>(index);
  if (written_[i]) {
    record("writes output '" + std::string(port) + "' twice");
    return;
  }
  if (packet.empty()) {
    record("writes an empty value to output '" + std::string(port) + "'");
    return;
  }
  const PortSpec& spec = contract_->outputs()[i];
  if (!packet.type().is(*spec.type.info)) {
    record("writes " + std::string(packet.type_name()) + " to output '" + std::string(port) +
           "', which is " + std::string(spec.type.name));
    return;
  }
  written_[i] = true;
  (*outputs_)[i] = std::move(packet);
}

bool Context::has_output(std::string_view port) const {
  const int index = contract_->find_output(port);
  return index >= 0 && !(*outputs_)[static_cast<std::size_t>(index)].empty();
}

void Context::record(std::string message) {
  if (misuse_.ok()) misuse_ = internal_error(std::move(message));
}

}  // namespace exvis::pipeline
