// Bundles: round trip, determinism, and refusal of every kind of damage with a clear message.
#include "models/bundle/bundle.h"

#include <fstream>

#include <gtest/gtest.h>

#include "base/file_util.h"
#include "tests/support/generated_faces.h"
#include "tests/support/test_data.h"

namespace exvis::bundle {
namespace {

namespace fs = std::filesystem;

struct Trained {
  testing::GeneratedCorpus corpus{4};
  Bundle bundle;
  Trained() {
    std::vector<expression::TrainingPair> pairs;
    for (size_t i = 0; i < 3; ++i) {
      pairs.push_back({&corpus.neutral[i], &corpus.expressive[i], corpus.names[i]});
    }
    expression::TrainingOptions options;
    options.pca.components = 4;
    StatusOr<expression::ExpressionModel> model =
        expression::train_expression_model(pairs, "happy", options);
    EXPECT_TRUE(model.ok()) << model.status().message();
    bundle.model = std::move(*model);
    bundle.default_mode = expression::TransformMode::kLevelDyn;
    bundle.provenance.options = options;
    bundle.provenance.date = "2026-01-01T00:00:00Z";
    for (size_t i = 0; i < 3; ++i) {
      bundle.provenance.pairs.push_back({corpus.names[i], {"n.csv", "00"}, {"e.csv", "11"}, {}});
    }
    bundle.topology.triangles.resize(2, 3);
    bundle.topology.triangles << 0, 1, 2, 2, 3, 4;
  }
};

std::string slurp(const fs::path& p) { return *read_file(p); }

TEST(Bundle, RoundTripTransformsExactlyLikeTheModelInMemory) {
  Trained t;
  testing::TempDir dir;
  const fs::path folder = dir / "happy.bundle";
  ASSERT_TRUE(save_bundle(t.bundle, folder).ok());
  StatusOr<Bundle> loaded = load_bundle(folder);
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_EQ(loaded->model.expression, "happy");
  EXPECT_EQ(loaded->default_mode, expression::TransformMode::kLevelDyn);
  EXPECT_EQ(loaded->topology.triangles, t.bundle.topology.triangles);
  EXPECT_EQ(loaded->model.flips, t.bundle.model.flips);
  EXPECT_EQ(loaded->provenance.pairs.size(), 3u);
  for (expression::TransformMode mode : expression::all_transform_modes()) {
    StatusOr<Frames> a = expression::transform_frames(t.bundle.model, t.corpus.neutral[3], mode);
    StatusOr<Frames> b = expression::transform_frames(loaded->model, t.corpus.neutral[3], mode);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(*a, *b) << expression::transform_mode_name(mode);
  }
  EXPECT_NE(describe_bundle(*loaded).find("expression      happy"), std::string::npos);
}

TEST(Bundle, SameModelGivesByteIdenticalFiles) {
  Trained t;
  testing::TempDir dir;
  ASSERT_TRUE(save_bundle(t.bundle, dir / "a.bundle").ok());
  ASSERT_TRUE(save_bundle(t.bundle, dir / "b.bundle").ok());
  for (const auto& entry : fs::directory_iterator(dir / "a.bundle")) {
    EXPECT_EQ(slurp(entry.path()), slurp(dir / "b.bundle" / entry.path().filename()))
        << entry.path().filename();
  }
}

TEST(Bundle, NeverOverwritesUnlessAsked) {
  Trained t;
  testing::TempDir dir;
  const fs::path folder = dir / "happy.bundle";
  ASSERT_TRUE(save_bundle(t.bundle, folder).ok());
  const std::string before = slurp(folder / "bundle.yaml");
  t.bundle.model.expression = "sad";
  Status again = save_bundle(t.bundle, folder);
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.message(), "'" + folder.string() + "' exists already; not overwriting it (use --force)");
  EXPECT_EQ(slurp(folder / "bundle.yaml"), before);
  SaveOptions overwrite;
  overwrite.overwrite = true;
  ASSERT_TRUE(save_bundle(t.bundle, folder, overwrite).ok());
  EXPECT_EQ(load_bundle(folder)->model.expression, "sad");
  // Nothing but the bundle is left in the folder: no temporaries.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(Bundle, FailedSaveLeavesNothing) {
  Trained t;
  t.bundle.model.weights.resize(2);  // inconsistent model
  testing::TempDir dir;
  Status s = save_bundle(t.bundle, dir / "bad.bundle");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "the 'happy' model is incomplete: 4 shape components, W 4x4, 2 weights");
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

class Damaged : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = dir_ / "happy.bundle";
    ASSERT_TRUE(save_bundle(trained_.bundle, folder_).ok());
    yaml_ = folder_ / "bundle.yaml";
  }
  std::string load_error() {
    StatusOr<Bundle> b = load_bundle(folder_);
    return b.ok() ? "loaded" : b.status().message();
  }
  void replace_in_yaml(const std::string& from, const std::string& to) {
    std::string text = slurp(yaml_);
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    ASSERT_TRUE(write_file_atomically(yaml_, text).ok());
  }
  Trained trained_;
  testing::TempDir dir_;
  fs::path folder_, yaml_;
};

TEST_F(Damaged, FlippedByteInAnArray) {
  std::string bytes = slurp(folder_ / "ica_unmixing.npy");
  bytes[bytes.size() - 3] ^= 0x20;
  ASSERT_TRUE(write_file_atomically(folder_ / "ica_unmixing.npy", bytes).ok());
  EXPECT_EQ(load_error(), yaml_.string() + ": arrays.ica_unmixing: file 'ica_unmixing.npy' does not "
                                           "match its sha256 (corrupted or replaced)");
}

TEST_F(Damaged, TruncatedArray) {
  std::string bytes = slurp(folder_ / "shape_components.npy");
  ASSERT_TRUE(write_file_atomically(folder_ / "shape_components.npy", bytes.substr(0, 100)).ok());
  EXPECT_NE(load_error().find("arrays.shape_components: file 'shape_components.npy' does not match its sha256"),
            std::string::npos);
}

TEST_F(Damaged, MissingArray) {
  fs::remove(folder_ / "ica_mixing.npy");
  EXPECT_EQ(load_error(), yaml_.string() + ": arrays.ica_mixing: cannot read 'ica_mixing.npy': no such file '" +
                              (folder_ / "ica_mixing.npy").string() + "'");
}

TEST_F(Damaged, ShapeChangedInYaml) {
  replace_in_yaml("components: 4}", "components: 5}");
  EXPECT_EQ(load_error(), yaml_.string() + ": arrays.shape_components: file 'shape_components.npy' is 4x60, "
                                           "expected 5x60");
}

TEST_F(Damaged, DeclaredShapeDisagrees) {
  replace_in_yaml("file: ica_origin.npy, dtype: <f8, shape: [4]", "file: ica_origin.npy, dtype: <f8, shape: [3]");
  EXPECT_NE(load_error().find("arrays.ica_origin.shape: declared 3, expected 4 from the dimensions"),
            std::string::npos)
      << load_error();
}

TEST_F(Damaged, UnknownSchemaVersion) {
  replace_in_yaml("schema_version: 1", "schema_version: 7");
  EXPECT_EQ(load_error(), yaml_.string() + ":1:17: schema_version: schema version 7 is not supported, this "
                                           "exvis reads version 1");
}

TEST_F(Damaged, WrongNumberOfWeights) {
  std::string text = slurp(yaml_);
  const size_t at = text.find("weights: [");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 10, "1.5, ");
  ASSERT_TRUE(write_file_atomically(yaml_, text).ok());
  EXPECT_NE(load_error().find("signatures.weights: 5 values, expected 4 (one per component)"),
            std::string::npos)
      << load_error();
}

TEST_F(Damaged, TruncatedYaml) {
  const std::string text = slurp(yaml_);
  ASSERT_TRUE(write_file_atomically(yaml_, text.substr(0, text.size() / 2)).ok());
  EXPECT_NE(load_error(), "loaded");
}

TEST(Bundle, SequenceOfAnotherSizeIsRefused) {
  Trained t;
  Sequence s;
  s.frames = Frames::Zero(5, 204);
  s.name = "take.csv";
  EXPECT_EQ(check_compatible(t.bundle, "happy.bundle", s).message(),
            "happy.bundle: the shape model has 60 values per frame (20 points), the sequence "
            "'take.csv' has 204");
}

TEST(Bundle, SharedShapeModelIsReferencedAndChecked) {
  Trained t;
  testing::TempDir dir;
  SaveOptions options;
  options.shared_shape = dir / "face.shape";
  ASSERT_TRUE(save_bundle(t.bundle, dir / "happy.bundle", options).ok());
  EXPECT_FALSE(fs::exists(dir / "happy.bundle" / "shape_components.npy"));
  StatusOr<Bundle> loaded = load_bundle(dir / "happy.bundle");
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_EQ(loaded->model.shape.components, t.bundle.model.shape.components);
  // Relocatable: move both folders together.
  fs::rename(dir.path(), dir.path().string() + "_moved");
  fs::create_directories(dir.path());
  StatusOr<Bundle> moved = load_bundle(dir.path().string() + "_moved/happy.bundle");
  EXPECT_TRUE(moved.ok()) << moved.status().message();
  fs::remove_all(dir.path().string() + "_moved");
}

}  // namespace
}  // namespace exvis::bundle
