// The exvis subcommands: each adds itself to the app and sets the exit code when it runs.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "base/status.h"
#include "pipeline/registry.h"

namespace exvis::cli {

// Exit codes: 0 done, 1 the work failed (message on stderr), 2 bad command line (CLI11).
inline constexpr int kExitFailure = 1;

void add_train_command(CLI::App& app, int& exit_code);
void add_eval_command(CLI::App& app, int& exit_code);
void add_inspect_command(CLI::App& app, int& exit_code);
void add_demo_command(CLI::App& app, int& exit_code);
void add_say_command(CLI::App& app, int& exit_code);
void add_batch_command(CLI::App& app, int& exit_code);
void add_report_command(CLI::App& app, int& exit_code);  // cli/report_command.cc
void add_abtest_command(CLI::App& app, int& exit_code);  // cli/abtest_command.cc
void add_corpus_command(CLI::App& app, int& exit_code);
// cli/pipeline_commands.cc: pipelines of nodes from graph files.
void add_run_command(CLI::App& app, int& exit_code);
void add_validate_command(CLI::App& app, int& exit_code);
void add_nodes_command(CLI::App& app, int& exit_code);

// Every node linked into exvis, then the nodes of the plugins named on the command line (a
// graph file's own plugins are loaded with the graph). cli/pipeline_commands.cc.
StatusOr<pipeline::Registry> make_registry(const std::vector<std::string>& plugins);

}  // namespace exvis::cli
