#include "models/bundle/arrays.h"

#include "base/file_util.h"
#include "base/sha256.h"

namespace exvis::bundle {

Status emit_array(YAML::Emitter& out, const std::filesystem::path& folder, const std::string& name,
                  const npy::Array& array) {
  const std::string file = name + ".npy";
  const std::string bytes = npy::serialize(array);
  if (Status s = write_file_atomically(folder / file, bytes); !s.ok()) return s;
  out << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "file" << YAML::Value << file;
  out << YAML::Key << "dtype" << YAML::Value << npy::dtype_descr(array.dtype);
  out << YAML::Key << "shape" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int64_t d : array.shape) out << d;
  out << YAML::EndSeq;
  out << YAML::Key << "sha256" << YAML::Value << sha256_hex(bytes);
  out << YAML::EndMap;
  return ok_status();
}

StatusOr<npy::Array> ArrayReader::array(const yaml::MapReader& arrays, std::string_view key,
                                        npy::DType dtype, const std::vector<int64_t>& shape) const {
  StatusOr<yaml::MapReader> entry = arrays.map(key);
  if (!entry.ok()) return entry.status();
  StatusOr<std::string> file = entry->string("file");
  if (!file.ok()) return file.status();
  StatusOr<std::string> sha = entry->string("sha256");
  if (!sha.ok()) return sha.status();
  const std::string where = doc.file() + ": " + arrays.path(key);
  StatusOr<std::string> bytes = read_file(folder / *file);
  if (!bytes.ok()) {
    return invalid_input(where + ": cannot read '" + *file + "': " + bytes.status().message());
  }
  if (sha256_hex(*bytes) != *sha) {
    return invalid_input(where + ": file '" + *file +
                         "' does not match its sha256 (corrupted or replaced)");
  }
  StatusOr<npy::Array> a = npy::parse(*bytes, *file);
  if (!a.ok()) return invalid_input(where + ": " + a.status().message());
  npy::Array want;
  want.shape = shape;
  if (a->dtype != dtype) {
    return invalid_input(where + ": file '" + *file + "' has dtype " + npy::dtype_descr(a->dtype) +
                         ", expected " + npy::dtype_descr(dtype));
  }
  if (a->shape != shape) {
    return invalid_input(where + ": file '" + *file + "' is " + a->shape_string() + ", expected " +
                         want.shape_string());
  }
  StatusOr<std::vector<int64_t>> declared = entry->integers("shape");
  if (!declared.ok()) return declared.status();
  if (*declared != shape) {
    npy::Array d;
    d.shape = *declared;
    return invalid_input(entry->where("shape") + ": declared " + d.shape_string() + ", expected " +
                         want.shape_string() + " from the dimensions");
  }
  return a;
}

StatusOr<Eigen::MatrixXd> ArrayReader::matrix(const yaml::MapReader& arrays, std::string_view key,
                                              int64_t rows, int64_t cols) const {
  StatusOr<npy::Array> a = array(arrays, key, npy::DType::kFloat64, {rows, cols});
  if (!a.ok()) return a.status();
  return npy::to_matrix(*a, std::string(key));
}

StatusOr<Eigen::VectorXd> ArrayReader::vector(const yaml::MapReader& arrays, std::string_view key,
                                              int64_t n) const {
  StatusOr<npy::Array> a = array(arrays, key, npy::DType::kFloat64, {n});
  if (!a.ok()) return a.status();
  StatusOr<Eigen::MatrixXd> m = npy::to_matrix(*a, std::string(key));
  if (!m.ok()) return m.status();
  return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(m->data(), m->size()));
}

}  // namespace exvis::bundle
