// Viseme bundles: a saved model synthesizes exactly as the one in memory; damage is refused.
#include "models/viseme/viseme_bundle.h"

#include <gtest/gtest.h>

#include <fstream>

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

}  // namespace
}  // namespace exvis::viseme
