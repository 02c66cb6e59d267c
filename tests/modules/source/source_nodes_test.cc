// Tests of the source nodes: real OpenFace takes (raw and with head pose removed), OBJ
// sequences, .npy arrays, and the messages for bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "base/file_util.h"
#include "base/npy.h"
#include "base/sequence.h"
#include "formats/npy_sequence.h"
#include "formats/obj.h"
#include "formats/openface_csv.h"
#include "formats/rigid_align.h"
#include "tests/modules/support/graphs.h"
#include "tests/support/test_data.h"

namespace exvis::source {
namespace {

namespace fs = std::filesystem;
using testing::linked_registry;
using testing::run_error;
using testing::run_yaml;

std::string one_node(const std::string& type, const std::string& params) {
  return "nodes:\n  - id: src\n    type: " + type + "\n    params: {" + params + "}\n";
}

// An OpenFace-like CSV of `rows` frames: frame, timestamp, confidence, X_0..Z_67 (mm), with the
// given confidence per row; `drop_column` leaves one landmark column out.
std::string openface_csv(int rows, const std::vector<double>& confidence,
                         const std::string& drop_column = "") {
  std::string text = "frame, timestamp, confidence";
  for (char axis : {'X', 'Y', 'Z'}) {
    for (int i = 0; i < 68; ++i) {
      const std::string name = std::string(1, axis) + "_" + std::to_string(i);
      if (name != drop_column) text += ", " + name;
    }
  }
  text += "\n";
  for (int r = 0; r < rows; ++r) {
    text += std::to_string(r + 1) + ", " + std::to_string(r / 30.0) + ", " +
            std::to_string(confidence[static_cast<size_t>(r)]);
    for (char axis : {'X', 'Y', 'Z'}) {
      for (int i = 0; i < 68; ++i) {
        const std::string name = std::string(1, axis) + "_" + std::to_string(i);
        if (name == drop_column) continue;
        const double base = axis == 'X' ? 3.0 * (i % 17) : axis == 'Y' ? 4.0 * (i / 17) : 500.0;
        text += ", " + std::to_string(base + 0.1 * r);
      }
    }
    text += "\n";
  }
  return text;
}

TEST(SourceNodes, Contracts) {
  pipeline::Registry registry = linked_registry();
  for (const char* type : {"source.openface_csv", "source.obj_sequence", "source.npy"}) {
    const pipeline::NodeInfo* info = registry.find(type);
    ASSERT_NE(info, nullptr) << type;
    EXPECT_TRUE(info->contract.inputs().empty()) << type;
    ASSERT_EQ(info->contract.outputs().size(), 1u) << type;
    EXPECT_EQ(info->contract.outputs()[0].name, "sequence") << type;
    EXPECT_EQ(info->contract.outputs()[0].type.name, "sequence") << type;
    const int path = info->contract.find_param("path");
    ASSERT_GE(path, 0) << type;
    EXPECT_TRUE(info->contract.params()[static_cast<size_t>(path)].required) << type;
  }
  const pipeline::Contract& openface = registry.find("source.openface_csv")->contract;
  EXPECT_EQ(openface.params()[static_cast<size_t>(openface.find_param("align"))].summary(),
            "bool, default false");
  EXPECT_EQ(openface.params()[static_cast<size_t>(openface.find_param("min_confidence"))].summary(),
            "double in [0, 1], default 0");
  const pipeline::Contract& obj = registry.find("source.obj_sequence")->contract;
  EXPECT_EQ(obj.params()[static_cast<size_t>(obj.find_param("frame_rate"))].summary(),
            "double > 0, required");
}

// A source whose output is preset (a batch runner that already has the take) does no work:
// the file is not even opened.
TEST(SourceNodes, PresetOutputsAreKeptAndNothingIsRead) {
  testing::TempDir dir;
  pipeline::Registry registry = linked_registry();
  for (const std::string type : {"source.openface_csv", "source.npy", "source.obj_sequence"}) {
    const std::string params =
        type == "source.openface_csv" ? "path: missing.csv" : "path: missing, frame_rate: 30";
    StatusOr<pipeline::Graph> graph =
        testing::load_yaml(dir / "graph.yaml", one_node(type, params), registry);
    ASSERT_TRUE(graph.ok()) << graph.status().message();
    Sequence preset;
    preset.frames = Frames::Constant(3, 6, 1.5f);
    preset.name = "preset";
    pipeline::RunOptions options;
    options.preset["src.sequence"] = pipeline::Packet::of(preset);
    const Sequence* given = options.preset["src.sequence"].get_if<Sequence>();
    StatusOr<pipeline::Outputs> outputs = pipeline::run_graph(*graph, options);
    ASSERT_TRUE(outputs.ok()) << type << ": " << outputs.status().message();
    EXPECT_EQ(outputs->get<Sequence>("src.sequence").get(), given) << type;  // shared, not copied
  }
}

// A real RAVDESS take: read as the formats reader reads it; with align, head pose is gone.
TEST(OpenFaceCsvSource, RealTakeRawAndAligned) {
  const auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << testing::missing_data_message();
  const fs::path csv = *data / "ravdess" / "actor01" / "01-01-01-01-01-01-01.csv";
  testing::TempDir dir;
  pipeline::Registry registry = linked_registry();
  const std::string yaml =
      "nodes:\n"
      "  - {id: raw, type: source.openface_csv, params: {path: " + csv.string() + "}}\n"
      "  - {id: still, type: source.openface_csv, params: {path: " + csv.string() +
      ", align: true, min_confidence: 0.9}}\n";
  StatusOr<pipeline::Outputs> outputs = run_yaml(dir / "graph.yaml", yaml, registry);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  const auto raw = outputs->get<Sequence>("raw.sequence");
  const auto still = outputs->get<Sequence>("still.sequence");
  ASSERT_NE(raw, nullptr);
  ASSERT_NE(still, nullptr);

  StatusOr<formats::OpenFaceTake> direct = formats::read_openface_csv(csv);
  ASSERT_TRUE(direct.ok());
  EXPECT_EQ(raw->frames, direct->sequence.frames);
  EXPECT_EQ(raw->num_frames(), 98);  // 99 lines, one header
  EXPECT_EQ(raw->num_points(), 68);
  EXPECT_NEAR(raw->frame_rate, 29.97, 0.01);
  EXPECT_TRUE(raw->topology.empty());
  ASSERT_EQ(still->num_frames(), raw->num_frames());
  EXPECT_EQ(still->frame_rate, raw->frame_rate);

  // Rigid: every distance between two landmarks of a frame is kept.
  auto point = [](const Sequence& s, int t, int i) {
    return Eigen::Vector3f(s.frames(t, 3 * i), s.frames(t, 3 * i + 1), s.frames(t, 3 * i + 2));
  };
  double raw_spread = 0.0, still_spread = 0.0;
  const Eigen::Vector3f raw_nose0 = point(*raw, 0, 30);
  const Eigen::Vector3f still_nose0 = point(*still, 0, 30);
  for (int t = 0; t < raw->num_frames(); ++t) {
    for (auto [a, b] : {std::pair{0, 16}, std::pair{36, 45}, std::pair{48, 54}, std::pair{8, 27}}) {
      EXPECT_NEAR((point(*raw, t, a) - point(*raw, t, b)).norm(),
                  (point(*still, t, a) - point(*still, t, b)).norm(), 1e-3)
          << "frame " << t;
    }
    // The stable points' centroid is at 0 in every aligned frame (the fit's translation).
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    for (int i : formats::kOpenFaceStablePoints) centroid += point(*still, t, i);
    EXPECT_LT((centroid / static_cast<float>(formats::kOpenFaceStablePoints.size())).norm(), 1e-3)
        << "frame " << t;
    raw_spread = std::max(raw_spread, static_cast<double>((point(*raw, t, 30) - raw_nose0).norm()));
    still_spread =
        std::max(still_spread, static_cast<double>((point(*still, t, 30) - still_nose0).norm()));
  }
  // The nose tip moves with the head in the raw take, barely once head pose is removed.
  // (This take: 54 mm raw, 2.6 mm aligned, which is the nose following the upper lip.)
  EXPECT_GT(raw_spread, 20.0);  // mm
  EXPECT_LT(still_spread, 4.0);  // mm
}

TEST(OpenFaceCsvSource, LowConfidenceFramesAreRefusedDroppedOrKept) {
  testing::TempDir dir;
  ASSERT_TRUE(write_file_atomically(dir / "take.csv", openface_csv(4, {0.98, 0.4, 0.97, 0.99})).ok());
  pipeline::Registry registry = linked_registry();
  const std::string file = (dir / "graph.yaml").string();
  const std::string csv = (dir / "take.csv").string();
  EXPECT_EQ(run_error(dir / "graph.yaml",
                      one_node("source.openface_csv", "path: take.csv, min_confidence: 0.9"),
                      registry),
            file + ":2:5: node 'src' (source.openface_csv): " + csv +
                ":3: frame 2 has confidence 0.4, below the minimum 0.9");
  StatusOr<pipeline::Outputs> dropped = run_yaml(
      dir / "graph.yaml",
      one_node("source.openface_csv", "path: take.csv, min_confidence: 0.9, low_confidence: drop"),
      registry);
  ASSERT_TRUE(dropped.ok()) << dropped.status().message();
  EXPECT_EQ(dropped->get<Sequence>("src.sequence")->num_frames(), 3);
  StatusOr<pipeline::Outputs> kept = run_yaml(
      dir / "graph.yaml",
      one_node("source.openface_csv", "path: take.csv, min_confidence: 0.9, low_confidence: keep"),
      registry);
  ASSERT_TRUE(kept.ok()) << kept.status().message();
  EXPECT_EQ(kept->get<Sequence>("src.sequence")->num_frames(), 4);
  // The default threshold flags nothing here.
  StatusOr<pipeline::Outputs> all =
      run_yaml(dir / "graph.yaml", one_node("source.openface_csv", "path: take.csv"), registry);
  ASSERT_TRUE(all.ok()) << all.status().message();
  EXPECT_EQ(all->get<Sequence>("src.sequence")->num_frames(), 4);
  EXPECT_NEAR(all->get<Sequence>("src.sequence")->frame_rate, 30.0, 1e-9);
}

TEST(OpenFaceCsvSource, BadFilesAreErrorsNamingFileAndProblem) {
  testing::TempDir dir;
  pipeline::Registry registry = linked_registry();
  const std::string file = (dir / "graph.yaml").string();
  const std::string at = file + ":2:5: node 'src' (source.openface_csv): ";

  EXPECT_EQ(run_error(dir / "graph.yaml", one_node("source.openface_csv", "path: missing.csv"),
                      registry),
            at + "no such file '" + (dir / "missing.csv").string() + "'");

  ASSERT_TRUE(write_file_atomically(dir / "cut.csv", openface_csv(2, {1, 1}, "Y_17")).ok());
  EXPECT_EQ(run_error(dir / "graph.yaml", one_node("source.openface_csv", "path: cut.csv"), registry),
            at + (dir / "cut.csv").string() +
                ":1: missing column 'Y_17' (an OpenFace 2 CSV header with timestamp and X_0..X_67, "
                "Y_0..Y_67, Z_0..Z_67 is expected)");

  ASSERT_TRUE(write_file_atomically(dir / "empty.csv", "").ok());
  EXPECT_EQ(run_error(dir / "graph.yaml", one_node("source.openface_csv", "path: empty.csv"),
                      registry),
            at + (dir / "empty.csv").string() + ": empty file, expected an OpenFace CSV header");

  // Validation catches bad parameters before anything is read.
  StatusOr<pipeline::Graph> graph = testing::load_yaml(
      dir / "graph.yaml",
      one_node("source.openface_csv", "path: x.csv, min_confidence: 2, low_confidence: skip"),
      registry);
  ASSERT_FALSE(graph.ok());
  EXPECT_EQ(graph.status().message(),
            file + ":4:43: nodes[0].params.min_confidence: expected a number in [0, 1], got 2\n" +
                file + ":4:62: nodes[0].params.low_confidence: expected one of 'error', 'drop', "
                       "'keep', got 'skip'");
}

Frames wave(int frames, int points) {
  Frames x(frames, 3 * points);
  for (int t = 0; t < frames; ++t) {
    for (int v = 0; v < 3 * points; ++v) x(t, v) = static_cast<float>(v + std::sin(0.5 * t + v));
  }
  return x;
}

// Two triangles on four vertices.
Topology quad() {
  Topology topology;
  topology.triangles.resize(2, 3);
  topology.triangles << 0, 1, 2, 0, 2, 3;
  return topology;
}

TEST(ObjSequenceSource, FolderAndGlobInNaturalOrderWithTopology) {
  testing::TempDir dir;
  const Frames x = wave(11, 4);
  fs::create_directories(dir / "take");
  for (int t = 0; t < 11; ++t) {
    ASSERT_TRUE(formats::write_obj(dir / "take" / ("frame_" + std::to_string(t) + ".obj"),
                                   x.row(t).transpose(), quad())
                    .ok());
  }
  ASSERT_TRUE(write_file_atomically(dir / "take" / "notes.txt", "not a frame").ok());
  pipeline::Registry registry = linked_registry();
  for (const std::string path : {"take", "\"take/frame_*.obj\""}) {
    StatusOr<pipeline::Outputs> outputs = run_yaml(
        dir / "graph.yaml", one_node("source.obj_sequence", "path: " + path + ", frame_rate: 25"),
        registry);
    ASSERT_TRUE(outputs.ok()) << outputs.status().message();
    const auto seq = outputs->get<Sequence>("src.sequence");
    EXPECT_EQ(seq->num_frames(), 11) << path;
    EXPECT_EQ(seq->frame_rate, 25.0);
    EXPECT_EQ(seq->topology.triangles, quad().triangles);
    // frame_10 comes after frame_9 (natural order), so the rows are the frames in time order.
    EXPECT_LT((seq->frames - x).cwiseAbs().maxCoeff(), 1e-5) << path;
  }
  const std::string at = (dir / "graph.yaml").string() + ":2:5: node 'src' (source.obj_sequence): ";
  const std::string message = run_error(
      dir / "graph.yaml", one_node("source.obj_sequence", "path: \"take/none_*.obj\", frame_rate: 25"),
      registry);
  EXPECT_EQ(message.rfind(at, 0), 0u) << message;
  EXPECT_NE(message.find("none_*.obj"), std::string::npos) << message;
  StatusOr<pipeline::Graph> graph =
      testing::load_yaml(dir / "graph.yaml", one_node("source.obj_sequence", "path: take"), registry);
  ASSERT_FALSE(graph.ok());
  EXPECT_EQ(graph.status().message(),
            (dir / "graph.yaml").string() +
                ":4:13: nodes[0].params: missing required parameter 'frame_rate' of "
                "source.obj_sequence (a number > 0)");
}

TEST(NpySource, FlatAndPointLayoutsWithOptionalTopology) {
  testing::TempDir dir;
  const Frames x = wave(6, 4);
  ASSERT_TRUE(formats::write_npy_sequence(dir / "flat.npy", x, formats::NpyLayout::kFlat).ok());
  ASSERT_TRUE(formats::write_npy_sequence(dir / "points.npy", x, formats::NpyLayout::kPoints).ok());
  Eigen::VectorXf rest = x.row(0).transpose();
  ASSERT_TRUE(formats::write_obj(dir / "face.obj", rest, quad()).ok());
  pipeline::Registry registry = linked_registry();
  const std::string yaml =
      "nodes:\n"
      "  - {id: flat, type: source.npy, params: {path: flat.npy, frame_rate: 29.97}}\n"
      "  - {id: points, type: source.npy, params: {path: points.npy, frame_rate: 60, "
      "topology: face.obj}}\n";
  StatusOr<pipeline::Outputs> outputs = run_yaml(dir / "graph.yaml", yaml, registry);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  const auto flat = outputs->get<Sequence>("flat.sequence");
  const auto points = outputs->get<Sequence>("points.sequence");
  EXPECT_EQ(flat->frames, x);
  EXPECT_EQ(flat->frame_rate, 29.97);
  EXPECT_TRUE(flat->topology.empty());
  EXPECT_EQ(points->frames, x);
  EXPECT_EQ(points->frame_rate, 60.0);
  EXPECT_EQ(points->topology.triangles, quad().triangles);

  // A topology with another vertex count.
  Eigen::VectorXf five(15);
  five.setZero();
  five.head(12) = rest;
  ASSERT_TRUE(formats::write_obj(dir / "five.obj", five, quad()).ok());
  const std::string at = (dir / "graph.yaml").string() + ":2:5: node 'src' (source.npy): ";
  EXPECT_EQ(run_error(dir / "graph.yaml",
                      one_node("source.npy", "path: flat.npy, frame_rate: 30, topology: five.obj"),
                      registry),
            at + (dir / "flat.npy").string() + ": frames have 4 points, the topology '" +
                (dir / "five.obj").string() + "' has 5 vertices");
  // Not a .npy file.
  ASSERT_TRUE(write_file_atomically(dir / "text.npy", "hello").ok());
  const std::string message =
      run_error(dir / "graph.yaml", one_node("source.npy", "path: text.npy, frame_rate: 30"), registry);
  EXPECT_EQ(message.rfind(at + (dir / "text.npy").string(), 0), 0u) << message;
  // An empty file.
  ASSERT_TRUE(write_file_atomically(dir / "empty.npy", "").ok());
  const std::string empty =
      run_error(dir / "graph.yaml", one_node("source.npy", "path: empty.npy, frame_rate: 30"), registry);
  EXPECT_EQ(empty.rfind(at + (dir / "empty.npy").string(), 0), 0u) << empty;
}

}  // namespace
}  // namespace exvis::source
