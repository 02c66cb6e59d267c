// exvis abtest make | score: the forced-choice test kit (paper sec. 6). `make` writes one
// self-contained HTML page showing, per pair, the real expressive take and the transformed
// neutral take side by side (time-aligned, no audio), left/right randomised per viewer from a
// seed; the viewer's answers are downloaded as JSON. `score` counts the real takes picked and
// runs exact binomial tests against chance, one-sided (better than chance) and two-sided.
#include <charconv>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "base/file_util.h"
#include "cli/commands.h"
#include "models/report/binomial.h"
#include "models/report/report_corpus.h"
#include "models/report/report_json.h"
#include "web/abtest_page.h"

namespace exvis::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

int fail(const Status& s) {
  std::cerr << "exvis abtest: " << s.message() << "\n";
  return kExitFailure;
}

struct ViewerScore {
  std::string file;
  std::string viewer;
  int correct = 0;
  int trials = 0;
  std::vector<std::pair<std::string, bool>> picks;  // per trial: pair name, real take picked
};

// One answers file: {"viewer", "trials": [{"pair", "real_side", "choice", ...}, ...]}.
StatusOr<ViewerScore> score_file(const std::string& file) {
  StatusOr<std::string> text = read_file(file);
  if (!text.ok()) return text.status();
  json j;
  try {
    j = json::parse(*text);
  } catch (const json::exception& e) {
    return invalid_input(file + ": not JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("trials") || !j["trials"].is_array()) {
    return invalid_input(file + ": expected an object with a 'trials' array (an exvis abtest answers file)");
  }
  ViewerScore s;
  s.file = file;
  s.viewer = j.contains("viewer") && j["viewer"].is_string() ? j["viewer"].get<std::string>() : "";
  // Files written by the test page carry its seed: the sides are checked against it.
  // The page writes the seed as a string (a uint64 does not fit a JavaScript number); anything
  // else is not its file and would leave the sides unchecked.
  std::optional<uint64_t> seed;
  if (j.contains("seed")) {
    if (!j["seed"].is_string()) return invalid_input(file + ": seed: expected a string");
    const std::string& text = j["seed"].get_ref<const std::string&>();
    uint64_t value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size() || text.empty()) {
      return invalid_input(file + ": seed: expected a whole number, got \"" + text + "\"");
    }
    seed = value;
  }
  const json& trials = j["trials"];
  // Each pair is shown once per viewer: a second answer for it would be counted twice.
  std::map<int64_t, size_t> trial_of_index;
  std::map<std::string, size_t> trial_of_name;  // of the trials without an index
  for (size_t i = 0; i < trials.size(); ++i) {
    const json& t = trials[i];
    const std::string where = file + ": trials[" + std::to_string(i) + "]";
    auto side = [&](const char* key) -> StatusOr<std::string> {
      if (!t.is_object() || !t.contains(key) || !t[key].is_string()) {
        return invalid_input(where + "." + key + ": expected \"left\" or \"right\"" +
                             (std::string(key) == "choice" ? " (the pair was not answered)" : ""));
      }
      const std::string v = t[key].get<std::string>();
      if (v != "left" && v != "right") return invalid_input(where + "." + key + ": expected \"left\" or \"right\", got \"" + v + "\"");
      return v;
    };
    StatusOr<std::string> real = side("real_side");
    if (!real.ok()) return real.status();
    StatusOr<std::string> choice = side("choice");
    if (!choice.ok()) return choice.status();
    const bool correct = *real == *choice;
    std::optional<int64_t> pair_index;
    if (t.contains("pair") && t["pair"].is_number_integer()) pair_index = t["pair"].get<int64_t>();
    if (seed) {
      // With a seed the side is checked per pair: an answer without its pair cannot be.
      if (!pair_index) return invalid_input(where + ".pair: expected an integer");
      if (*pair_index < 0 || *pair_index > std::numeric_limits<int>::max()) {
        return invalid_input(where + ".pair: expected a pair index, got " +
                             std::to_string(*pair_index));
      }
      if (web::real_side(*seed, s.viewer, static_cast<int>(*pair_index)) != *real) {
        return invalid_input(where + ".real_side: '" + *real + "' is not the side the test with " +
                             "seed " + std::to_string(*seed) + " showed viewer '" + s.viewer +
                             "' for pair " + std::to_string(*pair_index));
      }
    }
    if (t.contains("correct") && t["correct"].is_boolean() && t["correct"].get<bool>() != correct) {
      return invalid_input(where + ".correct: says " + (correct ? "false" : "true") + " but choice '" + *choice +
                           "' and real_side '" + *real + "' say otherwise");
    }
    const std::string name =
        t.contains("name") && t["name"].is_string() ? t["name"].get<std::string>() : "";
    std::string pair = name;
    if (pair.empty() && pair_index) pair = "pair " + std::to_string(*pair_index);
    // A pair is the page's index when the trial has one (names need not be unique), else its name.
    std::optional<size_t> earlier;
    if (pair_index) {
      const auto [it, fresh] = trial_of_index.emplace(*pair_index, i);
      if (!fresh) earlier = it->second;
    } else if (!name.empty()) {
      const auto [it, fresh] = trial_of_name.emplace(name, i);
      if (!fresh) earlier = it->second;
    }
    if (earlier) {
      return invalid_input(file + ": trials[" + std::to_string(*earlier) + "] and trials[" +
                           std::to_string(i) + "] both answer " +
                           (pair_index ? "pair " + std::to_string(*pair_index) : "'" + name + "'"));
    }
    s.correct += correct;
    s.picks.emplace_back(pair.empty() ? "trial " + std::to_string(i) : pair, correct);
    ++s.trials;
  }
  if (s.trials == 0) return invalid_input(file + ": no trials");
  return s;
}

int run_score(const std::vector<std::string>& files, const std::string& json_out) {
  std::vector<ViewerScore> scores;
  int correct = 0, trials = 0;
  for (const std::string& f : files) {
    StatusOr<ViewerScore> s = score_file(f);
    if (!s.ok()) return fail(s.status());
    correct += s->correct;
    trials += s->trials;
    scores.push_back(std::move(*s));
  }
  StatusOr<report::BinomialTest> test = report::binomial_test(correct, trials);
  if (!test.ok()) return fail(test.status());
  json out;
  for (const ViewerScore& s : scores) {
    std::cout << "  " << (s.viewer.empty() ? s.file : s.viewer) << ": " << s.correct << " of " << s.trials
              << " real takes picked\n";
    out["viewers"].push_back({{"file", s.file}, {"viewer", s.viewer}, {"correct", s.correct}, {"trials", s.trials}});
  }
  // Per pair over the viewers: which transformed takes pass for real most often.
  std::map<std::string, std::pair<int, int>> per_pair;
  for (const ViewerScore& s : scores) {
    for (const auto& [pair, picked] : s.picks) {
      per_pair[pair].first += picked;
      per_pair[pair].second += 1;
    }
  }
  std::cout << "per pair (real take picked / shown):";
  for (const auto& [pair, count] : per_pair) {
    std::cout << " " << pair << " " << count.first << "/" << count.second << ";";
    out["pairs"].push_back({{"name", pair}, {"correct", count.first}, {"trials", count.second}});
  }
  std::cout << "\n";
  char line[512];
  std::snprintf(line, sizeof line,
                "%d viewers, %d of %d real takes picked (%.1f %%)\n"
                "exact binomial test against chance 0.5:\n"
                "  one-sided (viewers pick the real take more often than chance): p = %.4f\n"
                "  two-sided (viewers' picks differ from chance either way):      p = %.4f\n",
                static_cast<int>(scores.size()), correct, trials, 100.0 * correct / trials, test->p_greater,
                test->p_two_sided);
  std::cout << line;
  if (test->p_two_sided < 0.05 && correct * 2 < trials) {
    std::cout << "  viewers took the transformed take for the real one significantly often\n";
  }
  out["correct"] = correct;
  out["trials"] = trials;
  out["binomial"] = report::binomial_json(*test);
  out["tests"] = "exact binomial against chance 0.5; p_one_sided = P(X >= correct), p_two_sided = sum of "
                 "the outcomes no more likely than the observed one";
  if (!json_out.empty()) {
    if (Status s = write_file_atomically(json_out, out.dump(1) + "\n"); !s.ok()) return fail(s);
    std::cout << "wrote " << json_out << "\n";
  }
  return 0;
}

struct MakeFlags {
  std::string corpus;
  std::string expression;
  std::string out;
  std::string mode = "level";
  std::string title;
  uint64_t seed = 1;
  uint64_t corpus_seed = 1;
  int components = 0;
  double variance = 0.95;
};

int run_make(const MakeFlags& flags) {
  StatusOr<report::ReportCorpus> corpus = report::load_report_corpus(flags.corpus, flags.expression, flags.corpus_seed);
  if (!corpus.ok()) return fail(corpus.status());
  const std::vector<report::ReportPair> pairs = corpus->report_pairs(flags.expression);
  expression::TrainingOptions training;
  training.pca.components = flags.components;
  training.pca.variance_fraction = flags.variance;
  StatusOr<std::vector<report::HeldOutTakes>> takes = report::held_out_takes(
      pairs, flags.expression, training, *expression::parse_transform_mode(flags.mode));
  if (!takes.ok()) return fail(takes.status().with_context(corpus->name + ": '" + flags.expression + "'"));
  web::AbTestInput in;
  in.title = flags.title.empty() ? "Which one is the real " + flags.expression + " recording?" : flags.title;
  in.expression = flags.expression;
  in.frame_rate = corpus->frame_rate;
  in.seed = flags.seed;
  in.y_down = report::landmarks_y_down(*pairs.front().neutral);
  for (const report::HeldOutTakes& t : *takes) in.pairs.push_back({t.name, &t.expressive, &t.transformed});
  if (Status s = web::write_abtest_page(flags.out, in); !s.ok()) return fail(s);
  std::cout << "wrote " << flags.out << ": " << in.pairs.size() << " pairs of '" << flags.expression
            << "' (real expressive vs transformed, mode " << flags.mode << ", seed " << flags.seed
            << ")\nOpen it in a browser; each viewer downloads an answers file for `exvis abtest score`.\n";
  return 0;
}

}  // namespace

void add_abtest_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("abtest", "forced-choice test kit: real expressive vs transformed");
  cmd->require_subcommand(1);
  auto* make = cmd->add_subcommand("make", "write the self-contained HTML test page of one expression");
  auto mf = std::make_shared<MakeFlags>();
  make->add_option("corpus", mf->corpus, "corpus manifest (YAML), or 'builtin' / 'builtin:N'")->required();
  make->add_option("--expression,-e", mf->expression, "the expression tested")->required();
  make->add_option("--output,-o", mf->out, "HTML file to write")->required();
  make->add_option("--mode", mf->mode, "transform mode of the transformed takes")
      ->check(CLI::IsMember({"paper", "level", "offset", "level-dyn"}))
      ->capture_default_str();
  make->add_option("--seed", mf->seed, "seed of the per-viewer left/right and order randomisation")->capture_default_str();
  make->add_option("--corpus-seed", mf->corpus_seed, "seed of the built-in corpus")->capture_default_str();
  make->add_option("--title", mf->title, "heading of the page");
  make->add_option("--components,-k", mf->components, "shape-model components to keep (0 = by --variance)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  make->add_option("--variance", mf->variance, "keep the fewest components explaining this fraction of the variance")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  make->callback([=, &exit_code] { exit_code = run_make(*mf); });
  auto* score = cmd->add_subcommand("score", "count the real takes picked and test against chance");
  auto files = std::make_shared<std::vector<std::string>>();
  auto json_out = std::make_shared<std::string>();
  score->add_option("answers", *files, "answers files downloaded from the test page")->required()->check(CLI::ExistingFile);
  score->add_option("--json", *json_out, "write the counts and p-values to this JSON file");
  score->callback([=, &exit_code] { exit_code = run_score(*files, *json_out); });
}

}  // namespace exvis::cli
