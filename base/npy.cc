// NumPy .npy parsing and writing.
#include "base/npy.h"

#include <bit>
#include <cstring>
#include <regex>

#include "base/file_util.h"

namespace exvis::npy {
namespace {

static_assert(std::endian::native == std::endian::little, "exvis assumes a little-endian host");

constexpr char kMagic[] = "\x93NUMPY";

StatusOr<DType> parse_descr(const std::string& descr, const std::string& name) {
  if (descr == "<f4") return DType::kFloat32;
  if (descr == "<f8") return DType::kFloat64;
  if (descr == "<i4") return DType::kInt32;
  if (descr == "<i8") return DType::kInt64;
  if (descr == "|u1" || descr == "<u1") return DType::kUint8;
  return unsupported(name + ": dtype '" + descr +
                     "' is not supported, expected one of <f4 <f8 <i4 <i8 |u1");
}

template <typename T>
double element_as_double(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

double element(const Array& a, int64_t i) {
  const unsigned char* p = a.data.data() + i * dtype_size(a.dtype);
  switch (a.dtype) {
    case DType::kFloat32: return element_as_double<float>(p);
    case DType::kFloat64: return element_as_double<double>(p);
    case DType::kInt32: return element_as_double<int32_t>(p);
    case DType::kInt64: return element_as_double<int64_t>(p);
    case DType::kUint8: return element_as_double<uint8_t>(p);
  }
  return 0.0;
}

template <typename Matrix>
StatusOr<Matrix> to_matrix_impl(const Array& a, const std::string& name) {
  if (a.shape.size() != 1 && a.shape.size() != 2) {
    return invalid_input(name + ": expected a 1-D or 2-D array, got shape " + a.shape_string());
  }
  const int64_t rows = a.shape[0];
  const int64_t cols = a.shape.size() == 2 ? a.shape[1] : 1;
  Matrix m(rows, cols);
  using Scalar = typename Matrix::Scalar;
  for (int64_t r = 0; r < rows; ++r) {
    for (int64_t c = 0; c < cols; ++c) m(r, c) = static_cast<Scalar>(element(a, r * cols + c));
  }
  return m;
}

template <typename Scalar>
Array from_data(const Scalar* data, std::vector<int64_t> shape) {
  Array a;
  a.dtype = std::is_same_v<Scalar, float> ? DType::kFloat32 : DType::kFloat64;
  a.shape = std::move(shape);
  a.data.resize(static_cast<size_t>(a.size()) * sizeof(Scalar));
  if (!a.data.empty()) std::memcpy(a.data.data(), data, a.data.size());
  return a;
}

}  // namespace

std::string dtype_descr(DType dtype) {
  switch (dtype) {
    case DType::kFloat32: return "<f4";
    case DType::kFloat64: return "<f8";
    case DType::kInt32: return "<i4";
    case DType::kInt64: return "<i8";
    case DType::kUint8: return "|u1";
  }
  return "?";
}

size_t dtype_size(DType dtype) {
  switch (dtype) {
    case DType::kFloat32: return 4;
    case DType::kFloat64: return 8;
    case DType::kInt32: return 4;
    case DType::kInt64: return 8;
    case DType::kUint8: return 1;
  }
  return 1;
}

int64_t Array::size() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

std::string Array::shape_string() const {
  if (shape.empty()) return "(scalar)";
  std::string s;
  for (size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) s += "x";
    s += std::to_string(shape[i]);
  }
  return s;
}

StatusOr<Array> parse(const std::string& bytes, const std::string& name) {
  if (bytes.size() < 10 || bytes.compare(0, 6, kMagic, 6) != 0) {
    return invalid_input(name + ": not a .npy file (no \\x93NUMPY magic)");
  }
  const int major = static_cast<unsigned char>(bytes[6]);
  size_t header_len = 0;
  size_t offset = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) |
                 (static_cast<size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) return invalid_input(name + ": truncated .npy header");
    for (int i = 0; i < 4; ++i) {
      header_len |= static_cast<size_t>(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
    }
    offset = 12;
  } else {
    return unsupported(name + ": .npy format version " + std::to_string(major) +
                       " is not supported, expected 1, 2 or 3");
  }
  if (bytes.size() < offset + header_len) return invalid_input(name + ": truncated .npy header");
  const std::string header = bytes.substr(offset, header_len);

  static const std::regex kDescr(R"('descr'\s*:\s*'([^']*)')");
  static const std::regex kOrder(R"('fortran_order'\s*:\s*(True|False))");
  static const std::regex kShape(R"('shape'\s*:\s*\(([^)]*)\))");
  std::smatch m;
  if (!std::regex_search(header, m, kDescr)) {
    return invalid_input(name + ": .npy header has no 'descr': " + header);
  }
  StatusOr<DType> dtype = parse_descr(m[1].str(), name);
  if (!dtype.ok()) return dtype.status();
  if (!std::regex_search(header, m, kOrder)) {
    return invalid_input(name + ": .npy header has no 'fortran_order': " + header);
  }
  const bool fortran = m[1].str() == "True";
  if (!std::regex_search(header, m, kShape)) {
    return invalid_input(name + ": .npy header has no 'shape': " + header);
  }
  Array a;
  a.dtype = *dtype;
  const std::string dims = m[1].str();
  static const std::regex kInt(R"(\d+)");
  for (auto it = std::sregex_iterator(dims.begin(), dims.end(), kInt); it != std::sregex_iterator();
       ++it) {
    a.shape.push_back(std::stoll(it->str()));
  }
  const size_t data_offset = offset + header_len;
  const size_t expected = static_cast<size_t>(a.size()) * dtype_size(a.dtype);
  if (bytes.size() - data_offset != expected) {
    return invalid_input(name + ": array of shape " + a.shape_string() + " and dtype " +
                         dtype_descr(a.dtype) + " needs " + std::to_string(expected) +
                         " data bytes, file has " + std::to_string(bytes.size() - data_offset));
  }
  a.data.assign(bytes.begin() + static_cast<std::ptrdiff_t>(data_offset), bytes.end());
  if (fortran && a.shape.size() >= 2) {
    // Reverse the axis order of the memory layout: element (i0..ik) sits at the Fortran offset.
    const size_t es = dtype_size(a.dtype);
    std::vector<unsigned char> c_order(a.data.size());
    const size_t rank = a.shape.size();
    std::vector<int64_t> index(rank, 0);
    for (int64_t flat = 0; flat < a.size(); ++flat) {
      int64_t f = 0, stride = 1;
      for (size_t d = 0; d < rank; ++d) {
        f += index[d] * stride;
        stride *= a.shape[d];
      }
      std::memcpy(&c_order[static_cast<size_t>(flat) * es], &a.data[static_cast<size_t>(f) * es],
                  es);
      for (size_t d = rank; d-- > 0;) {
        if (++index[d] < a.shape[d]) break;
        index[d] = 0;
      }
    }
    a.data = std::move(c_order);
  }
  return a;
}

StatusOr<Array> read(const std::filesystem::path& path) {
  StatusOr<std::string> bytes = read_file(path);
  if (!bytes.ok()) return bytes.status();
  return parse(*bytes, path.string());
}

std::string serialize(const Array& array) {
  std::string shape = "(";
  for (size_t i = 0; i < array.shape.size(); ++i) {
    shape += std::to_string(array.shape[i]);
    if (array.shape.size() == 1 || i + 1 < array.shape.size()) shape += ",";
    if (i + 1 < array.shape.size()) shape += " ";
  }
  shape += ")";
  std::string header = "{'descr': '" + dtype_descr(array.dtype) +
                       "', 'fortran_order': False, 'shape': " + shape + ", }";
  // Pad with spaces so that magic + length + header + '\n' is a multiple of 64 bytes.
  const bool v2 = header.size() + 11 > 65535;
  const size_t prefix = v2 ? 12 : 10;
  const size_t total = ((prefix + header.size() + 1 + 63) / 64) * 64;
  header.append(total - prefix - header.size() - 1, ' ');
  header += '\n';
  std::string out(kMagic, 6);
  out += static_cast<char>(v2 ? 2 : 1);
  out += '\0';
  const size_t len = header.size();
  out += static_cast<char>(len & 0xff);
  out += static_cast<char>((len >> 8) & 0xff);
  if (v2) {
    out += static_cast<char>((len >> 16) & 0xff);
    out += static_cast<char>((len >> 24) & 0xff);
  }
  out += header;
  out.append(reinterpret_cast<const char*>(array.data.data()), array.data.size());
  return out;
}

Status write(const std::filesystem::path& path, const Array& array) {
  return write_file_atomically(path, serialize(array));
}

StatusOr<Eigen::MatrixXd> to_matrix(const Array& array, const std::string& name) {
  return to_matrix_impl<Eigen::MatrixXd>(array, name);
}

StatusOr<RowMatrixXf> to_matrix_f(const Array& array, const std::string& name) {
  if (array.dtype == DType::kFloat32 && array.shape.size() == 2) {
    RowMatrixXf m(array.shape[0], array.shape[1]);
    std::memcpy(m.data(), array.data.data(), array.data.size());
    return m;
  }
  return to_matrix_impl<RowMatrixXf>(array, name);
}

StatusOr<Eigen::MatrixXd> read_matrix(const std::filesystem::path& path) {
  StatusOr<Array> a = read(path);
  if (!a.ok()) return a.status();
  return to_matrix(*a, path.string());
}

StatusOr<RowMatrixXf> read_matrix_f(const std::filesystem::path& path) {
  StatusOr<Array> a = read(path);
  if (!a.ok()) return a.status();
  return to_matrix_f(*a, path.string());
}

Array from_matrix(const Eigen::Ref<const RowMatrixXd>& m) {
  RowMatrixXd dense = m;
  return from_data(dense.data(), {dense.rows(), dense.cols()});
}

Array from_matrix(const Eigen::Ref<const RowMatrixXf>& m) {
  RowMatrixXf dense = m;
  return from_data(dense.data(), {dense.rows(), dense.cols()});
}

Array from_vector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  Eigen::VectorXd dense = v;
  return from_data(dense.data(), {dense.size()});
}

Array from_vector(const Eigen::Ref<const Eigen::VectorXf>& v) {
  Eigen::VectorXf dense = v;
  return from_data(dense.data(), {dense.size()});
}

Status write_matrix(const std::filesystem::path& path, const Eigen::Ref<const RowMatrixXd>& m) {
  return write(path, from_matrix(m));
}

Status write_matrix(const std::filesystem::path& path, const Eigen::Ref<const RowMatrixXf>& m) {
  return write(path, from_matrix(m));
}

}  // namespace exvis::npy
