// exvis: command-line front end.
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/commands.h"

int main(int argc, char** argv) {
  CLI::App app{
      "exvis turns neutral visual speech (talking-face meshes or landmarks) into expressive visual "
      "speech, after Shaw & Theobald: PCA shape model, FastICA on DTW-aligned neutral/expressive "
      "pairs, energy signatures and a per-component transform.\n\n"
      "  exvis demo                                   the whole job on built-in data\n"
      "  exvis train corpus.yaml -e happy -o happy.bundle\n"
      "  exvis eval corpus.yaml                       leave-one-out table and JSON report\n"
      "  exvis inspect happy.bundle\n"
      "  exvis run configs/dub_happy.yaml             a pipeline of nodes (also: validate, nodes)\n"};
  app.set_version_flag("--version", "exvis " EXVIS_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;
  exvis::cli::add_demo_command(app, exit_code);
  exvis::cli::add_train_command(app, exit_code);
  exvis::cli::add_eval_command(app, exit_code);
  exvis::cli::add_inspect_command(app, exit_code);
  exvis::cli::add_run_command(app, exit_code);
  exvis::cli::add_validate_command(app, exit_code);
  exvis::cli::add_nodes_command(app, exit_code);
  CLI11_PARSE(app, argc, argv);
  return exit_code;
}
