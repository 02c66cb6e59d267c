// exvis run | validate | nodes: pipelines of nodes read from graph files.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "base/status.h"
#include "cli/commands.h"
#include "pipeline/describe.h"
#include "pipeline/executor.h"
#include "pipeline/graph.h"
#include "pipeline/plugin.h"
#include "pipeline/registry.h"

namespace exvis::cli {
namespace {

namespace fs = std::filesystem;

// What run and validate share: the graph file, its overrides and extra plugins.
struct GraphFlags {
  std::string file;
  std::vector<std::string> overrides;
  std::vector<std::string> plugins;
};

int fail(const Status& s) {
  std::cerr << "exvis: " << s.message() << "\n";
  return kExitFailure;
}

void add_graph_options(CLI::App* cmd, GraphFlags& flags, bool with_set) {
  cmd->add_option("pipeline", flags.file,
                  "graph file (YAML: nodes with their params and inputs; relative paths in it "
                  "are relative to its folder)")
      ->required();
  if (with_set) {
    cmd->add_option("--set,-s", flags.overrides,
                    "override one parameter, node.param=value (the value is YAML: 0.2, paper, "
                    "[a, b]; a relative path is relative to the working folder); repeatable")
        ->allow_extra_args(false)
        ->type_name("NODE.PARAM=VALUE");
  }
  cmd->add_option("--plugin,-p", flags.plugins,
                  "load node types from this plugin (shared library) too; repeatable")
      ->allow_extra_args(false)
      ->type_name("PATH");
}

std::string format_seconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, seconds < 10 ? "%.3f s" : "%.1f s", seconds);
  return text;
}

int run_pipeline(const GraphFlags& flags) {
  const auto start = std::chrono::steady_clock::now();
  StatusOr<pipeline::Registry> registry = make_registry(flags.plugins);
  if (!registry.ok()) return fail(registry.status());
  StatusOr<pipeline::Graph> graph = pipeline::load_graph(flags.file, *registry, flags.overrides);
  if (!graph.ok()) return fail(graph.status());

  // One line a node on stderr: its place, id and type when it starts, its time when it ends.
  pipeline::RunOptions options;
  options.progress = [](const pipeline::NodeEvent& event) {
    if (event.kind == pipeline::NodeEvent::Kind::kStarted) {
      std::cerr << "[" << event.position << "/" << event.count << "] " << event.id << " ("
                << event.type << ") ... " << std::flush;
      return;
    }
    std::cerr << (event.ok ? "" : "failed after ") << format_seconds(event.seconds) << "\n";
  };
  StatusOr<pipeline::Outputs> outputs = pipeline::run_graph(*graph, options);
  if (!outputs.ok()) return fail(outputs.status());

  // Sinks report the files they wrote on an output port named "file".
  for (const auto& [ref, packet] : outputs->packets()) {
    const fs::path* file = packet.get_if<fs::path>();
    if (file != nullptr && ref.ends_with(".file")) std::cout << "wrote " << file->string() << "\n";
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "done: " << graph->order().size() << " nodes in " << format_seconds(seconds)
            << "\n";
  return 0;
}

int validate_pipeline(const GraphFlags& flags) {
  StatusOr<pipeline::Registry> registry = make_registry(flags.plugins);
  if (!registry.ok()) return fail(registry.status());
  StatusOr<pipeline::Graph> graph = pipeline::load_graph(flags.file, *registry, flags.overrides);
  if (!graph.ok()) return fail(graph.status());
  std::cout << "ok: " << flags.file << ", " << graph->order().size()
            << " nodes in execution order:\n";
  std::size_t width = 0;
  for (int index : graph->order()) {
    width = std::max(width, graph->nodes()[static_cast<std::size_t>(index)].id.size());
  }
  int position = 0;
  for (int index : graph->order()) {
    const pipeline::GraphNode& node = graph->nodes()[static_cast<std::size_t>(index)];
    std::cout << "  " << ++position << ". " << node.id << std::string(width - node.id.size() + 2, ' ')
              << node.type << "\n";
  }
  return 0;
}

int list_nodes(const std::string& type, const std::vector<std::string>& plugins) {
  StatusOr<pipeline::Registry> registry = make_registry(plugins);
  if (!registry.ok()) return fail(registry.status());
  if (type.empty()) {
    std::cout << pipeline::describe_nodes(*registry);
    return 0;
  }
  StatusOr<const pipeline::NodeInfo*> info = registry->get(type);
  if (!info.ok()) return fail(info.status());
  std::cout << pipeline::describe_node(**info);
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("run", "validate a pipeline (graph file), then run it once");
  auto flags = std::make_shared<GraphFlags>();
  add_graph_options(cmd, *flags, /*with_set=*/true);
  cmd->footer(
      "The whole graph is checked before any node runs (every error at once, with file:line:col).\n"
      "Progress goes to stderr, one line a node with its time; the files that sinks wrote are\n"
      "listed on stdout. On failure: the message, naming the node, and exit code 1. Sinks write\n"
      "atomically, so a failed run leaves no half-written file.\n\n"
      "Examples:\n"
      "  exvis run configs/openface_to_glb.yaml\n"
      "  exvis run configs/dub_happy.yaml --set glb.path=out/take.glb --set happy.mode=paper\n");
  cmd->callback([flags, &exit_code] { exit_code = run_pipeline(*flags); });
}

void add_validate_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "validate", "check a pipeline without running it: print 'ok' and the execution order");
  auto flags = std::make_shared<GraphFlags>();
  add_graph_options(cmd, *flags, /*with_set=*/true);
  cmd->footer(
      "Checks node types, parameters (types, ranges, choices), inputs and their types, cycles,\n"
      "and each node's own configuration (e.g. transform.expression loads its bundle). Every\n"
      "error is printed at once, one a line, starting with where it is written; exit code 1.\n\n"
      "Example:\n"
      "  exvis validate configs/dub_happy.yaml --set happy.mode=level\n");
  cmd->callback([flags, &exit_code] { exit_code = validate_pipeline(*flags); });
}

void add_nodes_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "nodes", "list the node types a pipeline can use: ports, parameters and docs");
  auto type = std::make_shared<std::string>();
  auto plugins = std::make_shared<std::vector<std::string>>();
  cmd->add_option("type", *type, "show only this node type, e.g. align.dtw");
  cmd->add_option("--plugin,-p", *plugins, "also list the node types of this plugin; repeatable")
      ->allow_extra_args(false)
      ->type_name("PATH");
  cmd->footer(
      "Examples:\n"
      "  exvis nodes\n"
      "  exvis nodes transform.expression\n");
  cmd->callback([type, plugins, &exit_code] { exit_code = list_nodes(*type, *plugins); });
}

StatusOr<pipeline::Registry> make_registry(const std::vector<std::string>& plugins) {
  pipeline::Registry registry;
  if (Status s = pipeline::add_linked_nodes(registry); !s.ok()) return s;
  for (const std::string& plugin : plugins) {
    if (Status s = pipeline::load_plugin(plugin, registry); !s.ok()) return s;
  }
  return registry;
}

}  // namespace exvis::cli
