// exvis: command-line front end.
#include <iostream>

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"exvis: neutral to expressive visual speech (Shaw & Theobald)"};
  app.set_version_flag("--version", "exvis 0.1.0");
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
