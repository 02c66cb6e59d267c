// Tests of sink.npy: frames written as float32 arrays NumPy can open, in both layouts.
#include <gtest/gtest.h>

#include <cmath>

#include "base/npy.h"
#include "base/sequence.h"
#include "tests/modules/support/graphs.h"
#include "tests/support/test_data.h"

namespace exvis::sink {
namespace {

namespace fs = std::filesystem;

Frames ramp(int frames, int points) {
  Frames x(frames, 3 * points);
  for (int t = 0; t < frames; ++t) {
    for (int v = 0; v < 3 * points; ++v) x(t, v) = static_cast<float>(100 * t + v) + 0.25f;
  }
  return x;
}

std::string graph(const std::string& out, const std::string& extra) {
  return "nodes:\n"
         "  - {id: take, type: source.npy, params: {path: in.npy, frame_rate: 30}}\n"
         "  - id: save\n"
         "    type: sink.npy\n"
         "    inputs: {sequence: take.sequence}\n"
         "    params: {path: " + out + extra + "}\n";
}

TEST(NpySink, Contract) {
  pipeline::Registry registry = testing::linked_registry();
  const pipeline::NodeInfo* info = registry.find("sink.npy");
  ASSERT_NE(info, nullptr);
  ASSERT_EQ(info->contract.inputs().size(), 1u);
  EXPECT_EQ(info->contract.inputs()[0].type.name, "sequence");
  ASSERT_EQ(info->contract.outputs().size(), 1u);
  EXPECT_EQ(info->contract.outputs()[0].name, "file");
  const int layout = info->contract.find_param("layout");
  ASSERT_GE(layout, 0);
  EXPECT_EQ(info->contract.params()[static_cast<size_t>(layout)].summary(),
            "one of flat|points, default flat");
}

TEST(NpySink, WritesFloat32FramesInBothLayouts) {
  testing::TempDir dir;
  const Frames x = ramp(4, 5);
  ASSERT_TRUE(npy::write_matrix(dir / "in.npy", RowMatrixXd(x.cast<double>())).ok());  // float64 in
  pipeline::Registry registry = testing::linked_registry();

  StatusOr<pipeline::Outputs> outputs =
      testing::run_yaml(dir / "graph.yaml", graph("out/flat.npy", ""), registry);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  EXPECT_EQ(*outputs->get<fs::path>("save.file"), dir / "out" / "flat.npy");
  StatusOr<npy::Array> flat = npy::read(dir / "out" / "flat.npy");
  ASSERT_TRUE(flat.ok()) << flat.status().message();
  EXPECT_EQ(flat->dtype, npy::DType::kFloat32);
  EXPECT_EQ(flat->shape, (std::vector<int64_t>{4, 15}));
  StatusOr<RowMatrixXf> back = npy::to_matrix_f(*flat, "flat.npy");
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, x);

  outputs = testing::run_yaml(dir / "graph.yaml", graph("points.npy", ", layout: points"), registry);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  StatusOr<npy::Array> points = npy::read(dir / "points.npy");
  ASSERT_TRUE(points.ok());
  EXPECT_EQ(points->shape, (std::vector<int64_t>{4, 5, 3}));
  // C order: T x n x 3 holds the same values in the same order as T x 3n.
  EXPECT_EQ(points->data, flat->data);
}

TEST(NpySink, UnwritableFolderIsAnErrorAndLeavesNothing) {
  testing::TempDir dir;
  ASSERT_TRUE(npy::write_matrix(dir / "in.npy", ramp(2, 2)).ok());
  ASSERT_TRUE(write_file_atomically(dir / "blocker", "a file, not a folder").ok());
  pipeline::Registry registry = testing::linked_registry();
  const std::string message =
      testing::run_error(dir / "graph.yaml", graph("blocker/out.npy", ""), registry);
  EXPECT_NE(message.find("node 'save' (sink.npy): " + (dir / "blocker").string() +
                         ": cannot create the output folder: "),
            std::string::npos)
      << message;
  EXPECT_EQ(testing::folder_entries(dir.path()),
            (std::vector<std::string>{"blocker", "graph.yaml", "in.npy"}));
}

}  // namespace
}  // namespace exvis::sink
