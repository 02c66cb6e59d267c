// exvis report: the objective evaluation of every expression of a corpus, as report.json, a
// Markdown summary table and an HTML page with the paper's figures.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

#include "base/file_util.h"
#include "cli/commands.h"
#include "models/report/report_corpus.h"
#include "models/report/report_json.h"
#include "web/report_page.h"

namespace exvis::cli {
namespace {

namespace fs = std::filesystem;

struct ReportFlags {
  std::string corpus;
  std::string out;
  std::string expression;
  std::vector<std::string> modes;
  std::string figure_mode = "level";
  int figure_pair = 0;
  int components = 0;
  double variance = 0.95;
  uint64_t seed = 1;
  bool figure_mode_given = false;
  std::vector<int> mouth_points;       // empty: 68-landmark data's 62, 66, else none
  std::vector<int> lip_corner_points;  // empty: 48, 54 likewise
};

int fail(const Status& s) {
  std::cerr << "exvis report: " << s.message() << "\n";
  return kExitFailure;
}

int run_report(const ReportFlags& flags) {
  StatusOr<report::ReportCorpus> corpus = report::load_report_corpus(
      flags.corpus, flags.expression.empty() ? std::nullopt : std::optional<std::string>(flags.expression),
      flags.seed);
  if (!corpus.ok()) return fail(corpus.status());
  report::ReportOptions options;
  options.evaluation.training.pca.components = flags.components;
  options.evaluation.training.pca.variance_fraction = flags.variance;
  options.evaluation.mouth_points = corpus->mouth_points;
  options.evaluation.lip_corner_points = corpus->lip_corner_points;
  if (!flags.mouth_points.empty()) options.evaluation.mouth_points = {{flags.mouth_points[0], flags.mouth_points[1]}};
  if (!flags.lip_corner_points.empty()) {
    options.evaluation.lip_corner_points = {{flags.lip_corner_points[0], flags.lip_corner_points[1]}};
  }
  options.frame_rate = corpus->frame_rate;
  options.figure_pair = flags.figure_pair;
  if (!flags.modes.empty()) {
    options.evaluation.modes.clear();
    for (const std::string& name : flags.modes) options.evaluation.modes.push_back(*expression::parse_transform_mode(name));
  }
  options.figure_mode = *expression::parse_transform_mode(flags.figure_mode);
  const std::vector<expression::TransformMode>& modes = options.evaluation.modes;
  if (!flags.figure_mode_given && std::find(modes.begin(), modes.end(), options.figure_mode) == modes.end()) {
    options.figure_mode = modes.front();  // the default 'level' is not evaluated: show the first mode
  }

  std::vector<report::ExpressionReport> reports;
  for (const std::string& e : corpus->expressions()) {
    std::cerr << "report: '" << e << "', leave-one-out over " << corpus->report_pairs(e).size() << " pairs\n";
    StatusOr<report::ExpressionReport> r = report::make_expression_report(corpus->report_pairs(e), e, options);
    if (!r.ok()) return fail(r.status().with_context(corpus->name + ": '" + e + "'"));
    reports.push_back(std::move(*r));
  }
  const nlohmann::json json = report::report_json(corpus->name, reports);
  std::error_code ec;
  fs::create_directories(flags.out, ec);
  if (ec) return fail(io_error("cannot create '" + flags.out + "': " + ec.message()));
  const fs::path dir(flags.out);
  if (Status s = write_file_atomically(dir / "report.json", json.dump(1) + "\n"); !s.ok()) return fail(s);
  const std::string& table = json["summary_table"].get_ref<const std::string&>();
  if (Status s = write_file_atomically(dir / "summary.md", table); !s.ok()) return fail(s);
  const std::string title = "exvis report: " + corpus->name;
  if (Status s = web::write_report_page(dir / "index.html", title, json); !s.ok()) return fail(s);
  std::cout << table << "\nwrote " << (dir / "report.json").string() << ", " << (dir / "summary.md").string()
            << ", " << (dir / "index.html").string() << "\n";
  return 0;
}

}  // namespace

void add_report_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "report", "objective evaluation report of a corpus: report.json, summary table, HTML figures");
  auto flags = std::make_shared<ReportFlags>();
  cmd->add_option("corpus", flags->corpus,
                  "corpus manifest (YAML), or 'builtin' / 'builtin:N' for the built-in corpus of N sentences")
      ->required();
  cmd->add_option("--output,-o", flags->out, "folder to write report.json, summary.md and index.html to")
      ->required();
  cmd->add_option("--expression,-e", flags->expression, "report only this expression");
  cmd->add_option("--mode", flags->modes, "transform modes to evaluate (default: all)")
      ->check(CLI::IsMember({"paper", "level", "offset", "level-dyn"}));
  cmd->add_option("--figure-mode", flags->figure_mode, "transform mode shown in figs. 2 and 3")
      ->check(CLI::IsMember({"paper", "level", "offset", "level-dyn"}))
      ->capture_default_str();
  cmd->add_option("--figure-pair", flags->figure_pair, "pair (index within its expression) shown in figs. 2 and 3")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--components,-k", flags->components, "shape-model components to keep (0 = by --variance)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--variance", flags->variance, "keep the fewest components explaining this fraction of the variance")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--seed", flags->seed, "seed of the built-in corpus")->capture_default_str();
  cmd->add_option("--mouth-points", flags->mouth_points,
                  "two points whose distance is the mouth opening, e.g. 62,66 (default for 68 landmarks)")
      ->expected(2)
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--lip-corner-points", flags->lip_corner_points,
                  "the two lip-corner points, e.g. 48,54 (default for 68 landmarks)")
      ->expected(2)
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  cmd->callback([=, &exit_code] {
    flags->figure_mode_given = cmd->count("--figure-mode") > 0;
    exit_code = run_report(*flags);
  });
}

}  // namespace exvis::cli
