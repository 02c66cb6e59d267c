// Tests of `exvis run | validate | nodes` and of the example pipelines in configs/, through the
// exvis program as users call it (from the repository root).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <regex>
#include <string>

#include "base/file_util.h"
#include "pipeline/describe.h"
#include "tests/support/gltf_check.h"
#include "tests/modules/support/graphs.h"
#include "tests/support/test_data.h"

namespace exvis::cli {
namespace {

namespace fs = std::filesystem;
using exvis::testing::shell_quote;

struct Result {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs `exvis <arguments>` in the repository root.
Result exvis(const std::string& arguments, const fs::path& scratch) {
  const fs::path out = scratch / "stdout.txt";
  const fs::path err = scratch / "stderr.txt";
  const std::string command = "cd " + shell_quote(EXVIS_SOURCE_DIR) + " && " +
                              shell_quote(EXVIS_BINARY) + " " + arguments + " > " +
                              shell_quote(out.string()) + " 2> " + shell_quote(err.string());
  const int status = std::system(command.c_str());
  Result result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = read_file(out).ok() ? *read_file(out) : "";
  result.err = read_file(err).ok() ? *read_file(err) : "";
  fs::remove(out);
  fs::remove(err);
  return result;
}

std::string quoted(const fs::path& path) { return shell_quote(path.string()); }

TEST(NodesCommand, ListsEveryNodeAsDescribeNodesDoes) {
  exvis::testing::TempDir dir;
  const Result all = exvis("nodes", dir.path());
  ASSERT_EQ(all.exit_code, 0) << all.err;
  pipeline::Registry registry = exvis::testing::linked_registry();
  EXPECT_EQ(all.out, pipeline::describe_nodes(registry));
  for (const char* type : {"annotation.htk_lab", "annotation.textgrid", "align.dtw", "sink.gltf",
                           "sink.npy", "source.npy", "source.obj_sequence", "source.openface_csv",
                           "transform.expression"}) {
    EXPECT_NE(all.out.find(std::string(type) + ": "), std::string::npos) << type;
  }

  const Result one = exvis("nodes align.dtw", dir.path());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.out, pipeline::describe_node(*registry.find("align.dtw")));
  EXPECT_NE(one.out.find("  inputs:\n    reference  sequence"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("    path      warping_path"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("    band      double in [0, 1], default 0"), std::string::npos) << one.out;

  const Result unknown = exvis("nodes align.dwt", dir.path());
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_EQ(unknown.out, "");
  EXPECT_EQ(unknown.err, "exvis: unknown node type 'align.dwt' (known: " + registry.known_types() +
                             ")\n");
}

TEST(NodesCommand, PluginNodesAreListedWithTheirOrigin) {
  exvis::testing::TempDir dir;
  const Result result =
      exvis("nodes example.scale --plugin " + shell_quote(EXVIS_EXAMPLE_PLUGIN), dir.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out.rfind("example.scale: multiplies a number by a positive factor\n"
                             "  from plugin '" + std::string(EXVIS_EXAMPLE_PLUGIN) + "'\n", 0),
            0u)
      << result.out;
  const Result missing = exvis("nodes --plugin " + quoted(dir / "none.so"), dir.path());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find((dir / "none.so").string()), std::string::npos) << missing.err;
}

TEST(Commands, HelpDescribesTheOptions) {
  exvis::testing::TempDir dir;
  for (const char* command : {"run", "validate"}) {
    const Result help = exvis(std::string(command) + " --help", dir.path());
    EXPECT_EQ(help.exit_code, 0) << command;
    EXPECT_NE(help.out.find("--set"), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("NODE.PARAM=VALUE"), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("--plugin"), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("Example"), std::string::npos) << help.out;
  }
  const Result top = exvis("--help", dir.path());
  EXPECT_NE(top.out.find("run"), std::string::npos);
  EXPECT_NE(top.out.find("validate"), std::string::npos);
  EXPECT_NE(top.out.find("nodes"), std::string::npos);
}

// Every pipeline in configs/ validates as it is (dub_happy.yaml with a bundle it can load).
class ConfigsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new exvis::testing::TempDir();
    if (!exvis::testing::shared_data_dir()) return;
    const Result train = exvis("train configs/ravdess_actor01.yaml -e happy -o " +
                                   quoted(dir_->path() / "happy.bundle"),
                               dir_->path());
    train_log_ = train.out + train.err;
    trained_ = train.exit_code == 0;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path bundle() { return dir_->path() / "happy.bundle"; }

  static exvis::testing::TempDir* dir_;
  static bool trained_;
  static std::string train_log_;
};

exvis::testing::TempDir* ConfigsTest::dir_ = nullptr;
bool ConfigsTest::trained_ = false;
std::string ConfigsTest::train_log_;

TEST_F(ConfigsTest, EveryPipelineValidates) {
  exvis::testing::TempDir dir;
  int pipelines = 0;
  bool dub_skipped = false;
  // A viseme model and a happy bundle from the built-in corpus, made once by `exvis say`.
  auto builtin_bundles = [&, made = false]() mutable {
    if (made) return;
    const Result say = exvis("say hello -e happy --no-page -o " + quoted(dir.path() / "s.glb") +
                                 " --save-viseme-model " + quoted(dir.path() / "v.visemes") +
                                 " --save-expressions " + quoted(dir.path() / "b"),
                             dir.path());
    ASSERT_EQ(say.exit_code, 0) << say.err;
    made = true;
  };
  for (const auto& entry : fs::directory_iterator(fs::path(EXVIS_SOURCE_DIR) / "configs")) {
    if (entry.path().extension() != ".yaml") continue;
    StatusOr<std::string> text = read_file(entry.path());
    ASSERT_TRUE(text.ok());
    if (text->find("\nnodes:") == std::string::npos) continue;  // a corpus manifest
    ++pipelines;
    const std::string name = "configs/" + entry.path().filename().string();
    std::string arguments = "validate " + name;
    if (name == "configs/dub_happy.yaml") {
      // Its bundle is made by `exvis train`; validation loads it, so give it one (or none).
      if (!exvis::testing::shared_data_dir()) {
        dub_skipped = true;
        continue;
      }
      ASSERT_TRUE(trained_) << train_log_;
      arguments += " --set happy.bundle=" + quoted(bundle());
    }
    if (name == "configs/say_happy.yaml") {
      builtin_bundles();
      arguments += " --set neutral.bundle=" + quoted(dir.path() / "v.visemes") +
                   " --set happy.bundle=" + quoted(dir.path() / "b" / "happy.bundle");
    }
    if (name == "configs/batch_dub.yaml") {
      // A batch graph: the manifest gives each line's input, bundle and output.
      builtin_bundles();
      arguments += " --set neutral.path=" + quoted(dir.path() / "take.npy") +
                   " --set happy.bundle=" + quoted(dir.path() / "b" / "happy.bundle") +
                   " --set glb.path=" + quoted(dir.path() / "out.glb");
    }
    const Result result = exvis(arguments, dir.path());
    EXPECT_EQ(result.exit_code, 0) << name << ": " << result.err;
    EXPECT_EQ(result.out.rfind("ok: " + name + ", ", 0), 0u) << result.out;
    EXPECT_EQ(result.err, "") << name;
  }
  EXPECT_GE(pipelines, 3);

  const Result order = exvis("validate configs/align_happy.yaml", dir.path());
  EXPECT_EQ(order.out,
            "ok: configs/align_happy.yaml, 5 nodes in execution order:\n"
            "  1. neutral  source.openface_csv\n"
            "  2. happy    source.openface_csv\n"
            "  3. align    align.dtw\n"
            "  4. glb      sink.gltf\n"
            "  5. npy      sink.npy\n");
  if (dub_skipped) {
    GTEST_SKIP() << "configs/dub_happy.yaml needs a bundle trained on the shared data: "
                 << exvis::testing::missing_data_message();
  }
}

TEST_F(ConfigsTest, ValidateReportsEveryErrorWithItsPlace) {
  exvis::testing::TempDir dir;
  Result result = exvis("validate configs/openface_to_glb.yaml --set glb.position_scale=-1 "
                        "--set take.min_confidence=2",
                        dir.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.out, "");
  EXPECT_EQ(result.err,
            "exvis: --set 'take.min_confidence=2': expected a number in [0, 1], got 2\n"
            "--set 'glb.position_scale=-1': expected a number > 0, got -1\n");
  // A missing bundle is found by validation too (transform.expression loads it in configure).
  result = exvis("validate configs/dub_happy.yaml --set happy.bundle=" + quoted(dir / "no.bundle"),
                 dir.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err, "exvis: configs/dub_happy.yaml:16:5: node 'happy' (transform.expression): "
                        "no bundle at '" + (dir / "no.bundle").string() +
                        "' (expected a folder with bundle.yaml)\n");
  result = exvis("validate " + quoted(dir / "absent.yaml"), dir.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find((dir / "absent.yaml").string()), std::string::npos) << result.err;
}

TEST_F(ConfigsTest, OpenFaceToGlbRunsAndOverridesApply) {
  if (!exvis::testing::shared_data_dir()) GTEST_SKIP() << exvis::testing::missing_data_message();
  exvis::testing::TempDir dir;
  const fs::path morph = dir / "morph.glb";
  Result result = exvis("run configs/openface_to_glb.yaml --set glb.path=" + quoted(morph), dir.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out, "wrote " + morph.string() + "\n");
  // One progress line a node, with its time, then the total.
  EXPECT_TRUE(std::regex_search(
      result.err, std::regex("^\\[1/2\\] take \\(source\\.openface_csv\\) \\.\\.\\. [0-9.]+ s\n"
                             "\\[2/2\\] glb \\(sink\\.gltf\\) \\.\\.\\. [0-9.]+ s\n"
                             "done: 2 nodes in [0-9.]+ s\n$")))
      << result.err;

  // --set changes the mode (baked: one target per frame after the first) and the path.
  const fs::path baked = dir / "sub" / "baked.glb";
  result = exvis("run configs/openface_to_glb.yaml --set glb.mode=baked -s glb.path=" + quoted(baked),
                 dir.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  exvis::testing::expect_valid_gltf({morph, baked}, dir.path());
  const exvis::testing::GlbAnimation a = exvis::testing::read_glb_animation(morph);
  const exvis::testing::GlbAnimation b = exvis::testing::read_glb_animation(baked);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_EQ(b.targets, static_cast<int>(b.frames.rows()) - 1);
  EXPECT_LT(a.targets, b.targets);
  EXPECT_EQ(a.frames.rows(), b.frames.rows());
  EXPECT_LT((a.frames - b.frames).cwiseAbs().maxCoeff(), 2e-5);  // m: both show the take
  // The two requested files and nothing else (no temporaries) are in the scratch folder.
  EXPECT_EQ(exvis::testing::folder_entries(dir.path()), (std::vector<std::string>{"morph.glb", "sub"}));
}

TEST_F(ConfigsTest, FailedRunNamesTheNodeAndWritesNothing) {
  exvis::testing::TempDir dir;
  const fs::path out = dir / "out.glb";
  const Result result = exvis("run configs/openface_to_glb.yaml --set take.path=" +
                                  quoted(dir / "missing.csv") + " --set glb.path=" + quoted(out),
                              dir.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.out, "");
  EXPECT_TRUE(std::regex_search(
      result.err,
      std::regex("^\\[1/2\\] take \\(source\\.openface_csv\\) \\.\\.\\. failed after [0-9.]+ s\n")))
      << result.err;
  EXPECT_NE(result.err.find("exvis: configs/openface_to_glb.yaml:10:5: node 'take' "
                            "(source.openface_csv): no such file '" +
                            (dir / "missing.csv").string() + "'\n"),
            std::string::npos)
      << result.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(exvis::testing::folder_entries(dir.path()).empty());
}

TEST_F(ConfigsTest, DubHappyRunsWithATrainedBundle) {
  if (!exvis::testing::shared_data_dir()) GTEST_SKIP() << exvis::testing::missing_data_message();
  ASSERT_TRUE(trained_) << train_log_;
  exvis::testing::TempDir dir;
  const Result result = exvis("run configs/dub_happy.yaml --set happy.bundle=" + quoted(bundle()) +
                                  " --set glb.path=" + quoted(dir / "happy.glb") +
                                  " --set neutral_glb.path=" + quoted(dir / "neutral.glb"),
                              dir.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("wrote " + (dir / "happy.glb").string() + "\n"), std::string::npos);
  EXPECT_NE(result.out.find("wrote " + (dir / "neutral.glb").string() + "\n"), std::string::npos);
  EXPECT_NE(result.err.find("(transform.expression) ... "), std::string::npos) << result.err;
  exvis::testing::expect_valid_gltf({dir / "happy.glb", dir / "neutral.glb"}, dir.path());
  const exvis::testing::GlbAnimation happy = exvis::testing::read_glb_animation(dir / "happy.glb");
  const exvis::testing::GlbAnimation neutral = exvis::testing::read_glb_animation(dir / "neutral.glb");
  ASSERT_EQ(happy.frames.rows(), neutral.frames.rows());
  EXPECT_GT((happy.frames - neutral.frames).cwiseAbs().maxCoeff(), 1e-3);  // m: the face changed
}

TEST_F(ConfigsTest, AlignHappyRuns) {
  if (!exvis::testing::shared_data_dir()) GTEST_SKIP() << exvis::testing::missing_data_message();
  exvis::testing::TempDir dir;
  const Result result = exvis("run configs/align_happy.yaml --set glb.path=" + quoted(dir / "a.glb") +
                                  " --set npy.path=" + quoted(dir / "a.npy") + " --set align.band=0.1",
                              dir.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  StatusOr<npy::Array> frames = npy::read(dir / "a.npy");
  ASSERT_TRUE(frames.ok()) << frames.status().message();
  EXPECT_EQ(frames->shape, (std::vector<int64_t>{98, 68, 3}));  // the neutral take's 98 frames
  exvis::testing::expect_valid_gltf({dir / "a.glb"}, dir.path());
}

}  // namespace
}  // namespace exvis::cli
