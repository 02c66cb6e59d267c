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
      "  exvis corpus make --out corpus/              the built-in corpus with its truth, on disk\n"
      "  exvis train corpus.yaml -e happy -o happy.bundle\n"
      "  exvis eval corpus.yaml                       leave-one-out table and JSON report\n"
      "  exvis inspect happy.bundle\n"
      "  exvis say \"Kids are talking by the door\" -e happy -o kids.glb   text to a happy face\n"
      "  exvis run configs/dub_happy.yaml             a pipeline of nodes (also: validate, nodes)\n"
      "  exvis batch lines.csv -c configs/batch_dub.yaml   a pipeline over a manifest, in parallel\n"};
  app.set_version_flag("--version", "exvis " EXVIS_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;
  exvis::cli::add_demo_command(app, exit_code);
  exvis::cli::add_say_command(app, exit_code);
  exvis::cli::add_batch_command(app, exit_code);
  exvis::cli::add_corpus_command(app, exit_code);
  exvis::cli::add_train_command(app, exit_code);
  exvis::cli::add_eval_command(app, exit_code);
  exvis::cli::add_inspect_command(app, exit_code);
  exvis::cli::add_report_command(app, exit_code);
  exvis::cli::add_abtest_command(app, exit_code);
  exvis::cli::add_run_command(app, exit_code);
  exvis::cli::add_validate_command(app, exit_code);
  exvis::cli::add_nodes_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; any other bad command line exits 2 (commands.h).
    return app.exit(e) == 0 ? 0 : 2;
  }
  return exit_code;
}
