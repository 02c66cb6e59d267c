// Tests of sink.gltf: real takes to .glb files the Khronos validator accepts, exact morph
// targets, and failures that leave no half-written file.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "base/file_util.h"
#include "base/npy.h"
#include "base/sequence.h"
#include "formats/obj.h"
#include "tests/support/gltf_check.h"
#include "tests/modules/support/graphs.h"
#include "tests/support/test_data.h"

namespace exvis::sink {
namespace {

namespace fs = std::filesystem;
using testing::folder_entries;
using testing::linked_registry;
using testing::run_error;
using testing::run_yaml;

fs::path ravdess(const fs::path& data, const std::string& take) {
  return data / "ravdess" / "actor01" / (take + ".csv");
}

// A small moving point cloud as a .npy file: T x 3n.
Frames moving_points(int frames, int points) {
  Frames x(frames, 3 * points);
  for (int t = 0; t < frames; ++t) {
    for (int v = 0; v < 3 * points; ++v) {
      x(t, v) = static_cast<float>(10.0 * std::sin(0.1 * v) + 0.5 * std::cos(0.2 * t + v));
    }
  }
  return x;
}

std::string npy_to_gltf(const std::string& npy, const std::string& glb, const std::string& extra) {
  return "nodes:\n"
         "  - {id: take, type: source.npy, params: {path: " + npy + ", frame_rate: 25}}\n"
         "  - id: glb\n"
         "    type: sink.gltf\n"
         "    inputs: {sequence: take.sequence}\n"
         "    params: {path: " + glb + extra + "}\n";
}

TEST(GltfSink, Contract) {
  pipeline::Registry registry = linked_registry();
  const pipeline::NodeInfo* info = registry.find("sink.gltf");
  ASSERT_NE(info, nullptr);
  const pipeline::Contract& c = info->contract;
  ASSERT_EQ(c.inputs().size(), 1u);
  EXPECT_EQ(c.inputs()[0].name, "sequence");
  EXPECT_EQ(c.inputs()[0].type.name, "sequence");
  EXPECT_FALSE(c.inputs()[0].optional);
  ASSERT_EQ(c.outputs().size(), 1u);
  EXPECT_EQ(c.outputs()[0].name, "file");
  EXPECT_EQ(c.outputs()[0].type.name, "path");
  ASSERT_GE(c.find_param("path"), 0);
  EXPECT_TRUE(c.params()[static_cast<size_t>(c.find_param("path"))].required);
  EXPECT_EQ(c.params()[static_cast<size_t>(c.find_param("mode"))].summary(),
            "one of morph|baked, default morph");
  EXPECT_EQ(c.params()[static_cast<size_t>(c.find_param("position_scale"))].summary(),
            "double > 0, default 0.001");
  EXPECT_EQ(c.params()[static_cast<size_t>(c.find_param("tolerance"))].summary(),
            "double in (0, 1), default 1e-04");
  EXPECT_GE(c.find_param("normals"), 0);
  EXPECT_GE(c.find_param("camera_axes"), 0);
}

// A real RAVDESS take (OpenFace CSV, 68 landmarks) through source.openface_csv to .glb files in
// both modes: the validator finds nothing, and what a viewer shows is the take.
TEST(GltfSink, RealTakeWritesValidExactGlb) {
  const auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << testing::missing_data_message();
  testing::TempDir dir;
  pipeline::Registry registry = linked_registry();
  const std::string yaml =
      "nodes:\n"
      "  - id: take\n"
      "    type: source.openface_csv\n"
      "    params: {path: " + ravdess(*data, "01-01-03-02-01-01-01").string() + ", align: true}\n"
      "  - id: glb\n"
      "    type: sink.gltf\n"
      "    inputs: {sequence: take.sequence}\n"
      "    params: {path: out/take.glb}\n"
      "  - id: baked\n"
      "    type: sink.gltf\n"
      "    inputs: {sequence: take.sequence}\n"
      "    params: {path: out/take_baked.glb, mode: baked}\n";
  StatusOr<pipeline::Outputs> outputs = run_yaml(dir / "graph.yaml", yaml, registry);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  const fs::path morph_file = dir / "out" / "take.glb";
  const fs::path baked_file = dir / "out" / "take_baked.glb";
  ASSERT_NE(outputs->get<fs::path>("glb.file"), nullptr);
  EXPECT_EQ(*outputs->get<fs::path>("glb.file"), morph_file);  // relative to the graph file
  EXPECT_EQ(*outputs->get<fs::path>("baked.file"), baked_file);
  EXPECT_EQ(folder_entries(dir / "out"), (std::vector<std::string>{"take.glb", "take_baked.glb"}));

  testing::expect_valid_gltf({morph_file, baked_file}, dir.path());

  const std::shared_ptr<const Sequence> take = outputs->get<Sequence>("take.sequence");
  ASSERT_NE(take, nullptr);
  const int frames = take->num_frames();
  ASSERT_GT(frames, 90);
  const Frames take_m = take->frames * 0.001f;  // position_scale: mm -> m

  // Morph mode: far fewer targets than frames would be lossy; the default tolerance keeps every
  // value within 1e-4 of the face's size (~0.15 m: 15 micrometres).
  const testing::GlbAnimation morph = testing::read_glb_animation(morph_file);
  ASSERT_TRUE(morph.ok);
  ASSERT_EQ(morph.frames.rows(), frames);
  ASSERT_EQ(morph.frames.cols(), 204);
  EXPECT_GT(morph.targets, 5);
  EXPECT_LT(morph.targets, frames);
  EXPECT_EQ(morph.target_names.front(), "pc1");
  double extent = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    extent = std::max(extent, static_cast<double>(take_m(Eigen::all, Eigen::seq(axis, 203, 3)).maxCoeff() -
                                                  take_m(Eigen::all, Eigen::seq(axis, 203, 3)).minCoeff()));
  }
  EXPECT_GT(extent, 0.1);
  EXPECT_LT(extent, 0.3);
  const double morph_error = (morph.frames - take_m).cwiseAbs().maxCoeff();
  EXPECT_LE(morph_error, 1.05e-4 * extent);
  EXPECT_NEAR(morph.times[1] - morph.times[0], 1.0 / take->frame_rate, 1e-6);
  EXPECT_NEAR(morph.times.back(), (frames - 1) / take->frame_rate, 1e-4);

  // Baked mode: one target per frame after the first, every frame exact at its key.
  const testing::GlbAnimation baked = testing::read_glb_animation(baked_file);
  ASSERT_TRUE(baked.ok);
  EXPECT_EQ(baked.targets, frames - 1);
  ASSERT_EQ(baked.frames.rows(), frames);
  EXPECT_LT((baked.frames - take_m).cwiseAbs().maxCoeff(), 1e-6);
}

// A real face topology (MediaPipe's canonical mesh, 468 vertices) as an OBJ sequence with
// normals: triangles, normals and morph targets all pass the validator.
TEST(GltfSink, ObjMeshSequenceWithNormalsIsValid) {
  const auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << testing::missing_data_message();
  StatusOr<Sequence> face = formats::read_obj(*data / "mesh" / "mediapipe_canonical_face.obj");
  ASSERT_TRUE(face.ok()) << face.status().message();
  testing::TempDir dir;
  fs::create_directories(dir / "frames");
  for (int t = 0; t < 6; ++t) {
    Eigen::VectorXf frame = face->frames.row(0).transpose();
    for (Eigen::Index v = 1; v < frame.size(); v += 3) frame(v) *= 1.0f + 0.02f * static_cast<float>(t);
    const Status s = formats::write_obj(dir / "frames" / ("f_" + std::to_string(t) + ".obj"), frame,
                                        face->topology);
    ASSERT_TRUE(s.ok()) << s.message();
  }
  pipeline::Registry registry = linked_registry();
  const std::string yaml =
      "nodes:\n"
      "  - {id: mesh, type: source.obj_sequence, params: {path: \"frames/f_*.obj\", frame_rate: 30}}\n"
      "  - id: glb\n"
      "    type: sink.gltf\n"
      "    inputs: {sequence: mesh.sequence}\n"
      "    params: {path: mesh.glb, normals: true, camera_axes: false, position_scale: 0.01}\n";
  StatusOr<pipeline::Outputs> outputs = run_yaml(dir / "graph.yaml", yaml, registry);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  testing::expect_valid_gltf({dir / "mesh.glb"}, dir.path());
  const testing::GlbAnimation glb = testing::read_glb_animation(dir / "mesh.glb");
  ASSERT_TRUE(glb.ok);
  EXPECT_EQ(glb.targets, 1);  // the frames differ by one direction only (a y stretch)
  EXPECT_EQ(glb.frames.rows(), 6);
}

TEST(GltfSink, StillSequenceIsAStillMesh) {
  testing::TempDir dir;
  const Frames still = moving_points(1, 10).replicate(4, 1);
  ASSERT_TRUE(npy::write_matrix(dir / "still.npy", still).ok());
  pipeline::Registry registry = linked_registry();
  StatusOr<pipeline::Outputs> outputs =
      run_yaml(dir / "graph.yaml", npy_to_gltf("still.npy", "still.glb", ""), registry);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  testing::expect_valid_gltf({dir / "still.glb"}, dir.path());
  const testing::GlbAnimation glb = testing::read_glb_animation(dir / "still.glb");
  EXPECT_EQ(glb.targets, 0);
  ASSERT_EQ(glb.frames.rows(), 1);
  EXPECT_LT((glb.frames.row(0) - 0.001f * still.row(0)).cwiseAbs().maxCoeff(), 1e-7);
}

// Failures: the message names the node and the problem, and no file (nor a temporary) is left.
TEST(GltfSink, FailedWritesLeaveNoFile) {
  testing::TempDir dir;
  pipeline::Registry registry = linked_registry();
  ASSERT_TRUE(npy::write_matrix(dir / "points.npy", moving_points(5, 8)).ok());

  // Normals need triangles; landmarks have none.
  std::string message = run_error(dir / "graph.yaml",
                                  npy_to_gltf("points.npy", "out/x.glb", ", normals: true"), registry);
  EXPECT_EQ(message, (dir / "graph.yaml").string() + ":3:5: node 'glb' (sink.gltf): " +
                         (dir / "out" / "x.glb").string() +
                         ": glTF: normals need triangles, and the topology has none");
  EXPECT_TRUE(folder_entries(dir / "out").empty());

  // The output path is a folder.
  fs::create_directories(dir / "taken.glb");
  message = run_error(dir / "graph.yaml", npy_to_gltf("points.npy", "taken.glb", ""), registry);
  EXPECT_EQ(message, (dir / "graph.yaml").string() + ":3:5: node 'glb' (sink.gltf): " +
                         (dir / "taken.glb").string() + ": is a folder, expected a file name");

  // A good file, then a failed run onto the same path: the old file is untouched.
  ASSERT_TRUE(run_yaml(dir / "graph.yaml", npy_to_gltf("points.npy", "good.glb", ""), registry).ok());
  StatusOr<std::string> before = read_file(dir / "good.glb");
  ASSERT_TRUE(before.ok());
  // Frames with an infinite value (as a buggy upstream node might give), preset in place of
  // the source's output.
  Sequence bad;
  bad.frames = moving_points(5, 8);
  bad.frames(2, 4) = std::numeric_limits<float>::infinity();
  bad.frame_rate = 25;
  bad.name = "bad";
  pipeline::RunOptions options;
  options.preset["take.sequence"] = pipeline::Packet::of(bad);
  for (const char* mode : {"morph", "baked"}) {
    StatusOr<pipeline::Graph> graph = testing::load_yaml(
        dir / "graph.yaml", npy_to_gltf("points.npy", "good.glb", std::string(", mode: ") + mode),
        registry);
    ASSERT_TRUE(graph.ok()) << graph.status().message();
    StatusOr<pipeline::Outputs> outputs = pipeline::run_graph(*graph, options);
    ASSERT_FALSE(outputs.ok()) << mode;
    message = outputs.status().message();
    EXPECT_NE(message.find("node 'glb' (sink.gltf): "), std::string::npos) << message;
    EXPECT_NE(message.find("frame 2 has values that are not finite"), std::string::npos) << message;
    StatusOr<std::string> after = read_file(dir / "good.glb");
    ASSERT_TRUE(after.ok());
    EXPECT_TRUE(*after == *before) << mode;
  }
  EXPECT_EQ(folder_entries(dir.path()),
            (std::vector<std::string>{"good.glb", "graph.yaml", "out", "points.npy", "taken.glb"}));
}

TEST(GltfSink, BadParametersAreReportedBeforeRunning) {
  testing::TempDir dir;
  pipeline::Registry registry = linked_registry();
  ASSERT_TRUE(npy::write_matrix(dir / "points.npy", moving_points(5, 8)).ok());
  StatusOr<pipeline::Graph> graph = testing::load_yaml(
      dir / "graph.yaml", npy_to_gltf("points.npy", "x.glb", ", mode: pca, position_scale: 0"),
      registry);
  ASSERT_FALSE(graph.ok());
  const std::string file = (dir / "graph.yaml").string();
  EXPECT_EQ(graph.status().message(),
            file + ":6:33: nodes[1].params.mode: expected one of 'morph', 'baked', got 'pca'\n" +
                file + ":6:54: nodes[1].params.position_scale: expected a number > 0, got 0");
  EXPECT_FALSE(fs::exists(dir / "x.glb"));
}

}  // namespace
}  // namespace exvis::sink
