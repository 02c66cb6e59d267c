// exvis batch: one pipeline graph over every line of a manifest, in parallel, resumable, sharded.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "base/status.h"
#include "cli/commands.h"
#include "pipeline/batch/manifest.h"
#include "pipeline/batch/results.h"
#include "pipeline/batch/runner.h"
#include "pipeline/batch/shard.h"
#include "pipeline/registry.h"

namespace exvis::cli {
namespace {

namespace fs = std::filesystem;

struct BatchFlags {
  std::string manifest;
  std::string config;
  int jobs = 0;
  std::string shard;
  bool force = false;
  std::string results;
  std::vector<std::string> overrides;
  std::vector<std::string> plugins;
};

int fail(const Status& s) {
  std::cerr << "exvis batch: " << s.message() << "\n";
  return kExitFailure;
}

std::string format_duration(double seconds) {
  if (!(seconds >= 0) || seconds > 359999) return "--:--";
  const long s = static_cast<long>(seconds + 0.5);
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  }
  return text;
}

// Progress on stderr: a bar redrawn in place on a terminal (failures printed above it), one line
// per item otherwise (logs of schedulers, CI).
class BatchProgress {
 public:
  explicit BatchProgress(int total)
      : total_(total), terminal_(::isatty(STDERR_FILENO) != 0),
        start_(std::chrono::steady_clock::now()) {}

  void item(const batch::ItemResult& r, const batch::BatchCounts& c) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const int finished = c.finished();
    // Rate and ETA from the items that did work: skipped ones cost next to nothing.
    const int worked = c.done + c.failed;
    const double rate = elapsed > 0 ? worked / elapsed : 0;
    const double eta = rate > 0 ? (total_ - finished) / rate : -1;
    if (!terminal_) {
      std::fprintf(stderr, "[%d/%d] %s %s", finished, total_, std::string(batch::status_name(r.status)).c_str(),
                   r.id.c_str());
      if (r.status == batch::ItemStatus::kFailed) {
        std::fprintf(stderr, ": %s\n", r.error.c_str());
      } else {
        std::fprintf(stderr, " %s %.3f s\n", r.output.c_str(), r.seconds);
      }
      std::fflush(stderr);
      return;
    }
    if (r.status == batch::ItemStatus::kFailed) {
      std::fprintf(stderr, "\r\033[Kfailed %s: %s\n", r.id.c_str(), r.error.c_str());
    }
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? kWidth * finished / total_ : kWidth;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r\033[K[%s] %d/%d  done %d  skipped %d  failed %d  %.1f/min  ETA %s",
                 bar.c_str(), finished, total_, c.done, c.skipped, c.failed, rate * 60,
                 format_duration(eta).c_str());
    std::fflush(stderr);
  }

  void finish() {
    if (terminal_) std::fprintf(stderr, "\n");
  }

 private:
  int total_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
};

fs::path default_results(const fs::path& manifest) {
  fs::path p = manifest;
  p.replace_extension(".results.jsonl");
  return p;
}

int run_batch_command(const BatchFlags& flags) {
  StatusOr<batch::Shard> shard = batch::select_shard(
      flags.shard.empty() ? std::nullopt : std::optional<std::string>(flags.shard),
      [](const char* name) { return std::getenv(name); });
  if (!shard.ok()) return fail(shard.status());
  StatusOr<batch::Manifest> manifest = batch::load_manifest(flags.manifest);
  if (!manifest.ok()) return fail(manifest.status());

  StatusOr<pipeline::Registry> registry = make_registry(flags.plugins);
  if (!registry.ok()) return fail(registry.status());
  const fs::path results_path = flags.results.empty() ? default_results(flags.manifest) : fs::path(flags.results);
  StatusOr<batch::ResultsLog> results = batch::ResultsLog::open(results_path);
  if (!results.ok()) return fail(results.status());

  int selected = 0;
  for (std::size_t i = 0; i < manifest->items.size(); ++i) selected += shard->contains(i) ? 1 : 0;
  BatchProgress progress(selected);
  batch::BatchOptions options;
  options.graph = flags.config;
  options.overrides = flags.overrides;
  options.jobs = flags.jobs;
  options.shard = *shard;
  options.force = flags.force;
  options.results = &*results;
  options.on_item = [&](const batch::ItemResult& r, const batch::BatchCounts& c) { progress.item(r, c); };
  std::cerr << "exvis batch: " << selected << " of " << manifest->items.size() << " items (shard "
            << shard->text() << (shard->source == "none" ? "" : ", from " + shard->source) << ")\n";
  StatusOr<batch::BatchSummary> summary = batch::run_batch(*manifest, *registry, options);
  progress.finish();
  if (!summary.ok()) return fail(summary.status());
  const batch::BatchCounts& c = summary->counts;
  const double per_minute = summary->seconds > 0 ? (c.done + c.failed) * 60.0 / summary->seconds : 0;
  char rate[64];
  std::snprintf(rate, sizeof rate, "%.1f s, %.0f items/min", summary->seconds, per_minute);
  std::cerr << "exvis batch: " << c.done << " done, " << c.skipped << " skipped (complete), "
            << c.failed << " failed in " << rate << "; " << summary->bundles_loaded
            << " bundle(s) loaded; results in " << results_path.string() << "\n";
  return c.failed > 0 ? kExitFailure : 0;
}

}  // namespace

void add_batch_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "batch", "run a pipeline over every item of a manifest: parallel, resumable, sharded");
  auto flags = std::make_shared<BatchFlags>();
  cmd->add_option("manifest", flags->manifest,
                  "CSV (header: id,input,bundle,intensity,output,...) or JSON Lines (.jsonl) "
                  "file, one utterance a line; relative paths in it are relative to its folder")
      ->required();
  cmd->add_option("--config,-c", flags->config,
                  "the pipeline graph run for each item (YAML, as for `exvis run`)")
      ->required();
  cmd->add_option("--jobs,-j", flags->jobs, "worker threads (default: one per core)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--shard", flags->shard,
                  "run shard K of N (item i belongs to shard i mod N); default: from "
                  "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT or JOB_COMPLETION_INDEX/JOB_COMPLETIONS, "
                  "else all items")
      ->type_name("K/N");
  cmd->add_flag("--force", flags->force, "redo items whose output is complete");
  cmd->add_option("--results", flags->results,
                  "JSON Lines file that each item's result is appended to (default: beside the "
                  "manifest, lines.csv -> lines.results.jsonl)");
  cmd->add_option("--set,-s", flags->overrides,
                  "override one parameter for every item, node.param=value; repeatable")
      ->allow_extra_args(false)
      ->type_name("NODE.PARAM=VALUE");
  cmd->add_option("--plugin,-p", flags->plugins, "load node types from this plugin too; repeatable")
      ->allow_extra_args(false)
      ->type_name("PATH");
  cmd->footer(
      "Manifest columns: id (required), input (a take: OpenFace CSV, .npy, OBJ folder) or text /\n"
      "phones (for a graph whose source synthesizes), bundle, intensity (0..2, 1 = the bundle's\n"
      "transform), output (required), NODE.PARAM (any parameter of the graph).\n"
      "Each item's output gets a completion record OUTPUT.done.json with the checksums of its\n"
      "input, configuration and files; a rerun skips items whose record matches (checked, not\n"
      "assumed) and redoes the rest. Outputs are written atomically. A failed item is logged and\n"
      "recorded in the results file; the others go on; the exit code is then 1.\n\n"
      "Examples:\n"
      "  exvis batch lines.csv --config configs/batch_dub.yaml -j 2\n"
      "  exvis batch lines.jsonl -c configs/batch_dub.yaml --shard 0/4 --results out/results.jsonl\n"
      "  sbatch --array=0-3 --wrap 'exvis batch lines.csv -c configs/batch_dub.yaml'\n");
  cmd->callback([flags, &exit_code] { exit_code = run_batch_command(*flags); });
}

}  // namespace exvis::cli
