// .npy round trips, NumPy-written files, and refusal of malformed input.
#include "base/npy.h"

#include <gtest/gtest.h>

#include "base/file_util.h"
#include "tests/support/test_data.h"

namespace exvis::npy {
namespace {

TEST(Npy, RoundTripsFloatAndDoubleMatrices) {
  testing::TempDir dir;
  RowMatrixXd d(3, 4);
  d << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, -12.5;
  ASSERT_TRUE(write_matrix(dir / "d.npy", d).ok());
  StatusOr<Eigen::MatrixXd> back = read_matrix(dir / "d.npy");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->rows(), 3);
  EXPECT_EQ(back->cols(), 4);
  EXPECT_EQ((*back)(2, 3), -12.5);
  EXPECT_EQ((*back)(1, 0), 5.0);

  RowMatrixXf f = d.cast<float>();
  ASSERT_TRUE(write_matrix(dir / "f.npy", f).ok());
  StatusOr<Array> raw = read(dir / "f.npy");
  ASSERT_TRUE(raw.ok());
  EXPECT_EQ(raw->dtype, DType::kFloat32);
  EXPECT_EQ(raw->shape_string(), "3x4");
  StatusOr<RowMatrixXf> fb = to_matrix_f(*raw, "f.npy");
  ASSERT_TRUE(fb.ok());
  EXPECT_EQ(*fb, f);
}

TEST(Npy, HeaderIsAlignedTo64Bytes) {
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(7, 0, 6);
  std::string bytes = serialize(from_vector(v));
  EXPECT_EQ((bytes.size() - 7 * 8) % 64, 0u);
  StatusOr<Array> a = parse(bytes, "v.npy");
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->shape_string(), "7");
}

TEST(Npy, ReadsFortranOrder) {
  // Built by hand: a 2 x 3 float64 array in Fortran order holding [[1,2,3],[4,5,6]].
  std::string header = "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }";
  header.append((10 + header.size() + 1 + 63) / 64 * 64 - 10 - header.size() - 1, ' ');
  header += '\n';
  std::string bytes = std::string("\x93NUMPY\x01\x00", 8);
  bytes += static_cast<char>(header.size());
  bytes += '\0';
  bytes += header;
  for (double v : {1.0, 4.0, 2.0, 5.0, 3.0, 6.0}) bytes.append(reinterpret_cast<char*>(&v), 8);
  StatusOr<Array> a = parse(bytes, "f.npy");
  ASSERT_TRUE(a.ok()) << a.status().message();
  StatusOr<Eigen::MatrixXd> m = to_matrix(*a, "f.npy");
  ASSERT_TRUE(m.ok());
  EXPECT_EQ((*m)(0, 1), 2.0);
  EXPECT_EQ((*m)(1, 0), 4.0);
  EXPECT_EQ((*m)(1, 2), 6.0);
}

TEST(Npy, ReadsNumPyWrittenOracle) {
  auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << testing::missing_data_message();
  StatusOr<Eigen::MatrixXd> x = read_matrix(*data / "oracles" / "fastica_X.npy");
  ASSERT_TRUE(x.ok()) << x.status().message();
  EXPECT_EQ(x->rows(), 2000);
  EXPECT_EQ(x->cols(), 5);
  EXPECT_TRUE(x->allFinite());
}

TEST(Npy, RefusesTruncatedAndForeignFiles) {
  std::string bytes = serialize(from_vector(Eigen::VectorXd::Ones(4)));
  StatusOr<Array> cut = parse(bytes.substr(0, bytes.size() - 3), "cut.npy");
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.status().message(),
            "cut.npy: array of shape 4 and dtype <f8 needs 32 data bytes, file has 29");
  StatusOr<Array> foreign = parse("hello world, not an array", "x.npy");
  ASSERT_FALSE(foreign.ok());
  EXPECT_EQ(foreign.status().message(), "x.npy: not a .npy file (no \\x93NUMPY magic)");
  testing::TempDir dir;
  StatusOr<Array> missing = read(dir / "none.npy");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), ErrorCode::kNotFound);
}

TEST(AtomicFile, UncommittedWriteLeavesNothingAndKeepsTheOldFile) {
  testing::TempDir dir;
  ASSERT_TRUE(write_file_atomically(dir / "a.txt", "old").ok());
  {
    StatusOr<AtomicFile> f = AtomicFile::create(dir / "a.txt");
    ASSERT_TRUE(f.ok());
    ASSERT_TRUE(f->write("new contents").ok());
    // destroyed without commit
  }
  EXPECT_EQ(*read_file(dir / "a.txt"), "old");
  int entries = 0;
  for ([[maybe_unused]] auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);
}

}  // namespace
}  // namespace exvis::npy
