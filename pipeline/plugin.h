// Plugins: shared libraries that add node types at run time, loaded with dlopen.
//
// A plugin is a shared library (CMake: add_library(my_nodes MODULE ...), linked against
// exvis_pipeline) that exports two C entry points:
//
//   extern "C" int exvis_plugin_abi_version() { return exvis::pipeline::kAbiVersion; }
//   extern "C" void exvis_plugin_register(exvis::pipeline::Registry* registry,
//                                         exvis::Status* status) {
//     *status = registry->add<MyNode>("my.node");
//   }
//
// The first lets exvis refuse a plugin built against another exvis before it touches any of
// its C++ types; the second adds the plugin's nodes. Plugins call Registry::add rather than
// EXVIS_REGISTER_NODE. A loaded plugin stays loaded for the life of the process: its code backs
// the factories and every node it creates. See pipeline/examples/example_plugin.cc.
#pragma once

#include <filesystem>

#include "base/status.h"
#include "pipeline/registry.h"

namespace exvis::pipeline {

// Bumped whenever a change to the pipeline headers breaks compiled plugins (class layouts,
// virtual functions, the entry points).
inline constexpr int kAbiVersion = 1;

inline constexpr const char* kPluginAbiSymbol = "exvis_plugin_abi_version";
inline constexpr const char* kPluginRegisterSymbol = "exvis_plugin_register";

using PluginAbiVersionFn = int (*)();
using PluginRegisterFn = void (*)(Registry* registry, Status* status);

// Loads the plugin at `path` and adds its nodes to `registry` (their origin = `path`).
// Errors name the file: missing file, dlopen failure, missing entry point, another ABI
// version ("built for exvis plugin ABI 2, this exvis has ABI 1"), or a failed registration.
Status load_plugin(const std::filesystem::path& path, Registry& registry);

}  // namespace exvis::pipeline
