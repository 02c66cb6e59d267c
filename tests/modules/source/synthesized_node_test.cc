// source.synthesized: a viseme bundle saying phones from an annotation node, or text.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "base/file_util.h"
#include "formats/htk_lab.h"
#include "models/synthetic/corpus.h"
#include "models/viseme/text_to_phones.h"
#include "models/viseme/viseme_bundle.h"
#include "tests/modules/support/graphs.h"
#include "tests/support/test_data.h"
#include "tests/support/synthetic_visemes.h"

namespace exvis::source {
namespace {

namespace fs = std::filesystem;
using testing::linked_registry;
using testing::run_error;
using testing::run_yaml;

using Fixture = testing::VisemeFixture;
const Fixture& fixture() { return testing::viseme_fixture(); }

std::string graph(const std::string& neutral_params, bool with_phones) {
  std::string yaml = "nodes:\n";
  if (with_phones) {
    yaml += "  - id: phones\n    type: annotation.htk_lab\n    params: {path: take.lab}\n";
  }
  yaml += "  - id: neutral\n    type: source.synthesized\n";
  if (with_phones) yaml += "    inputs: {phones: phones.phones}\n";
  yaml += "    params: {bundle: v.visemes" + neutral_params + "}\n";
  return yaml;
}

TEST(SynthesizedNode, SaysTheAnnotationAsTheModelDoes) {
  const Fixture& f = fixture();
  testing::TempDir dir;
  ASSERT_TRUE(viseme::save_viseme_bundle(f.model, dir / "v.visemes").ok());
  const Annotation& phones = f.corpus.takes[2].annotation;
  ASSERT_TRUE(write_file_atomically(dir / "take.lab", *formats::format_htk_lab(phones)).ok());
  pipeline::Registry registry = linked_registry();
  StatusOr<pipeline::Outputs> out =
      run_yaml(dir / "graph.yaml", graph(", frame_rate: 25", true), registry);
  ASSERT_TRUE(out.ok()) << out.status().message();
  const auto face = out->get<Sequence>("neutral.sequence");
  ASSERT_NE(face, nullptr);
  StatusOr<Sequence> direct = viseme::synthesize(f.model, phones, 25.0);
  ASSERT_TRUE(direct.ok());
  EXPECT_EQ(face->frame_rate, 25.0);
  EXPECT_EQ(face->num_frames(), static_cast<int>(std::ceil(phones.segments.back().end * 25 - 1e-9)));
  EXPECT_LT((face->frames - direct->frames).cwiseAbs().maxCoeff(), 1e-3f);  // lab: 100 ns times
  EXPECT_EQ(face->topology.triangles, f.corpus.face.topology.triangles);
  const auto spoken = out->get<Annotation>("neutral.spoken");
  ASSERT_NE(spoken, nullptr);
  EXPECT_EQ(spoken->segments.size(), phones.segments.size());
}

TEST(SynthesizedNode, ErrorsNameTheProblem) {
  const Fixture& f = fixture();
  testing::TempDir dir;
  ASSERT_TRUE(viseme::save_viseme_bundle(f.model, dir / "v.visemes").ok());
  ASSERT_TRUE(write_file_atomically(dir / "take.lab", "0 2000000 sil\n2000000 3000000 xx\n").ok());
  pipeline::Registry registry = linked_registry();
  const std::string unknown = run_error(dir / "graph.yaml", graph("", true), registry);
  EXPECT_NE(unknown.find("segment 1 (0.200-0.300 s): unknown phone 'xx'"), std::string::npos)
      << unknown;
  // The documented fallback: silence.
  StatusOr<pipeline::Outputs> quiet =
      run_yaml(dir / "graph.yaml", graph(", unknown: silence", true), registry);
  ASSERT_TRUE(quiet.ok()) << quiet.status().message();
  EXPECT_EQ(quiet->get<Sequence>("neutral.sequence")->num_frames(), 9);
  const std::string nothing = run_error(dir / "graph.yaml", graph("", false), registry);
  EXPECT_NE(nothing.find("nothing to say: connect inputs.phones or set params.text"),
            std::string::npos)
      << nothing;
  const std::string empty = run_error(dir / "graph.yaml", graph(", text: '  '", false), registry);
  EXPECT_NE(empty.find("params.text: nothing to say: the text is empty"), std::string::npos)
      << empty;
  const std::string missing = run_error(dir / "graph.yaml",
                                        "nodes:\n  - id: n\n    type: source.synthesized\n"
                                        "    params: {bundle: absent.visemes, text: hello}\n",
                                        registry);
  EXPECT_NE(missing.find("absent.visemes/bundle.yaml"), std::string::npos) << missing;
}

TEST(SynthesizedNode, SaysTextThroughEspeak) {
  ASSERT_TRUE(viseme::espeak_available()) << "exvis was built without libespeak-ng";
  const Fixture& f = fixture();
  testing::TempDir dir;
  ASSERT_TRUE(viseme::save_viseme_bundle(f.model, dir / "v.visemes").ok());
  pipeline::Registry registry = linked_registry();
  StatusOr<pipeline::Outputs> out = run_yaml(
      dir / "graph.yaml", graph(", text: 'bob bought a map', wav: voice.wav", false), registry);
  ASSERT_TRUE(out.ok()) << out.status().message();
  const auto spoken = out->get<Annotation>("neutral.spoken");
  const auto face = out->get<Sequence>("neutral.sequence");
  ASSERT_NE(spoken, nullptr);
  ASSERT_NE(face, nullptr);
  std::string labels;
  for (const Segment& s : spoken->segments) {
    if (s.label != "sil") labels += (labels.empty() ? "" : " ") + s.label;
  }
  EXPECT_EQ(labels, "b aa b b ao t ah m ae p");
  StatusOr<std::string> wav = read_file(dir / "voice.wav");
  ASSERT_TRUE(wav.ok());
  ASSERT_GT(wav->size(), 44u);
  EXPECT_EQ(wav->substr(0, 4), "RIFF");
  // The face lasts as long as the voice: 2 bytes a sample at the WAV's rate.
  const double voice_seconds = static_cast<double>(wav->size() - 44) / 2.0 / 22050.0;
  EXPECT_NEAR(face->num_frames() / 30.0, voice_seconds, 1.0 / 30.0 + 1e-6);
}

}  // namespace
}  // namespace exvis::source
