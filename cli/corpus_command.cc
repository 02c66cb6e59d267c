// exvis corpus make: the built-in synthetic talking-face corpus written to disk with its truth,
// as a corpus manifest that `exvis train`, `exvis eval` and the pipeline read like captured data.
//
//   DIR/corpus.yaml                      manifest (format npy, align none, topology face.obj)
//   DIR/face.obj                         the rest mesh: its triangles are every take's topology
//   DIR/takes/s01_neutral.npy            T x n x 3 float32, mm, at the corpus frame rate
//   DIR/takes/s01_neutral.TextGrid       tier "phones" (ARPAbet) on this take's time line
//   DIR/truth/s01_happy.speech.npy       T x 5 speech parameters before the interaction
//   DIR/truth/s01_happy.expression.npy   T x E expression parameters
//   DIR/truth/s01_happy.intensity.npy    T expression intensity
//   DIR/truth/s01_happy.warp.npy         T neutral time (s) of each frame (the time warp)
// The folder is written beside its final name and renamed into place when complete.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <system_error>


#include "base/file_util.h"
#include "base/npy.h"
#include "cli/commands.h"
#include "cli/progress.h"
#include "formats/npy_sequence.h"
#include "formats/obj.h"
#include "formats/textgrid.h"
#include "models/synthetic/corpus.h"

namespace exvis::cli {
namespace {

namespace fs = std::filesystem;

struct CorpusFlags {
  std::string out;
  int sentences = 8;
  std::vector<std::string> expressions = {"happy", "sad", "angry"};
  int vertices = 3000;
  bool landmarks = false;
  double frame_rate = 30.0;
  double noise_mm = 0.05;
  bool no_warp = false;
  uint64_t seed = 1;
  bool force = false;
};

int fail(const Status& s) {
  std::cerr << "exvis corpus make: " << s.message() << "\n";
  return kExitFailure;
}

Status write_take(const fs::path& dir, const synthetic::Take& take) {
  const std::string stem = take.sentence_id + "_" + take.expression;
  if (Status s = formats::write_npy_sequence(dir / "takes" / (stem + ".npy"), take.sequence.frames,
                                             formats::NpyLayout::kPoints);
      !s.ok()) {
    return s;
  }
  if (Status s = formats::write_textgrid(dir / "takes" / (stem + ".TextGrid"),
                                         {{"phones", take.annotation}});
      !s.ok()) {
    return s;
  }
  const fs::path truth = dir / "truth";
  if (Status s = npy::write_matrix(truth / (stem + ".speech.npy"), take.speech_truth); !s.ok()) return s;
  if (Status s = npy::write_matrix(truth / (stem + ".expression.npy"), take.expression_truth); !s.ok()) {
    return s;
  }
  if (Status s = npy::write(truth / (stem + ".intensity.npy"), npy::from_vector(take.intensity)); !s.ok()) {
    return s;
  }
  return npy::write(truth / (stem + ".warp.npy"), npy::from_vector(take.warp));
}

std::string manifest(const synthetic::Corpus& corpus, const CorpusFlags& flags) {
  std::ostringstream y;
  y << "# The exvis built-in synthetic corpus: " << flags.sentences << " sentences, neutral";
  for (const std::string& e : flags.expressions) y << ", " << e;
  y << " takes (seed " << flags.seed << ").\n"
    << "# Made by: exvis corpus make --out DIR --sentences " << flags.sentences << " --seed "
    << flags.seed << (flags.landmarks ? " --landmarks" : "") << "\n"
    << "# Truth per take in truth/: speech and expression parameters, intensity, and the time\n"
    << "# warp (neutral time in s of each frame).\n"
    << "#   exvis train corpus.yaml -e happy -o happy.bundle\n"
    << "format: npy\nframe_rate: " << flags.frame_rate << "\nalign: none\n";
  if (!flags.landmarks) y << "topology: face.obj\n";
  y << "pairs:\n";
  for (const std::string& e : flags.expressions) {
    for (const synthetic::Take& t : corpus.takes) {
      if (t.expression != e) continue;
      y << "  - name: " << t.sentence_id << "_" << e << "\n    expression: " << e
        << "\n    neutral: takes/" << t.sentence_id << "_neutral.npy\n    expressive: takes/"
        << t.sentence_id << "_" << e << ".npy\n    annotation: takes/" << t.sentence_id
        << "_neutral.TextGrid\n";
    }
  }
  return y.str();
}

int run_corpus_make(const CorpusFlags& flags) {
  const fs::path out = flags.out;
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_empty(out, ec) && !flags.force) {
    return fail(invalid_input("'" + flags.out + "' exists and is not empty; use --force to replace it"));
  }
  synthetic::CorpusOptions options;
  options.sentences = flags.sentences;
  options.expressions = flags.expressions;
  options.vertices = flags.vertices;
  options.landmarks68 = flags.landmarks;
  options.frame_rate = flags.frame_rate;
  options.noise_mm = flags.noise_mm;
  options.time_warp = !flags.no_warp;
  options.seed = flags.seed;
  StatusOr<synthetic::Corpus> corpus = synthetic::make_corpus(options);
  if (!corpus.ok()) return fail(corpus.status());

  // Written next to the final folder, then renamed over it: no half-written corpus is left.
  StatusOr<StagedFolder> staged = StagedFolder::create(out);
  if (!staged.ok()) return fail(staged.status());
  const fs::path staging = staged->path();
  for (const char* sub : {"takes", "truth"}) {
    fs::create_directories(staging / sub, ec);
    if (ec) return fail(io_error("cannot create '" + (staging / sub).string() + "': " + ec.message()));
  }
  if (!flags.landmarks) {
    if (Status s = formats::write_obj(staging / "face.obj", corpus->face.rest, corpus->face.topology);
        !s.ok()) {
      return fail(s);
    }
  }
  Progress progress("corpus", static_cast<int>(corpus->takes.size()));
  int done = 0;
  for (const synthetic::Take& take : corpus->takes) {
    if (Status s = write_take(staging, take); !s.ok()) return fail(s);
    progress.update(++done, take.sequence.name);
  }
  progress.finish();
  if (Status s = write_file_atomically(staging / "corpus.yaml", manifest(*corpus, flags)); !s.ok()) {
    return fail(s);
  }
  if (Status s = staged->commit(); !s.ok()) return fail(s);
  std::cout << "wrote " << corpus->takes.size() << " takes of " << flags.sentences << " sentences ("
            << (flags.landmarks ? "68 landmarks" : std::to_string(corpus->face.rest.size() / 3) + "-vertex face")
            << ") to " << (out / "corpus.yaml").string() << "\n";
  return 0;
}

}  // namespace

void add_corpus_command(CLI::App& app, int& exit_code) {
  auto* corpus = app.add_subcommand("corpus", "the built-in synthetic talking-face corpus");
  corpus->require_subcommand(1);
  auto* make = corpus->add_subcommand(
      "make", "write the built-in corpus (takes, phone TextGrids, truth, corpus.yaml) to a folder");
  auto flags = std::make_shared<CorpusFlags>();
  make->add_option("--out,-o", flags->out, "output folder (created; replaced with --force)")->required();
  make->add_option("--sentences", flags->sentences, "sentences (the 14 built-in ones repeat beyond 14)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  make->add_option("--expressions", flags->expressions, "expressive styles besides neutral")
      ->delimiter(',')
      ->check(CLI::IsMember({"happy", "sad", "angry"}))
      ->capture_default_str();
  make->add_option("--vertices", flags->vertices, "approximate vertices of the face mesh")
      ->check(CLI::Range(500, 50000))
      ->capture_default_str();
  make->add_flag("--landmarks", flags->landmarks, "write the 68 iBUG landmarks instead of the mesh");
  make->add_option("--frame-rate", flags->frame_rate, "frames per second")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  make->add_option("--noise", flags->noise_mm, "per-coordinate noise, mm (standard deviation)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  make->add_flag("--no-warp", flags->no_warp, "expressive takes keep the neutral timing");
  make->add_option("--seed", flags->seed, "seed of durations, warps, envelopes and noise")
      ->capture_default_str();
  make->add_flag("--force", flags->force, "replace a non-empty output folder");
  make->callback([=, &exit_code] { exit_code = run_corpus_make(*flags); });
}

}  // namespace exvis::cli
