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
#include "base/status.h"
#include "base/yaml_reader.h"

namespace exvis::bundle {

// Writes `array` to folder/NAME.npy (atomically) and its entry into the open YAML map `out`.
Status emit_array(YAML::Emitter& out, const std::filesystem::path& folder, const std::string& name,
                  const npy::Array& array);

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

}  // namespace exvis::bundle
