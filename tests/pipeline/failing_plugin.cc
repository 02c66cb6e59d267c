// A plugin whose registration fails after its first node: exvis must add none of them.
#include "base/status.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/plugin.h"
#include "pipeline/registry.h"

namespace {

class NothingNode final : public exvis::pipeline::Node {
 public:
  static exvis::pipeline::Contract contract() {
    return exvis::pipeline::Contract("does nothing");
  }
  exvis::Status run(exvis::pipeline::Context&) override { return exvis::ok_status(); }
};

}  // namespace

extern "C" int exvis_plugin_abi_version() { return exvis::pipeline::kAbiVersion; }

extern "C" void exvis_plugin_register(exvis::pipeline::Registry* registry,
                                      exvis::Status* status) {
  *status = registry->add<NothingNode>("half.first");
  if (status->ok()) *status = registry->add<NothingNode>("Half Second");
}
