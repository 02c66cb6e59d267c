// A plugin with the version entry point but without exvis_plugin_register.
#include "pipeline/plugin.h"

extern "C" int exvis_plugin_abi_version() { return exvis::pipeline::kAbiVersion; }
