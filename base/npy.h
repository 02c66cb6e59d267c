// NumPy .npy arrays (format versions 1.0-3.0): read any little-endian numeric array, write C order.
//
// Matrices are row-major on disk (NumPy's default C order): a T x 3n frame matrix stores frame
// after frame. Fortran-order files are read and transposed into C order.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "base/status.h"

namespace exvis {

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
// Face frames: T x 3n floats, row t = (x0, y0, z0, x1, ...) of frame t.
using Frames = RowMatrixXf;

namespace npy {

enum class DType { kFloat32, kFloat64, kInt32, kInt64, kUint8 };

std::string dtype_descr(DType dtype);  // "<f4", "<f8", ...
size_t dtype_size(DType dtype);

struct Array {
  DType dtype = DType::kFloat64;
  std::vector<int64_t> shape;  // empty for a scalar
  std::vector<unsigned char> data;  // C order, little-endian

  int64_t size() const;  // number of elements
  std::string shape_string() const;  // "5x4", "(scalar)"
};

// Parses a whole .npy file held in memory; `name` is used in error messages.
StatusOr<Array> parse(const std::string& bytes, const std::string& name);
StatusOr<Array> read(const std::filesystem::path& path);

// Serialises (format 1.0, or 2.0 when the header needs it) and writes atomically.
std::string serialize(const Array& array);
Status write(const std::filesystem::path& path, const Array& array);

// Any 1-D or 2-D numeric array as a double matrix (1-D of length n becomes n x 1).
StatusOr<Eigen::MatrixXd> read_matrix(const std::filesystem::path& path);
StatusOr<RowMatrixXf> read_matrix_f(const std::filesystem::path& path);
StatusOr<Eigen::MatrixXd> to_matrix(const Array& array, const std::string& name);
StatusOr<RowMatrixXf> to_matrix_f(const Array& array, const std::string& name);

// 2-D arrays in C order; a vector is written 1-D.
Array from_matrix(const Eigen::Ref<const RowMatrixXd>& m);
Array from_matrix(const Eigen::Ref<const RowMatrixXf>& m);
Array from_vector(const Eigen::Ref<const Eigen::VectorXd>& v);
Array from_vector(const Eigen::Ref<const Eigen::VectorXf>& v);
Status write_matrix(const std::filesystem::path& path, const Eigen::Ref<const RowMatrixXd>& m);
Status write_matrix(const std::filesystem::path& path, const Eigen::Ref<const RowMatrixXf>& m);

}  // namespace npy
}  // namespace exvis
