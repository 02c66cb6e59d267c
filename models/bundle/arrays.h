// The arrays of a bundle folder (expression and viseme bundles alike): each one a NAME.npy file
// beside bundle.yaml, listed there as `NAME: {file, dtype, shape, sha256}`.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "base/npy.h"
#include "base/sequence.h"
#include "base/status.h"
#include "base/yaml_reader.h"
#include "models/shape/shape_model.h"

namespace exvis::bundle {

// Shortest text that reads back to the same double, so a saved bundle transforms exactly as the
// model in memory did.
std::string exact(double v);

// Writes `array` to folder/NAME.npy (atomically) and its entry into the open YAML map `out`.
Status emit_array(YAML::Emitter& out, const std::filesystem::path& folder, const std::string& name,
                  const npy::Array& array);

// The mesh's triangles as an F x 3 int32 array, the `triangles` entry of both bundle kinds.
npy::Array triangles_array(const Topology& topology);

// Writes the shape model's arrays (shape_mean, shape_components, shape_explained_variance) into
// `out`'s open `arrays:` map; its total variance goes into bundle.yaml by the caller.
Status emit_shape_arrays(YAML::Emitter& out, const std::filesystem::path& folder,
                         const shape::ShapeModel& s);

// Reads the arrays a bundle.yaml lists, checking each file's sha256, dtype, shape and declared
// shape against what the caller expects. Messages name bundle.yaml and the key.
struct ArrayReader {
  const yaml::MapReader& doc;      // bundle.yaml
  std::filesystem::path folder;    // where its files are

  StatusOr<npy::Array> array(const yaml::MapReader& arrays, std::string_view key, npy::DType dtype,
                             const std::vector<int64_t>& shape) const;
  // float64 arrays as Eigen values.
  StatusOr<Eigen::MatrixXd> matrix(const yaml::MapReader& arrays, std::string_view key, int64_t rows,
                                   int64_t cols) const;
  StatusOr<Eigen::VectorXd> vector(const yaml::MapReader& arrays, std::string_view key,
                                   int64_t n) const;
};

// The shape model emit_shape_arrays wrote, for `values` values a frame and `k` components.
StatusOr<shape::ShapeModel> load_shape(const ArrayReader& loader, const yaml::MapReader& arrays,
                                       int64_t values, int64_t k, double total_variance);

// The optional `triangles` array into `topology` (left empty when the bundle has none); the
// declared shape must be [F, 3] and every index one of the `points` points.
Status load_triangles(const ArrayReader& loader, const yaml::MapReader& arrays, int64_t points,
                      Topology& topology);

}  // namespace exvis::bundle
