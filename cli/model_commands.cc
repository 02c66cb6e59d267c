// exvis train | eval | inspect: expression bundles from corpus manifests.
#include <sys/stat.h>

#include <cstdlib>
#include <ctime>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "base/file_util.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "formats/corpus.h"
#include "formats/openface_csv.h"
#include "models/bundle/bundle.h"
#include "models/expression/evaluation.h"
#include "models/report/report_json.h"

namespace exvis::cli {
namespace {

namespace fs = std::filesystem;

// Options shared by train and eval: how a model is trained.
struct TrainingFlags {
  int components = 0;
  double variance = 0.95;
  double band = 0.0;
  std::string contrast = "logcosh";
  std::string algorithm = "parallel";
  uint64_t seed = 0;
  std::string origin = "zero";
};

void add_training_flags(CLI::App* cmd, TrainingFlags& f) {
  cmd->add_option("--components,-k", f.components,
                  "shape-model components to keep (0 = by --variance)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--variance", f.variance,
                  "keep the fewest components explaining this fraction of the variance")
      ->check(CLI::Range(0.0, 1.0).description("in (0, 1]"))
      ->capture_default_str();
  cmd->add_option("--band", f.band,
                  "DTW Sakoe-Chiba band, fraction of the longer take (0 = no band)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--contrast", f.contrast, "FastICA contrast")
      ->check(CLI::IsMember({"logcosh", "exp", "cube"}))
      ->capture_default_str();
  cmd->add_option("--algorithm", f.algorithm, "FastICA algorithm")
      ->check(CLI::IsMember({"parallel", "deflation"}))
      ->capture_default_str();
  cmd->add_option("--seed", f.seed, "FastICA seed (same inputs + seed = same model)")
      ->capture_default_str();
  cmd->add_option("--ica-origin", f.origin,
                  "where ICA sources are measured from: zero (paper eq. 3, s = W b), stack-mean "
                  "(scikit-learn's centring; makes eq. 8 flip every component), neutral-mean")
      ->check(CLI::IsMember({"zero", "stack-mean", "neutral-mean"}))
      ->capture_default_str();
}

expression::TrainingOptions training_options(const TrainingFlags& f) {
  expression::TrainingOptions o;
  o.pca.components = f.components;
  o.pca.variance_fraction = f.variance;
  o.dtw.band = f.band;
  o.ica.contrast = f.contrast == "exp"    ? ica::IcaContrast::kExp
                   : f.contrast == "cube" ? ica::IcaContrast::kCube
                                          : ica::IcaContrast::kLogcosh;
  o.ica.algorithm = f.algorithm == "deflation" ? ica::IcaAlgorithm::kDeflation : ica::IcaAlgorithm::kParallel;
  o.ica.seed = f.seed;
  o.origin = *expression::parse_ica_origin(f.origin);
  return o;
}

int fail(const Status& s) {
  std::cerr << "exvis: " << s.message() << "\n";
  return kExitFailure;
}

StatusOr<formats::Corpus> load_with_progress(const std::string& manifest,
                                             std::optional<std::string> expression) {
  std::unique_ptr<Progress> bar;
  formats::CorpusLoadOptions options;
  options.expression = std::move(expression);
  options.progress = [&](int done, int total, const std::string& path) {
    if (!bar) bar = std::make_unique<Progress>("reading takes", total);
    bar->update(done, path);
  };
  return formats::load_corpus(manifest, options);
}

std::vector<expression::TrainingPair> training_pairs(const formats::Corpus& corpus,
                                                     const std::string& expression) {
  std::vector<expression::TrainingPair> pairs;
  for (const formats::CorpusPair& p : corpus.pairs) {
    if (p.expression == expression) {
      pairs.push_back({&p.neutral.sequence.frames, &p.expressive.sequence.frames, p.name});
    }
  }
  return pairs;
}

// Reproducible date: SOURCE_DATE_EPOCH when set, else the newest input file's modification time,
// so that the same inputs and options give a byte-identical bundle.
std::string training_date(const formats::Corpus& corpus, const std::string& expression) {
  std::time_t when = 0;
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH")) {
    when = static_cast<std::time_t>(std::strtoll(epoch, nullptr, 10));
  } else {
    for (const formats::CorpusPair& p : corpus.pairs) {
      if (p.expression != expression) continue;
      for (const fs::path& f : {p.neutral.resolved, p.expressive.resolved}) {
        struct stat st {};
        if (::stat(f.c_str(), &st) == 0) when = std::max(when, st.st_mtime);
      }
    }
  }
  char buf[32];
  std::tm tm{};
  gmtime_r(&when, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

int run_train(const std::string& manifest, const std::string& expression, const std::string& out,
              const TrainingFlags& flags, bool force, const std::string& shared_shape) {
  StatusOr<formats::Corpus> corpus = load_with_progress(manifest, expression);
  if (!corpus.ok()) return fail(corpus.status());
  const std::vector<expression::TrainingPair> pairs = training_pairs(*corpus, expression);
  const expression::TrainingOptions options = training_options(flags);
  std::cerr << "training '" << expression << "' on " << pairs.size() << " pairs\n";
  expression::TrainingReport report;
  StatusOr<expression::ExpressionModel> model =
      expression::train_expression_model(pairs, expression, options, nullptr, &report);
  if (!model.ok()) return fail(model.status().with_context(manifest));
  if (report.flipped_by_construction) {
    std::cerr << "exvis: warning: the neutral and expressive amplitudes cancel in every component "
                 "(ICA origin '"
              << flags.origin << "'): eq. 8 ('paper' mode) flips every component and inverts "
                                 "the speech; the default origin 'zero' avoids this\n";
  }
  bundle::Bundle b;
  b.model = std::move(*model);
  b.default_mode = expression::TransformMode::kLevel;
  b.topology = corpus->topology;
  if (corpus->alignment.enabled) {
    b.alignment.reference = corpus->alignment.reference;
    b.alignment.fit_points = corpus->alignment.fit_points;
    b.alignment.with_scale = corpus->alignment.with_scale;
  }
  bundle::Provenance& prov = b.provenance;
  prov.options = options;
  prov.neutral_frames = report.neutral_frames;
  prov.expressive_frames = report.expressive_frames;
  prov.ica_iterations = report.ica_iterations;
  prov.ica_converged = report.ica_converged;
  prov.options.ica.seed = report.ica_seed;
  prov.date = training_date(*corpus, expression);
  for (const formats::CorpusPair& p : corpus->pairs) {
    if (p.expression != expression) continue;
    bundle::PairRecord r{p.name, {p.neutral.path, p.neutral.sha256}, {p.expressive.path, p.expressive.sha256}, {}};
    if (p.annotation) r.annotation = bundle::InputFile{p.annotation_path, p.annotation_sha256};
    prov.pairs.push_back(std::move(r));
  }
  bundle::SaveOptions save;
  save.overwrite = force;
  if (!shared_shape.empty()) save.shared_shape = shared_shape;
  if (Status s = bundle::save_bundle(b, out, save); !s.ok()) return fail(s);
  std::cout << "wrote " << out << "\n" << bundle::describe_bundle(b);
  return 0;
}

int run_eval(const std::string& manifest, const std::string& only, const std::string& json_out,
             const TrainingFlags& flags, const std::vector<std::string>& mode_names) {
  StatusOr<formats::Corpus> corpus =
      load_with_progress(manifest, only.empty() ? std::nullopt : std::optional<std::string>(only));
  if (!corpus.ok()) return fail(corpus.status());
  expression::EvaluationOptions options;
  options.training = training_options(flags);
  if (!mode_names.empty()) {
    options.modes.clear();
    for (const std::string& name : mode_names) {
      StatusOr<expression::TransformMode> m = expression::parse_transform_mode(name);
      if (!m.ok()) return fail(m.status());
      options.modes.push_back(*m);
    }
  }
  const int points = corpus->pairs.front().neutral.sequence.num_points();
  if (points == formats::kOpenFaceLandmarks) {
    options.mouth_points = expression::kInnerLips68;
    options.lip_corner_points = expression::kLipCorners68;
  }
  nlohmann::json report;
  report["corpus"] = manifest;
  report["protocol"] = "leave-one-out over the pairs of each expression; metrics per principal "
                       "component of the fold's shape model against the held-out expressive take "
                       "DTW-aligned to its neutral";
  for (const std::string& expression : corpus->expressions()) {
    const std::vector<expression::TrainingPair> pairs = training_pairs(*corpus, expression);
    StatusOr<expression::Evaluation> e = expression::leave_one_out(pairs, expression, options);
    if (!e.ok()) return fail(e.status().with_context(manifest + ": '" + expression + "'"));
    std::cout << expression::format_evaluation(*e) << "\n";
    report["expressions"].push_back(report::evaluation_json(*e));
  }
  if (!json_out.empty()) {
    if (Status s = write_file_atomically(json_out, report.dump(2) + "\n"); !s.ok()) return fail(s);
    std::cout << "wrote " << json_out << "\n";
  }
  return 0;
}

}  // namespace

void add_train_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("train", "train one expression bundle from a corpus manifest");
  auto manifest = std::make_shared<std::string>();
  auto expression = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto shared_shape = std::make_shared<std::string>();
  auto force = std::make_shared<bool>(false);
  auto flags = std::make_shared<TrainingFlags>();
  cmd->add_option("corpus", *manifest, "corpus manifest (YAML: pairs of neutral/expressive takes)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--expression,-e", *expression, "the expression to train, as named in the corpus")
      ->required();
  cmd->add_option("--output,-o", *out, "bundle folder to write, e.g. happy.bundle")->required();
  cmd->add_flag("--force", *force, "replace an existing bundle");
  cmd->add_option("--shared-shape", *shared_shape,
                  "store the shape model in this shared folder (written once, then checked)");
  add_training_flags(cmd, *flags);
  cmd->callback([=, &exit_code] {
    exit_code = run_train(*manifest, *expression, *out, *flags, *force, *shared_shape);
  });
}

void add_eval_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "eval", "leave-one-out evaluation of every transform mode on a corpus manifest");
  auto manifest = std::make_shared<std::string>();
  auto expression = std::make_shared<std::string>();
  auto json_out = std::make_shared<std::string>();
  auto modes = std::make_shared<std::vector<std::string>>();
  auto flags = std::make_shared<TrainingFlags>();
  cmd->add_option("corpus", *manifest, "corpus manifest")->required()->check(CLI::ExistingFile);
  cmd->add_option("--expression,-e", *expression, "evaluate only this expression");
  cmd->add_option("--json", *json_out, "write every number to this JSON file");
  cmd->add_option("--mode", *modes, "transform modes to evaluate (default: all)")
      ->check(CLI::IsMember({"paper", "level", "offset", "level-dyn"}));
  add_training_flags(cmd, *flags);
  cmd->callback([=, &exit_code] { exit_code = run_eval(*manifest, *expression, *json_out, *flags, *modes); });
}

void add_inspect_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("inspect", "print what an expression bundle holds");
  auto folder = std::make_shared<std::string>();
  cmd->add_option("bundle", *folder, "bundle folder (with bundle.yaml)")->required();
  cmd->callback([=, &exit_code] {
    StatusOr<bundle::Bundle> b = bundle::load_bundle(*folder);
    if (!b.ok()) {
      exit_code = fail(b.status());
      return;
    }
    std::cout << *folder << "\n" << bundle::describe_bundle(*b);
  });
}

}  // namespace exvis::cli
