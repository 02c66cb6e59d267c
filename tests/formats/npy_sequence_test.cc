// Face sequences in .npy files: both layouts, both float types, and wrong shapes.
#include "formats/npy_sequence.h"

#include <gtest/gtest.h>

#include "tests/support/test_data.h"

namespace exvis::formats {
namespace {

Frames known_frames() {
  // 3 frames of 2 points: value = 100 t + 10 point + axis.
  Frames f(3, 6);
  for (int t = 0; t < 3; ++t) {
    for (int i = 0; i < 2; ++i) {
      for (int a = 0; a < 3; ++a) f(t, 3 * i + a) = static_cast<float>(100 * t + 10 * i + a);
    }
  }
  return f;
}

TEST(NpySequence, RoundTripsBothLayouts) {
  testing::TempDir dir;
  const Frames f = known_frames();
  for (NpyLayout layout : {NpyLayout::kFlat, NpyLayout::kPoints}) {
    ASSERT_TRUE(write_npy_sequence(dir / "s.npy", f, layout).ok());
    StatusOr<npy::Array> raw = npy::read(dir / "s.npy");
    ASSERT_TRUE(raw.ok());
    EXPECT_EQ(raw->dtype, npy::DType::kFloat32);
    EXPECT_EQ(raw->shape_string(), layout == NpyLayout::kFlat ? "3x6" : "3x2x3");
    StatusOr<Sequence> seq = read_npy_sequence(dir / "s.npy", 29.97);
    ASSERT_TRUE(seq.ok()) << seq.status().message();
    EXPECT_EQ(seq->frames, f);
    EXPECT_EQ(seq->frame_rate, 29.97);
    EXPECT_EQ(seq->num_points(), 2);
    EXPECT_EQ(seq->frames(2, 3 * 1 + 2), 212.0f);  // frame 2, point 1, z
  }
}

TEST(NpySequence, ReadsDoubleArraysWithTopology) {
  testing::TempDir dir;
  RowMatrixXd d = known_frames().cast<double>();
  npy::Array array = npy::from_matrix(d);
  array.shape = {3, 2, 3};
  ASSERT_TRUE(npy::write(dir / "d.npy", array).ok());
  Topology topology;
  topology.triangles.resize(1, 3);
  topology.triangles << 0, 1, 1;
  StatusOr<Sequence> seq = read_npy_sequence(dir / "d.npy", 25.0, topology);
  ASSERT_TRUE(seq.ok()) << seq.status().message();
  EXPECT_EQ(seq->frames, known_frames());
  EXPECT_EQ(seq->topology.triangles, topology.triangles);
  topology.triangles(0, 2) = 2;
  seq = read_npy_sequence(dir / "d.npy", 25.0, topology);
  ASSERT_FALSE(seq.ok());
  EXPECT_EQ(seq.status().message(),
            (dir / "d.npy").string() + ": topology refers to vertex 2, the frames have 2 points");
}

TEST(NpySequence, RefusesShapesThatAreNotFrames) {
  npy::Array a = npy::from_matrix(RowMatrixXf::Zero(4, 5));
  StatusOr<Frames> f = npy_frames(a, "a.npy");
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(
      f.status().message(),
      "a.npy: array of shape 4x5: 5 values per frame is not a multiple of 3 (x, y, z per point)");
  a.shape = {4, 5, 1};
  f = npy_frames(a, "a.npy");
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.status().message(), "a.npy: array of shape 4x5x1, expected T x n x 3 (or T x 3n)");
  a = npy::from_vector(Eigen::VectorXf::Zero(6));
  f = npy_frames(a, "v.npy");
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.status().message(), "v.npy: array of shape 6, expected T x 3n or T x n x 3");
  RowMatrixXf nan = RowMatrixXf::Zero(2, 3);
  nan(1, 1) = std::numeric_limits<float>::quiet_NaN();
  f = npy_frames(npy::from_matrix(nan), "n.npy");
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.status().message(), "n.npy: frame 1 has values that are not finite");
  testing::TempDir dir;
  StatusOr<Sequence> missing = read_npy_sequence(dir / "none.npy", 30.0);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), ErrorCode::kNotFound);
}

}  // namespace
}  // namespace exvis::formats
