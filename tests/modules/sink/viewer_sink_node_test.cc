// Tests of sink.viewer: the page for a pipeline's result, with a bundle's figures when given.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "base/npy.h"
#include "base/sequence.h"
#include "formats/npy_sequence.h"
#include "models/bundle/bundle.h"
#include "models/expression/expression_model.h"
#include "models/synthetic/corpus.h"
#include "tests/modules/support/graphs.h"
#include "tests/support/synthetic_models.h"
#include "tests/support/page_data.h"
#include "tests/support/test_data.h"

namespace exvis::sink {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json page_data(const fs::path& page) {
  StatusOr<std::string> html = read_file(page);
  EXPECT_TRUE(html.ok());
  return testing::page_data(html.ok() ? *html : std::string());
}

// The held-out sentence of the test support's happy model as .npy files, and its bundle.
struct Fixture {
  testing::TempDir dir;
  Fixture() {
    const testing::HappyModel& h = testing::happy_model();
    const synthetic::Corpus* c = &h.corpus;
    bundle::Bundle b;
    b.model = h.model;
    b.topology = c->face.topology;
    b.default_mode = expression::TransformMode::kLevel;
    EXPECT_TRUE(bundle::save_bundle(b, dir / "happy.bundle").ok());
    EXPECT_TRUE(formats::write_npy_sequence(dir / "neutral.npy", c->takes[6].sequence.frames).ok());
    EXPECT_TRUE(formats::write_npy_sequence(dir / "real.npy", c->takes[7].sequence.frames).ok());
    frames = c->takes[6].sequence.frames.rows();
  }
  Eigen::Index frames = 0;
};

const std::string kGraph =
    "nodes:\n"
    "  - {id: neutral, type: source.npy, params: {path: neutral.npy, frame_rate: 30}}\n"
    "  - {id: real, type: source.npy, params: {path: real.npy, frame_rate: 30}}\n"
    "  - id: happy\n"
    "    type: transform.expression\n"
    "    inputs: {sequence: neutral.sequence}\n"
    "    params: {bundle: happy.bundle}\n"
    "  - id: page\n"
    "    type: sink.viewer\n"
    "    inputs: {sequence: happy.sequence, neutral: neutral.sequence, expressive: real.sequence,"
    " model: happy.bundle}\n"
    "    params: {path: out/happy.html, title: s04 happy}\n";

TEST(ViewerSink, PagePlaysTheTakesWithTheBundlesFigures) {
  Fixture f;
  pipeline::Registry registry = testing::linked_registry();
  StatusOr<pipeline::Outputs> outputs = testing::run_yaml(f.dir / "graph.yaml", kGraph, registry);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  EXPECT_EQ(*outputs->get<fs::path>("page.file"), f.dir / "out" / "happy.html");
  const json data = page_data(f.dir / "out" / "happy.html");
  EXPECT_EQ(data["title"], "s04 happy");
  ASSERT_EQ(data["mesh"]["tracks"].size(), 3u);
  EXPECT_EQ(data["mesh"]["tracks"][0]["frames"].get<Eigen::Index>(), f.frames);
  EXPECT_FALSE(data["mesh"]["triangles"].is_null());  // the bundle's topology (npy has none)
  ASSERT_TRUE(data.contains("figures"));
  EXPECT_EQ(data["figures"]["expression"], "happy");
  ASSERT_EQ(data["figures"]["trajectories"].size(), 3u);
  EXPECT_EQ(data["figures"]["trajectories"][0]["role"], "neutral");
  EXPECT_EQ(data["figures"]["trajectories"][1]["role"], "transformed");
  EXPECT_EQ(data["figures"]["trajectories"][2]["role"], "expressive");
}

TEST(ViewerSink, WithoutBundleOrNeutralShowsTheSequenceAlone) {
  Fixture f;
  pipeline::Registry registry = testing::linked_registry();
  const std::string graph =
      "nodes:\n"
      "  - {id: take, type: source.npy, params: {path: neutral.npy, frame_rate: 25}}\n"
      "  - {id: page, type: sink.viewer, inputs: {sequence: take.sequence},"
      " params: {path: take.html, axes: camera}}\n";
  StatusOr<pipeline::Outputs> outputs = testing::run_yaml(f.dir / "graph.yaml", graph, registry);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  const json data = page_data(f.dir / "take.html");
  EXPECT_EQ(data["mesh"]["tracks"].size(), 1u);
  EXPECT_EQ(data["frame_rate"], 25.0);
  EXPECT_EQ(data["camera_coordinates"], true);
  EXPECT_TRUE(data["mesh"]["triangles"].is_null());  // points
  EXPECT_FALSE(data.contains("figures"));
}

TEST(ViewerSink, BadModelAndAxesAreNamed) {
  Fixture f;
  pipeline::Registry registry = testing::linked_registry();
  std::string graph = kGraph;
  graph.replace(graph.find(" model: happy.bundle"), 20, " model: happy.sequence");
  const std::string wrong = testing::run_error(f.dir / "graph.yaml", graph, registry);
  EXPECT_NE(wrong.find("expression_bundle"), std::string::npos) << wrong;
  const std::string axes = testing::run_error(
      f.dir / "graph.yaml",
      "nodes:\n  - {id: take, type: source.npy, params: {path: neutral.npy}}\n"
      "  - {id: page, type: sink.viewer, inputs: {sequence: take.sequence},"
      " params: {path: t.html, axes: sideways}}\n",
      registry);
  EXPECT_NE(axes.find("sideways"), std::string::npos) << axes;
  EXPECT_FALSE(fs::exists(f.dir / "t.html"));
  EXPECT_FALSE(fs::exists(f.dir / "out"));
}

}  // namespace
}  // namespace exvis::sink
