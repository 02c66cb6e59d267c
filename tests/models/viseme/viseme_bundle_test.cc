// Viseme bundles: a saved model synthesizes exactly as the one in memory; damage is refused.
#include "models/viseme/viseme_bundle.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include <yaml-cpp/yaml.h>

#include "base/file_util.h"
#include "models/synthetic/corpus.h"
#include "tests/support/test_data.h"
#include "tests/support/synthetic_visemes.h"

namespace exvis::viseme {
namespace {

using Trained = testing::VisemeFixture;
const Trained& trained() { return testing::viseme_fixture(); }

TEST(VisemeBundle, RoundTripSynthesizesIdentically) {
  const Trained& t = trained();
  testing::TempDir dir;
  const auto folder = dir / "neutral.visemes";
  ASSERT_TRUE(save_viseme_bundle(t.model, folder).ok());
  StatusOr<VisemeModel> loaded = load_viseme_bundle(folder);
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_EQ(loaded->classes.size(), t.model.classes.size());
  EXPECT_EQ(loaded->phone_class, t.model.phone_class);
  EXPECT_EQ(loaded->backed_off, t.model.backed_off);
  EXPECT_EQ(loaded->topology.triangles, t.model.topology.triangles);
  const Annotation& phones = t.corpus.takes[3].annotation;
  StatusOr<Sequence> a = synthesize(t.model, phones, 30.0);
  StatusOr<Sequence> b = synthesize(*loaded, phones, 30.0);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->frames, b->frames);
  // Same model, same bytes.
  const auto again = dir / "again.visemes";
  ASSERT_TRUE(save_viseme_bundle(*loaded, again).ok());
  EXPECT_EQ(*read_file(folder / "targets.npy"), *read_file(again / "targets.npy"));
  EXPECT_EQ(*read_file(folder / "bundle.yaml"), *read_file(again / "bundle.yaml"));
}

TEST(VisemeBundle, RefusesOverwriteAndDamage) {
  const Trained& t = trained();
  testing::TempDir dir;
  const auto folder = dir / "v.visemes";
  ASSERT_TRUE(save_viseme_bundle(t.model, folder).ok());
  Status again = save_viseme_bundle(t.model, folder);
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.message().find("exists already"), std::string::npos);
  EXPECT_TRUE(save_viseme_bundle(t.model, folder, /*overwrite=*/true).ok());
  {
    std::fstream f(folder / "dominance.npy", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-3, std::ios::end);
    f.put('\x7f');
  }
  StatusOr<VisemeModel> bad = load_viseme_bundle(folder);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("arrays.dominance: file 'dominance.npy' does not match its "
                                        "sha256"),
            std::string::npos)
      << bad.status().message();
  StatusOr<VisemeModel> missing = load_viseme_bundle(dir / "absent.visemes");
  EXPECT_FALSE(missing.ok());
}

TEST(VisemeBundle, RefusesOtherKindsAndUnknownClasses) {
  const Trained& t = trained();
  testing::TempDir dir;
  const auto folder = dir / "v.visemes";
  ASSERT_TRUE(save_viseme_bundle(t.model, folder).ok());
  const std::string yaml = *read_file(folder / "bundle.yaml");
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string text = yaml;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
  };
  ASSERT_TRUE(write_file_atomically(folder / "bundle.yaml",
                                    replaced("kind: exvis.viseme", "kind: exvis.expression"))
                  .ok());
  StatusOr<VisemeModel> kind = load_viseme_bundle(folder);
  ASSERT_FALSE(kind.ok());
  EXPECT_NE(kind.status().message().find("bundle.yaml:2:7: kind: expected 'exvis.viseme', got "
                                         "'exvis.expression' (is this an expression bundle?)"),
            std::string::npos)
      << kind.status().message();
  ASSERT_TRUE(write_file_atomically(folder / "bundle.yaml", replaced("aa: aa", "aa: nosuch")).ok());
  StatusOr<VisemeModel> cls = load_viseme_bundle(folder);
  ASSERT_FALSE(cls.ok());
  EXPECT_NE(cls.status().message().find("phones.aa: unknown class 'nosuch'"), std::string::npos)
      << cls.status().message();
}

// A bundle.yaml that is not as exvis writes it is refused, naming the key, never half read.
TEST(VisemeBundle, RefusesMalformedFields) {
  const Trained& t = trained();
  testing::TempDir dir;
  const auto folder = dir / "v.visemes";
  ASSERT_TRUE(save_viseme_bundle(t.model, folder).ok());
  const std::string yaml = *read_file(folder / "bundle.yaml");
  auto load_edited = [&](const std::function<void(YAML::Node&)>& edit) {
    YAML::Node doc = YAML::Load(yaml);
    edit(doc);
    YAML::Emitter out;
    out << doc;
    const std::string text = std::string(out.c_str()) + "\n";
    EXPECT_TRUE(write_file_atomically(folder / "bundle.yaml", text).ok());
    StatusOr<VisemeModel> m = load_viseme_bundle(folder);
    return m.ok() ? std::string("loaded") : m.status().message();
  };
  const int classes = static_cast<int>(t.model.classes.size());
  const std::vector<std::pair<std::function<void(YAML::Node&)>, std::string>> cases = {
      {[](YAML::Node& d) { d["shape_model"].remove("total_variance"); },
       "shape_model: missing key 'total_variance'"},
      {[](YAML::Node& d) { d["shape_model"]["total_variance"] = "lots"; },
       "shape_model.total_variance: expected a number"},
      {[](YAML::Node& d) { d["training"]["frames"] = "many"; },
       "training.frames: expected an integer"},
      {[](YAML::Node& d) { d["training"]["rms_error"] = "small"; },
       "training.rms_error: expected a number"},
      {[](YAML::Node& d) {
         YAML::Node shorter(YAML::NodeType::Sequence);
         shorter.push_back(1);
         d["training"]["segments"] = shorter;
       },
       "training.segments: 1 counts, expected " + std::to_string(classes) + " (one per class)"},
      {[](YAML::Node& d) { d["backed_off"] = "th"; }, "backed_off: expected a map"},
      {[](YAML::Node& d) { d["phone_classes"] = "aa"; }, "unknown key 'phone_classes'"},
      {[&](YAML::Node& d) { d["dimensions"]["classes"] = classes + 1; },
       "dimensions.classes: " + std::to_string(classes + 1) +
           " classes, but the classes list has " + std::to_string(classes)},
  };
  for (const auto& [edit, expected] : cases) {
    const std::string message = load_edited(edit);
    EXPECT_NE(message.find(expected), std::string::npos) << expected << "\n" << message;
    EXPECT_EQ(message.rfind((folder / "bundle.yaml").string(), 0), 0u) << message;
  }
  EXPECT_EQ(load_edited([](YAML::Node&) {}), "loaded");
}

}  // namespace
}  // namespace exvis::viseme
