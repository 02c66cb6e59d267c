// Plugins: dlopen, the ABI handshake and registration of the plugin's nodes.
#include "pipeline/plugin.h"

#include <dlfcn.h>

#include <string>
#include <system_error>

namespace exvis::pipeline {
namespace {

std::string dl_error() {
  const char* message = dlerror();
  return message != nullptr ? message : "unknown error";
}

}  // namespace

Status load_plugin(const std::filesystem::path& path, Registry& registry) {
  const std::string at = "plugin '" + path.string() + "'";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return not_found(at + ": no such file");
  if (std::filesystem::is_directory(path, ec)) {
    return invalid_input(at + ": is a folder, expected a shared library");
  }
  // A bare file name would make dlopen search the library path; a plugin is this very file.
  const std::filesystem::path file =
      path.has_parent_path() ? path : std::filesystem::path(".") / path;
  // RTLD_LOCAL: one plugin's symbols never satisfy another's.
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) return invalid_input(at + ": cannot load: " + dl_error());

  auto abi_version = reinterpret_cast<PluginAbiVersionFn>(dlsym(handle, kPluginAbiSymbol));
  if (abi_version == nullptr) {
    dlclose(handle);
    return invalid_input(at + ": no entry point '" + kPluginAbiSymbol +
                         "'; is it an exvis plugin?");
  }
  // Asked before anything else: a plugin of another ABI must not see our C++ types.
  const int version = abi_version();
  if (version != kAbiVersion) {
    dlclose(handle);
    return unsupported(at + " was built for exvis plugin ABI " + std::to_string(version) +
                       ", this exvis has ABI " + std::to_string(kAbiVersion) +
                       "; rebuild the plugin against this exvis");
  }
  auto register_nodes =
      reinterpret_cast<PluginRegisterFn>(dlsym(handle, kPluginRegisterSymbol));
  if (register_nodes == nullptr) {
    dlclose(handle);
    return invalid_input(at + ": no entry point '" + kPluginRegisterSymbol + "'");
  }

  // Register into a scratch registry first, so that a plugin that fails half-way, or clashes
  // with a known name, adds nothing.
  Registry staged;
  // The staged factories run the plugin's code, down to their destructors: drop them before
  // the library goes.
  auto refuse = [&](Status status) {
    staged = Registry();
    dlclose(handle);
    return status;
  };
  Status status;
  register_nodes(&staged, &status);
  if (!status.ok()) return refuse(std::move(status).with_context(at));
  for (const NodeInfo* info : staged.nodes()) {
    if (const NodeInfo* existing = registry.find(info->type)) {
      return refuse(invalid_input(
          at + ": node type '" + info->type + "' is already registered (" +
          (existing->origin.empty() ? "linked into the program"
                                    : "from plugin '" + existing->origin + "'") +
          ")"));
    }
  }
  for (const NodeInfo* info : staged.nodes()) {
    status = registry.add(info->type, info->contract, info->factory, path.string());
    if (!status.ok()) return std::move(status).with_context(at);
  }
  // The handle stays open for the life of the process: the factories and every node made by
  // them run the plugin's code.
  return ok_status();
}

}  // namespace exvis::pipeline
