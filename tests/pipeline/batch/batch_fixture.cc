// exvis_batch_fixture: writes a batch job made from the built-in synthetic corpus, for the batch
// command's shell tests, the Slurm test and the batch benchmark.
//
//   exvis_batch_fixture DIR [--items 40] [--seconds 10] [--distinct 8] [--bad 0] [--jsonl]
//
// DIR/happy.bundle      a bundle trained on 8 neutral/happy sentence pairs (68 landmarks)
// DIR/takes/NNNN.npy    `distinct` neutral utterances of `seconds` each (consecutive built-in
//                       sentences said one after the other, 30 fps, T x 204, mm)
// DIR/manifest.csv      `items` lines: id,input,bundle,output (inputs cycle through the takes,
//                       outputs out/ITEM.glb); the last `bad` items name a missing input
//                       (or manifest.jsonl with --jsonl)
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "base/file_util.h"
#include "formats/npy_sequence.h"
#include "models/bundle/bundle.h"
#include "models/expression/expression_model.h"
#include "models/synthetic/corpus.h"

namespace {

namespace fs = std::filesystem;
using namespace exvis;

int fail(const Status& s) {
  std::cerr << "exvis_batch_fixture: " << s.message() << "\n";
  return 1;
}

std::string item_id(int i) {
  char text[32];
  std::snprintf(text, sizeof text, "line_%05d", i);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: exvis_batch_fixture DIR [--items N] [--seconds S] [--distinct D] [--bad B] [--jsonl]\n";
    return 2;
  }
  const fs::path dir = argv[1];
  int items = 40, distinct = 8, bad = 0;
  double seconds = 10;
  bool jsonl = false;
  for (int a = 2; a < argc; ++a) {
    const std::string flag = argv[a];
    if (flag == "--jsonl") {
      jsonl = true;
      continue;
    }
    if (a + 1 >= argc) {
      std::cerr << "exvis_batch_fixture: " << flag << " needs a value\n";
      return 2;
    }
    const char* value = argv[++a];
    if (flag == "--items") items = std::atoi(value);
    else if (flag == "--seconds") seconds = std::atof(value);
    else if (flag == "--distinct") distinct = std::atoi(value);
    else if (flag == "--bad") bad = std::atoi(value);
    else {
      std::cerr << "exvis_batch_fixture: unknown option " << flag << "\n";
      return 2;
    }
  }
  if (items < 1 || distinct < 1 || seconds <= 0 || bad < 0 || bad > items) {
    std::cerr << "exvis_batch_fixture: bad option values\n";
    return 2;
  }

  // Enough sentences for the training pairs and for every distinct utterance (about 2 s each).
  const int per_take = static_cast<int>(seconds / 1.5) + 2;
  synthetic::CorpusOptions options;
  options.landmarks68 = true;
  options.expressions = {"happy"};
  options.sentences = 8 + distinct * per_take;
  StatusOr<synthetic::Corpus> corpus = synthetic::make_corpus(options);
  if (!corpus.ok()) return fail(corpus.status());
  std::vector<const synthetic::Take*> neutral, happy;
  for (const synthetic::Take& t : corpus->takes) {
    (t.expression == "neutral" ? neutral : happy).push_back(&t);
  }

  std::vector<expression::TrainingPair> pairs;
  for (int i = 0; i < 8; ++i) {
    pairs.push_back({&neutral[i]->sequence.frames, &happy[i]->sequence.frames, neutral[i]->sentence_id});
  }
  StatusOr<expression::ExpressionModel> model =
      expression::train_expression_model(pairs, "happy", expression::TrainingOptions());
  if (!model.ok()) return fail(model.status());
  bundle::Bundle b;
  b.model = *std::move(model);
  b.default_mode = expression::TransformMode::kLevel;
  b.provenance.date = "2026-01-01T00:00:00Z";
  for (const expression::TrainingPair& p : pairs) {
    b.provenance.pairs.push_back({p.name, {p.name + "_neutral", ""}, {p.name + "_happy", ""}, {}});
  }
  bundle::SaveOptions save;
  save.overwrite = true;
  if (Status s = bundle::save_bundle(b, dir / "happy.bundle", save); !s.ok()) return fail(s);

  // Distinct utterances: consecutive neutral sentences, cut to `seconds`.
  std::error_code ec;
  fs::create_directories(dir / "takes", ec);
  const int frames = static_cast<int>(seconds * options.frame_rate + 0.5);
  std::size_t next = 8;
  std::vector<std::string> takes;
  for (int d = 0; d < distinct; ++d) {
    Frames utterance(frames, neutral[0]->sequence.frames.cols());
    int filled = 0;
    while (filled < frames) {
      const Frames& part = neutral[next % neutral.size()]->sequence.frames;
      ++next;
      const int n = std::min<int>(static_cast<int>(part.rows()), frames - filled);
      utterance.middleRows(filled, n) = part.topRows(n);
      filled += n;
    }
    char name[32];
    std::snprintf(name, sizeof name, "takes/%04d.npy", d);
    if (Status s = formats::write_npy_sequence(dir / name, utterance); !s.ok()) return fail(s);
    takes.push_back(name);
  }

  std::string manifest = jsonl ? "" : "id,input,bundle,output\n";
  for (int i = 0; i < items; ++i) {
    const std::string id = item_id(i);
    const std::string input =
        i >= items - bad ? "takes/missing_" + id + ".npy" : takes[static_cast<std::size_t>(i % distinct)];
    const std::string output = "out/" + id + ".glb";
    if (jsonl) {
      manifest += "{\"id\": \"" + id + "\", \"input\": \"" + input +
                  "\", \"bundle\": \"happy.bundle\", \"output\": \"" + output + "\"}\n";
    } else {
      manifest += id + "," + input + ",happy.bundle," + output + "\n";
    }
  }
  if (Status s = write_file_atomically(dir / (jsonl ? "manifest.jsonl" : "manifest.csv"), manifest);
      !s.ok()) {
    return fail(s);
  }
  std::cout << "wrote " << dir.string() << ": happy.bundle, " << distinct << " takes of " << frames
            << " frames, a manifest of " << items << " items (" << bad << " bad)\n";
  return 0;
}
