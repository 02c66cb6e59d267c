// OBJ reading and writing: the real MediaPipe face mesh, generated sequences, and bad input.
#include "formats/obj.h"

#include <gtest/gtest.h>

#include "base/file_util.h"
#include "tests/support/test_data.h"

namespace exvis::formats {
namespace {

TEST(Obj, ReadsMediaPipeCanonicalFace) {
  auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << testing::missing_data_message();
  StatusOr<Sequence> mesh = read_obj(*data / "mesh" / "mediapipe_canonical_face.obj");
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  EXPECT_EQ(mesh->num_frames(), 1);
  EXPECT_EQ(mesh->num_points(), 468);
  ASSERT_EQ(mesh->topology.triangles.rows(), 898);
  // "v 0.000000 -3.406404 5.979507" and "f 174/174 156/156 134/134" are the first of each.
  EXPECT_EQ(mesh->frames(0, 0), 0.0f);
  EXPECT_EQ(mesh->frames(0, 1), -3.406404f);
  EXPECT_EQ(mesh->frames(0, 2), 5.979507f);
  EXPECT_EQ(mesh->frames(0, 3 * 467 + 0), 4.53f);
  EXPECT_EQ(mesh->topology.triangles(0, 0), 173);
  EXPECT_EQ(mesh->topology.triangles(0, 1), 155);
  EXPECT_EQ(mesh->topology.triangles(0, 2), 133);
  EXPECT_EQ(mesh->topology.triangles.minCoeff(), 0);
  EXPECT_EQ(mesh->topology.triangles.maxCoeff(), 467);
}

TEST(Obj, TriangulatesPolygonsAndResolvesAllIndexForms) {
  const std::string obj =
      "# a quad, a pentagon with relative indices, and a triangle with v/vt/vn\n"
      "o thing\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
      "vt 0 0\nvn 0 0 1\n"
      "f 1 2 3 4\n"
      "v 2 0 0 1.0\n"          // with a w component
      "v 3 0 0 0.5 0.5 0.5\n"  // with a colour
      "f -6 -5 -2 -1 -3\n"
      "usemtl skin\ns off\n"
      "f 1/1/1 2//1 3/1\n";
  StatusOr<Sequence> mesh = parse_obj(obj, "poly.obj");
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  EXPECT_EQ(mesh->num_points(), 6);
  EXPECT_EQ(mesh->frames(0, 3 * 5), 3.0f);
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> expected(6, 3);
  expected << 0, 1, 2,  //
      0, 2, 3,          // quad 1 2 3 4 as a fan
      0, 1, 4,          // pentagon -6 -5 -2 -1 -3 = 1 2 5 6 4
      0, 4, 5,          //
      0, 5, 3,          //
      0, 1, 2;
  EXPECT_EQ(mesh->topology.triangles, expected);
}

TEST(Obj, NaturalOrderComparesDigitRunsAsNumbers) {
  EXPECT_TRUE(natural_less("frame_2.obj", "frame_10.obj"));
  EXPECT_FALSE(natural_less("frame_10.obj", "frame_2.obj"));
  EXPECT_TRUE(natural_less("frame_0009.obj", "frame_0010.obj"));
  EXPECT_TRUE(natural_less("a1b2", "a1b10"));
  EXPECT_TRUE(natural_less("take1_frame9", "take2_frame1"));
  EXPECT_TRUE(natural_less("f1", "f01"));
  EXPECT_FALSE(natural_less("same", "same"));
  EXPECT_TRUE(natural_less("abc", "abcd"));
}

class ObjSequence : public ::testing::Test {
 protected:
  // 12 frames of a 4-vertex, 2-triangle mesh; frame k (1-based) is shifted by k in x.
  void SetUp() override {
    topology_.triangles.resize(2, 3);
    topology_.triangles << 0, 1, 2, 0, 2, 3;
    base_.resize(12);
    base_ << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0.25f;
    for (int k = 1; k <= 12; ++k) {
      Eigen::VectorXf frame = base_;
      for (int i = 0; i < 4; ++i) frame[3 * i] += static_cast<float>(k) + 0.1f;
      ASSERT_TRUE(write_obj(dir_ / ("frame_" + std::to_string(k) + ".obj"), frame, topology_).ok());
    }
    ASSERT_TRUE(write_file_atomically(dir_ / "notes.txt", "not a frame").ok());
  }

  testing::TempDir dir_;
  Topology topology_;
  Eigen::VectorXf base_;
};

TEST_F(ObjSequence, ReadsFolderInNaturalOrderWithSharedTopology) {
  StatusOr<Sequence> seq = read_obj_sequence(dir_.path(), 25.0);
  ASSERT_TRUE(seq.ok()) << seq.status().message();
  ASSERT_EQ(seq->num_frames(), 12);
  EXPECT_EQ(seq->num_points(), 4);
  EXPECT_EQ(seq->frame_rate, 25.0);
  EXPECT_EQ(seq->topology.triangles, topology_.triangles);
  for (int t = 0; t < 12; ++t) {
    // Written with the shortest exact text: the values come back bit for bit.
    EXPECT_EQ(seq->frames(t, 0), static_cast<float>(t + 1) + 0.1f) << "frame " << t;
    EXPECT_EQ(seq->frames(t, 11), 0.25f);
  }
}

TEST_F(ObjSequence, ReadsGlobAndIgnoresOtherFiles) {
  Eigen::VectorXf other = base_;
  ASSERT_TRUE(write_obj(dir_ / "other_1.obj", other, topology_).ok());
  StatusOr<std::vector<std::filesystem::path>> files = list_obj_frames(dir_ / "frame_?.obj");
  ASSERT_TRUE(files.ok()) << files.status().message();
  ASSERT_EQ(files->size(), 9u);
  EXPECT_EQ(files->back().filename(), "frame_9.obj");
  StatusOr<Sequence> seq = read_obj_sequence(dir_ / "frame_*.obj", 30.0);
  ASSERT_TRUE(seq.ok()) << seq.status().message();
  EXPECT_EQ(seq->num_frames(), 12);
  EXPECT_EQ(seq->frames(11, 0), 12.1f);

  StatusOr<Sequence> none = read_obj_sequence(dir_ / "take_*.obj", 30.0);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.status().code(), ErrorCode::kNotFound);
  EXPECT_EQ(none.status().message(), "no files match '" + (dir_ / "take_*.obj").string() + "'");
}

TEST_F(ObjSequence, FrameWithOtherVertexCountIsNamed) {
  Eigen::VectorXf three = base_.head(9);
  Topology one;
  one.triangles.resize(1, 3);
  one.triangles << 0, 1, 2;
  ASSERT_TRUE(write_obj(dir_ / "frame_7.obj", three, one).ok());
  StatusOr<Sequence> seq = read_obj_sequence(dir_.path(), 30.0);
  ASSERT_FALSE(seq.ok());
  EXPECT_EQ(seq.status().message(), (dir_ / "frame_7.obj").string() +
                                        ": 3 vertices, expected 4 as in " +
                                        (dir_ / "frame_1.obj").string());
}

TEST(Obj, RefusesMalformedFilesNamingTheLine) {
  StatusOr<Sequence> m = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "range.obj");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().message(),
            "range.obj:4: face vertex 4 is out of range (the file has 3 vertices)");
  m = parse_obj("v 0 0 0\nv 1 0 0\nf 1 2\n", "short.obj");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().message(), "short.obj:3: a face needs at least 3 vertices, got 2");
  m = parse_obj("v 0 0 0\nv 1 0\n", "v.obj");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().message(), "v.obj:2: a vertex needs 3 coordinates (v x y z), got 'v 1 0'");
  m = parse_obj("v 0 0 0\nv 1 zero 0\n", "v.obj");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().message(), "v.obj:2: cannot read vertex coordinate 'zero'");
  m = parse_obj("v 0 0 0\nf 0 1 1\n", "z.obj");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().message(),
            "z.obj:2: cannot read face vertex '0' (expected a non-zero vertex index, as in "
            "'f 1 2 3' or 'f 1/1/1 ...')");
  m = parse_obj("v 0 0 0\nf -1 -2 -3\n", "neg.obj");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().message(),
            "neg.obj:2: face vertex -2 points before the first vertex (1 read so far)");
  m = parse_obj("", "empty.obj");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().message(), "empty.obj: no vertices ('v x y z' lines)");
}

TEST(Obj, WriterChecksItsInput) {
  testing::TempDir dir;
  Topology bad;
  bad.triangles.resize(1, 3);
  bad.triangles << 0, 1, 3;
  Status s = write_obj(dir / "a.obj", Eigen::VectorXf::Zero(9), bad);
  EXPECT_EQ(s.message(),
            (dir / "a.obj").string() + ": triangle indices must be in [0, 3), found 0 to 3");
  s = write_obj(dir / "a.obj", Eigen::VectorXf::Zero(8), Topology{});
  EXPECT_EQ(s.message(), (dir / "a.obj").string() + ": 8 position values, expected 3 per vertex");
  EXPECT_FALSE(std::filesystem::exists(dir / "a.obj"));
}

}  // namespace
}  // namespace exvis::formats
