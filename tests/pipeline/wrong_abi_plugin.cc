// A plugin built for another exvis plugin ABI: exvis must refuse it before registering anything.
#include "base/status.h"
#include "pipeline/plugin.h"
#include "pipeline/registry.h"

extern "C" int exvis_plugin_abi_version() { return exvis::pipeline::kAbiVersion + 1; }

// Never called: the version check comes first.
extern "C" void exvis_plugin_register(exvis::pipeline::Registry* /*registry*/,
                                      exvis::Status* status) {
  *status = exvis::internal_error("a plugin of another ABI was asked to register");
}
