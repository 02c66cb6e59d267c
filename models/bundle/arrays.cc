#include "models/bundle/arrays.h"

#include <charconv>
#include <cstring>
#include <system_error>

#include "base/file_util.h"
#include "base/sha256.h"

namespace exvis::bundle {

std::string exact(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(v);
}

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

npy::Array triangles_array(const Topology& topology) {
  npy::Array a;
  a.dtype = npy::DType::kInt32;
  a.shape = {topology.triangles.rows(), 3};
  a.data.resize(static_cast<size_t>(topology.triangles.size()) * 4);
  std::memcpy(a.data.data(), topology.triangles.data(), a.data.size());
  return a;
}

Status emit_shape_arrays(YAML::Emitter& out, const std::filesystem::path& folder,
                         const shape::ShapeModel& s) {
  if (Status st = emit_array(out, folder, "shape_mean", npy::from_vector(s.mean)); !st.ok()) {
    return st;
  }
  if (Status st = emit_array(out, folder, "shape_components", npy::from_matrix(s.components));
      !st.ok()) {
    return st;
  }
  return emit_array(out, folder, "shape_explained_variance",
                    npy::from_vector(s.explained_variance));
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

StatusOr<shape::ShapeModel> load_shape(const ArrayReader& loader, const yaml::MapReader& arrays,
                                       int64_t values, int64_t k, double total_variance) {
  StatusOr<npy::Array> mean = loader.array(arrays, "shape_mean", npy::DType::kFloat32, {values});
  if (!mean.ok()) return mean.status();
  StatusOr<npy::Array> comps =
      loader.array(arrays, "shape_components", npy::DType::kFloat32, {k, values});
  if (!comps.ok()) return comps.status();
  StatusOr<Eigen::VectorXd> var = loader.vector(arrays, "shape_explained_variance", k);
  if (!var.ok()) return var.status();
  StatusOr<RowMatrixXf> mean_m = npy::to_matrix_f(*mean, "shape_mean");
  if (!mean_m.ok()) return mean_m.status();
  StatusOr<RowMatrixXf> comps_m = npy::to_matrix_f(*comps, "shape_components");
  if (!comps_m.ok()) return comps_m.status();
  shape::ShapeModel s;
  s.mean = Eigen::Map<const Eigen::VectorXf>(mean_m->data(), mean_m->size());
  s.components = *std::move(comps_m);
  s.explained_variance = *std::move(var);
  s.total_variance = total_variance;
  return s;
}

Status load_triangles(const ArrayReader& loader, const yaml::MapReader& arrays, int64_t points,
                      Topology& topology) {
  if (!arrays.has("triangles")) return ok_status();
  StatusOr<yaml::MapReader> entry = arrays.map("triangles");
  if (!entry.ok()) return entry.status();
  StatusOr<std::vector<int64_t>> shape = entry->integers("shape");
  if (!shape.ok()) return shape.status();
  if (shape->size() != 2 || (*shape)[1] != 3) {
    return invalid_input(entry->where("shape") + ": expected [F, 3]");
  }
  const int64_t rows = (*shape)[0];
  StatusOr<npy::Array> tri = loader.array(arrays, "triangles", npy::DType::kInt32, {rows, 3});
  if (!tri.ok()) return tri.status();
  topology.triangles.resize(rows, 3);
  std::memcpy(topology.triangles.data(), tri->data.data(), tri->data.size());
  if (topology.triangles.size() > 0 &&
      (topology.triangles.minCoeff() < 0 || topology.triangles.maxCoeff() >= points)) {
    return invalid_input(loader.doc.file() + ": " + arrays.path("triangles") +
                         ": vertex index outside 0.." + std::to_string(points - 1));
  }
  return ok_status();
}

}  // namespace exvis::bundle
