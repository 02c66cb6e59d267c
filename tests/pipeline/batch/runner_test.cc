// The batch runner on a bundle trained on the built-in corpus: outputs equal the transform done
// directly, one bundle load per bundle, failures isolated, resumption checked, shards exact.
#include "pipeline/batch/runner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "base/file_util.h"
#include "base/npy.h"
#include "formats/npy_sequence.h"
#include "models/bundle/bundle.h"
#include "models/expression/expression_model.h"
#include "models/synthetic/corpus.h"
#include "pipeline/batch/completion.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/registry.h"
#include "tests/support/test_data.h"

namespace exvis::batch {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A graph as a batch would use it: the manifest gives the source path, bundle and output.
constexpr const char* kGraph = R"(nodes:
  - id: neutral
    type: source.npy
    params: {frame_rate: 30}
  - id: happy
    type: transform.expression
    inputs: {sequence: neutral.sequence}
    params: {mode: level}
  - id: out
    type: sink.npy
    inputs: {sequence: happy.sequence}
)";

// Built once for the suite: two bundles (happy, sad) trained on the built-in corpus, and six
// neutral takes not used in training.
class BatchRunnerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    synthetic::CorpusOptions options;
    options.landmarks68 = true;
    options.sentences = 10;
    options.expressions = {"happy", "sad"};
    StatusOr<synthetic::Corpus> corpus = synthetic::make_corpus(options);
    ASSERT_TRUE(corpus.ok()) << corpus.status().message();
    dir_ = new exvis::testing::TempDir();
    for (const std::string expression : {"happy", "sad"}) {
      std::vector<expression::TrainingPair> pairs;
      for (int s = 0; s < 4; ++s) {
        const std::string id = "s0" + std::to_string(s + 1);
        pairs.push_back({&corpus->find(id, "neutral")->sequence.frames,
                         &corpus->find(id, expression)->sequence.frames, id});
      }
      StatusOr<expression::ExpressionModel> model =
          expression::train_expression_model(pairs, expression, expression::TrainingOptions());
      ASSERT_TRUE(model.ok()) << model.status().message();
      bundle::Bundle b;
      b.model = *std::move(model);
      b.default_mode = expression::TransformMode::kLevel;
      b.provenance.date = "2026-01-01T00:00:00Z";
      ASSERT_TRUE(bundle::save_bundle(b, *dir_ / (expression + ".bundle")).ok());
    }
    fs::create_directories(*dir_ / "takes");
    for (int t = 0; t < 6; ++t) {
      const Frames& frames = corpus->takes[static_cast<std::size_t>((4 + t) * 3)].sequence.frames;
      ASSERT_TRUE(formats::write_npy_sequence(*dir_ / ("takes/" + std::to_string(t) + ".npy"), frames).ok());
    }
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }

  void SetUp() override {
    ASSERT_TRUE(pipeline::add_linked_nodes(registry_).ok());
    ASSERT_TRUE(write_file_atomically(work_ / "graph.yaml", kGraph).ok());
    fs::create_directory_symlink(dir_->path() / "takes", work_ / "takes");
    fs::create_directory_symlink(dir_->path() / "happy.bundle", work_ / "happy.bundle");
    fs::create_directory_symlink(dir_->path() / "sad.bundle", work_ / "sad.bundle");
  }

  // A manifest of `n` items over the six takes, alternating bundles when `both`.
  fs::path write_manifest(int n, bool both = false, const std::string& extra_header = "",
                          const std::string& extra_cell = "") {
    std::string text = "id,input,bundle,output" + extra_header + "\n";
    for (int i = 0; i < n; ++i) {
      text += "item" + std::to_string(i) + ",takes/" + std::to_string(i % 6) + ".npy," +
              (both && i % 2 ? "sad" : "happy") + ".bundle,out/item" + std::to_string(i) +
              ".npy" + extra_cell + "\n";
    }
    const fs::path path = work_ / "lines.csv";
    EXPECT_TRUE(write_file_atomically(path, text).ok());
    return path;
  }

  StatusOr<BatchSummary> run(const fs::path& manifest_path, BatchOptions options = {},
                             std::vector<ItemResult>* results = nullptr) {
    StatusOr<Manifest> manifest = load_manifest(manifest_path);
    if (!manifest.ok()) return manifest.status();
    options.graph = work_ / "graph.yaml";
    if (options.jobs == 0) options.jobs = 2;
    auto mutex = std::make_shared<std::mutex>();
    options.on_item = [results, mutex](const ItemResult& r, const BatchCounts&) {
      std::lock_guard<std::mutex> lock(*mutex);
      if (results != nullptr) results->push_back(r);
    };
    return run_batch(*manifest, registry_, options);
  }

  static Frames read_frames(const fs::path& path) {
    StatusOr<Sequence> s = formats::read_npy_sequence(path, 30.0);
    EXPECT_TRUE(s.ok()) << s.status().message();
    return s.ok() ? s->frames : Frames();
  }

  static Frames expected(int take, const std::string& expression, double intensity = 1.0) {
    StatusOr<bundle::Bundle> b = bundle::load_bundle(*dir_ / (expression + ".bundle"));
    EXPECT_TRUE(b.ok());
    const Frames input = read_frames(*dir_ / ("takes/" + std::to_string(take) + ".npy"));
    StatusOr<Frames> out = expression::transform_frames(b->model, input, expression::TransformMode::kLevel);
    EXPECT_TRUE(out.ok());
    return input + static_cast<float>(intensity) * (*out - input);
  }

  static exvis::testing::TempDir* dir_;
  exvis::testing::TempDir work_;
  pipeline::Registry registry_;
};

exvis::testing::TempDir* BatchRunnerTest::dir_ = nullptr;

TEST_F(BatchRunnerTest, EveryItemIsTheDirectTransformAndEachBundleLoadsOnce) {
  std::vector<ItemResult> results;
  StatusOr<BatchSummary> summary = run(write_manifest(12, /*both=*/true), {}, &results);
  ASSERT_TRUE(summary.ok()) << summary.status().message();
  EXPECT_EQ(summary->counts.done, 12);
  EXPECT_EQ(summary->counts.failed, 0);
  EXPECT_EQ(summary->bundles_loaded, 2);  // 12 items, 2 threads, 2 bundles
  ASSERT_EQ(results.size(), 12u);
  for (int i = 0; i < 12; ++i) {
    const fs::path out = work_ / ("out/item" + std::to_string(i) + ".npy");
    const Frames got = read_frames(out);
    const Frames want = expected(i % 6, i % 2 ? "sad" : "happy");
    ASSERT_EQ(got.rows(), want.rows());
    EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-4f) << out;
    EXPECT_TRUE(fs::exists(completion_path(out)));
  }
}

TEST_F(BatchRunnerTest, IntensityBlendsBetweenInputAndTransform) {
  ASSERT_TRUE(run(write_manifest(3, false, ",intensity", ",0.25")).ok());
  const Frames got = read_frames(work_ / "out/item1.npy");
  const Frames want = expected(1, "happy", 0.25);
  EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-4f);
  // And it really moved: a quarter of the way, not all or nothing.
  const Frames input = read_frames(dir_->path() / "takes/1.npy");
  const Frames full = expected(1, "happy");
  EXPECT_GT((full - input).cwiseAbs().maxCoeff(), 10 * (got - want).cwiseAbs().maxCoeff() + 1e-3f);
}

TEST_F(BatchRunnerTest, OneBadItemNeverStopsTheOthers) {
  std::string text =
      "id,input,bundle,intensity,output\n"
      "good1,takes/0.npy,happy.bundle,,out/good1.npy\n"
      "missing,takes/absent.npy,happy.bundle,,out/missing.npy\n"
      "badbundle,takes/1.npy,nowhere.bundle,,out/badbundle.npy\n"
      "toomuch,takes/2.npy,happy.bundle,5,out/toomuch.npy\n"
      "good2,takes/3.npy,happy.bundle,,out/good2.npy\n";
  ASSERT_TRUE(write_file_atomically(work_ / "lines.csv", text).ok());
  std::vector<ItemResult> results;
  const fs::path results_file = work_ / "results.jsonl";
  StatusOr<ResultsLog> log = ResultsLog::open(results_file);
  ASSERT_TRUE(log.ok());
  BatchOptions options;
  options.results = &*log;
  StatusOr<BatchSummary> summary = run(work_ / "lines.csv", options, &results);
  ASSERT_TRUE(summary.ok()) << summary.status().message();
  EXPECT_EQ(summary->counts.done, 2);
  EXPECT_EQ(summary->counts.failed, 3);
  std::map<std::string, ItemResult> by_id;
  for (const ItemResult& r : results) by_id[r.id] = r;
  EXPECT_EQ(by_id["good1"].status, ItemStatus::kDone);
  EXPECT_EQ(by_id["good2"].status, ItemStatus::kDone);
  EXPECT_THAT(by_id["missing"].error, HasSubstr("absent.npy"));
  EXPECT_THAT(by_id["badbundle"].error, HasSubstr("nowhere.bundle"));
  EXPECT_THAT(by_id["toomuch"].error, HasSubstr("lines.csv:5: column 'intensity'"));
  EXPECT_FALSE(fs::exists(work_ / "out/missing.npy"));
  EXPECT_FALSE(fs::exists(completion_path(work_ / "out/missing.npy")));

  // The results file: one JSON line per item with its status and error.
  std::ifstream in(results_file);
  std::string line;
  std::map<std::string, nlohmann::json> lines;
  while (std::getline(in, line)) {
    nlohmann::json j = nlohmann::json::parse(line);
    lines[j.at("id").get<std::string>()] = j;
  }
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines["good1"]["status"], "done");
  EXPECT_EQ(lines["missing"]["status"], "failed");
  EXPECT_THAT(lines["missing"]["error"].get<std::string>(), HasSubstr("absent.npy"));
  EXPECT_EQ(lines["good2"]["output"], (work_ / "out/good2.npy").lexically_normal().string());
  EXPECT_GT(lines["good2"]["seconds"].get<double>(), 0.0);
}

TEST_F(BatchRunnerTest, RerunSkipsCompleteItemsAndRedoesChangedOnes) {
  const fs::path manifest = write_manifest(6);
  ASSERT_EQ(run(manifest)->counts.done, 6);
  StatusOr<BatchSummary> again = run(manifest);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->counts.skipped, 6);
  EXPECT_EQ(again->counts.done, 0);

  // A damaged output (same size, other bytes) and a deleted one are redone, the rest skipped.
  const fs::path damaged = work_ / "out/item2.npy";
  StatusOr<std::string> bytes = read_file(damaged);
  ASSERT_TRUE(bytes.ok());
  std::string changed = *bytes;
  changed.back() ^= 0x01;
  ASSERT_TRUE(write_file_atomically(damaged, changed).ok());
  fs::remove(work_ / "out/item4.npy");
  std::vector<ItemResult> results;
  again = run(manifest, {}, &results);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->counts.done, 2);
  EXPECT_EQ(again->counts.skipped, 4);
  std::set<std::string> redone;
  for (const ItemResult& r : results) {
    if (r.status == ItemStatus::kDone) redone.insert(r.id);
  }
  EXPECT_EQ(redone, (std::set<std::string>{"item2", "item4"}));
  EXPECT_EQ(*read_file(damaged), *bytes);

  // Another configuration (a --set override) redoes everything; so does --force.
  BatchOptions options;
  options.overrides = {"happy.mode=offset"};
  EXPECT_EQ(run(manifest, options)->counts.done, 6);
  EXPECT_EQ(run(manifest, options)->counts.skipped, 6);
  options.force = true;
  EXPECT_EQ(run(manifest, options)->counts.done, 6);
}

TEST_F(BatchRunnerTest, ShardsCoverTheManifestExactlyOnce) {
  const fs::path manifest = write_manifest(10);
  std::map<std::string, int> done;
  for (int k = 0; k < 3; ++k) {
    std::vector<ItemResult> results;
    BatchOptions options;
    options.shard = Shard{k, 3, "--shard"};
    options.jobs = 1;
    StatusOr<BatchSummary> summary = run(manifest, options, &results);
    ASSERT_TRUE(summary.ok());
    EXPECT_EQ(summary->counts.selected, k == 0 ? 4 : 3);
    for (const ItemResult& r : results) {
      EXPECT_EQ(r.status, ItemStatus::kDone);
      ++done[r.id];
    }
  }
  ASSERT_EQ(done.size(), 10u);
  for (const auto& [id, count] : done) EXPECT_EQ(count, 1) << id;
}

TEST_F(BatchRunnerTest, ColumnsThatMapToNothingStopTheBatchBeforeItStarts) {
  StatusOr<BatchSummary> r = run(write_manifest(2, false, ",colour", ",red"));
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("unknown column 'colour'"));
  r = run(write_manifest(2, false, ",happy.band", ",0.1"));
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("column 'happy.band': node 'happy' (batch.expression) has no parameter 'band'"));
  r = run(write_manifest(2, false, ",nobody.path", ",x"));
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("has no node 'nobody' (nodes: neutral, happy, out)"));

  // No output column.
  ASSERT_TRUE(write_file_atomically(work_ / "lines.csv", "id,input\na,takes/0.npy\n").ok());
  r = run(work_ / "lines.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("no 'output' column"));
  EXPECT_THAT(r.status().message(), HasSubstr("node 'out' (sink.npy) would write the same file for every item"));

  // Two items, one output.
  ASSERT_TRUE(write_file_atomically(work_ / "lines.csv",
                                    "id,input,output\na,takes/0.npy,o.npy\nb,takes/1.npy,./o.npy\n").ok());
  r = run(work_ / "lines.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("lines.csv:3: column 'output': '"));
  EXPECT_THAT(r.status().message(), HasSubstr("is also the output of line 2"));

  // A second sink that no column feeds.
  ASSERT_TRUE(write_file_atomically(work_ / "graph.yaml", std::string(kGraph) +
                                                              "  - id: raw\n    type: sink.npy\n"
                                                              "    inputs: {sequence: neutral.sequence}\n"
                                                              "    params: {path: raw.npy}\n").ok());
  r = run(write_manifest(2));
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("column 'output': the graph"));
  EXPECT_THAT(r.status().message(), HasSubstr("has several sink node (sink.*) with a 'path' parameter (out, raw)"));
}

// A stand-in for a synthesizing source: one frame per character of `text`, frame t holding t.
class TextSourceNode final : public pipeline::Node {
 public:
  static constexpr pipeline::Output<Sequence> kSequence{"sequence"};
  static constexpr pipeline::Param<std::string> kText{"text"};
  static constexpr pipeline::Param<std::filesystem::path> kModel{"bundle"};
  static pipeline::Contract contract() {
    pipeline::Contract c("test: a sequence from text");
    c.output(kSequence, "one frame a character");
    c.param(kText, "what to say").required();
    c.param(kModel, "a model folder (read by nothing; its checksum counts)");
    return c;
  }
  Status configure(const pipeline::Params& params) override {
    text_ = params.get(kText);
    return ok_status();
  }
  Status run(pipeline::Context& ctx) override {
    Sequence s;
    s.frames = Frames(static_cast<Eigen::Index>(text_.size()), 3);
    for (Eigen::Index t = 0; t < s.frames.rows(); ++t) s.frames.row(t).setConstant(static_cast<float>(t));
    s.name = text_;
    ctx.set(kSequence, std::move(s));
    return ok_status();
  }

 private:
  std::string text_;
};

TEST_F(BatchRunnerTest, TextColumnsReachTheNodeThatTakesTextAndCountAsInput) {
  ASSERT_TRUE(registry_.add<TextSourceNode>("source.text_test").ok());
  fs::create_directories(work_ / "model");
  ASSERT_TRUE(write_file_atomically(work_ / "model/weights.npy", "first").ok());
  ASSERT_TRUE(write_file_atomically(work_ / "graph.yaml",
                                    "nodes:\n"
                                    "  - {id: say, type: source.text_test, params: {bundle: model}}\n"
                                    "  - {id: out, type: sink.npy, inputs: {sequence: say.sequence}}\n").ok());
  const fs::path manifest = work_ / "lines.jsonl";
  ASSERT_TRUE(write_file_atomically(manifest,
                                    "{\"id\": \"a\", \"text\": \"kids are talking\", \"output\": \"a.npy\"}\n"
                                    "{\"id\": \"b\", \"text\": \"dogs\", \"output\": \"b.npy\"}\n").ok());
  ASSERT_EQ(run(manifest)->counts.done, 2);
  EXPECT_EQ(read_frames(work_ / "a.npy").rows(), 16);
  EXPECT_EQ(read_frames(work_ / "b.npy").rows(), 4);
  EXPECT_EQ(run(manifest)->counts.skipped, 2);
  // New words for one line: that line is redone.
  ASSERT_TRUE(write_file_atomically(manifest,
                                    "{\"id\": \"a\", \"text\": \"kids are talking\", \"output\": \"a.npy\"}\n"
                                    "{\"id\": \"b\", \"text\": \"cats!\", \"output\": \"b.npy\"}\n").ok());
  StatusOr<BatchSummary> again = run(manifest);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->counts.skipped, 1);
  EXPECT_EQ(again->counts.done, 1);
  EXPECT_EQ(read_frames(work_ / "b.npy").rows(), 5);
  // A changed model that the source reads: every line is redone.
  ASSERT_TRUE(write_file_atomically(work_ / "model/weights.npy", "second").ok());
  EXPECT_EQ(run(manifest)->counts.done, 2);
  EXPECT_EQ(run(manifest)->counts.skipped, 2);
}

TEST_F(BatchRunnerTest, NodeParamColumnsSetAnyParameterPerItem) {
  // Item 1 writes the points layout (T x n x 3) through a column naming the sink's parameter.
  ASSERT_TRUE(run(write_manifest(2, false, ",out.layout", ",points")).ok());
  StatusOr<npy::Array> a = npy::read(work_ / "out/item1.npy");
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->shape.size(), 3u);
}

}  // namespace
}  // namespace exvis::batch
