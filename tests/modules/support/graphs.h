// Helpers for node tests: a registry of every linked node, graphs written as YAML and run.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/file_util.h"
#include "base/status.h"
#include "pipeline/executor.h"
#include "pipeline/graph.h"
#include "pipeline/registry.h"

namespace exvis::testing {

// Every node class linked into the test program (exvis_modules).
inline pipeline::Registry linked_registry() {
  pipeline::Registry registry;
  const Status status = pipeline::add_linked_nodes(registry);
  EXPECT_TRUE(status.ok()) << status.message();
  return registry;
}

// Writes `yaml` to `file` (relative paths in it are then relative to file's folder) and
// validates it.
inline StatusOr<pipeline::Graph> load_yaml(const std::filesystem::path& file,
                                           const std::string& yaml,
                                           pipeline::Registry& registry,
                                           const std::vector<std::string>& overrides = {}) {
  const Status written = write_file_atomically(file, yaml);
  if (!written.ok()) return written;
  return pipeline::load_graph(file, registry, overrides);
}

// Validates and runs; the run's outputs or the first error.
inline StatusOr<pipeline::Outputs> run_yaml(const std::filesystem::path& file,
                                            const std::string& yaml,
                                            pipeline::Registry& registry,
                                            const std::vector<std::string>& overrides = {}) {
  StatusOr<pipeline::Graph> graph = load_yaml(file, yaml, registry, overrides);
  if (!graph.ok()) return graph.status();
  return pipeline::run_graph(*graph);
}

// The message of a run that must fail ("" and a test failure when it succeeds).
inline std::string run_error(const std::filesystem::path& file, const std::string& yaml,
                             pipeline::Registry& registry,
                             const std::vector<std::string>& overrides = {}) {
  StatusOr<pipeline::Outputs> outputs = run_yaml(file, yaml, registry, overrides);
  EXPECT_FALSE(outputs.ok()) << "the run succeeded";
  return outputs.ok() ? std::string() : outputs.status().message();
}

// The names of the entries of a folder, sorted (to see that nothing half-written is left).
inline std::vector<std::string> folder_entries(const std::filesystem::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace exvis::testing
