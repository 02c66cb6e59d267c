// glTF checks for tests: the Khronos validator (formats/tools/gltf_validator) run on files,
// and the frames a viewer would show, read back from a .glb with tinygltf.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "base/file_util.h"
#include "base/npy.h"

namespace exvis::testing {

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The validate.js script of the project-local install, or the one EXVIS_GLTF_VALIDATOR names.
inline std::optional<std::filesystem::path> validator_script(std::string& why_not) {
  std::filesystem::path script;
  if (const char* env = std::getenv("EXVIS_GLTF_VALIDATOR"); env != nullptr && *env != '\0') {
    script = env;
    if (std::filesystem::is_directory(script)) script /= "validate.js";
  } else {
    script = std::filesystem::path(EXVIS_SOURCE_DIR) / "formats" / "tools" / "gltf_validator" /
             "validate.js";
  }
  const std::filesystem::path package =
      script.parent_path() / "node_modules" / "gltf-validator" / "package.json";
  const std::string install = "install it with `npm install --prefix " +
                              script.parent_path().string() +
                              "` (needs node and npm; Debian: apt-get install nodejs npm), or set "
                              "EXVIS_GLTF_VALIDATOR to the path of its validate.js";
  if (!std::filesystem::exists(script)) {
    why_not = "the glTF validator script '" + script.string() + "' does not exist; " + install;
    return std::nullopt;
  }
  if (!std::filesystem::exists(package)) {
    why_not = "the Khronos glTF validator (npm package gltf-validator) is not installed beside '" +
              script.string() + "'; " + install;
    return std::nullopt;
  }
  if (std::system("node --version > /dev/null 2>&1") != 0) {
    why_not = "node is not on PATH, so the Khronos glTF validator cannot run; " + install;
    return std::nullopt;
  }
  return script;
}

// Runs the validator on `files`; returns the parsed reports (a JSON array).
inline nlohmann::json validate_gltf(const std::filesystem::path& script,
                                    const std::vector<std::filesystem::path>& files,
                                    const std::filesystem::path& scratch) {
  std::string command = "node " + shell_quote(script.string());
  for (const auto& f : files) command += " " + shell_quote(f.string());
  const std::filesystem::path out = scratch / "report.json";
  const std::filesystem::path err = scratch / "stderr.txt";
  command += " > " + shell_quote(out.string()) + " 2> " + shell_quote(err.string());
  const int status = std::system(command.c_str());
  StatusOr<std::string> report = read_file(out);
  StatusOr<std::string> errors = read_file(err);
  EXPECT_TRUE(report.ok());
  EXPECT_NE(WEXITSTATUS(status), 2)
      << "the validator did not run: " << (errors.ok() ? *errors : "");
  nlohmann::json json = nlohmann::json::parse(report.ok() ? *report : "[]", nullptr, false);
  EXPECT_FALSE(json.is_discarded())
      << "validator output is not JSON: " << (report.ok() ? *report : "");
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return json;
}

// Expects no error and no warning in one validator report, listing its messages otherwise, and
// one draw call (exvis writes one mesh primitive).
inline void expect_clean_gltf_report(const nlohmann::json& report) {
  const std::string uri = report.value("uri", "?");
  const nlohmann::json& issues = report.at("issues");
  std::string listed;
  for (const nlohmann::json& message : issues.at("messages")) {
    listed += "\n  " + message.value("code", "") + " (severity " +
              std::to_string(message.value("severity", -1)) + ") at " +
              message.value("pointer", "") + ": " + message.value("message", "");
  }
  EXPECT_EQ(issues.at("numErrors").get<int>(), 0) << uri << listed;
  EXPECT_EQ(issues.at("numWarnings").get<int>(), 0) << uri << listed;
  EXPECT_EQ(report.at("info").at("drawCallCount").get<int>(), 1) << uri;
}

// Asserts that the validator finds no error and no warning in each file.
inline void expect_valid_gltf(const std::vector<std::filesystem::path>& files,
                              const std::filesystem::path& scratch) {
  std::string why_not;
  const std::optional<std::filesystem::path> script = validator_script(why_not);
  ASSERT_TRUE(script.has_value()) << why_not;
  const nlohmann::json reports = validate_gltf(*script, files, scratch);
  ASSERT_TRUE(reports.is_array());
  ASSERT_EQ(reports.size(), files.size());
  for (const nlohmann::json& report : reports) expect_clean_gltf_report(report);
}

// The animation in a .glb as a viewer plays it at the keys: base positions + sum_k w_k(t)
// target_k, T x 3n in the file's units (metres). Reads dense float accessors and the sparse
// weights of baked files.
struct GlbAnimation {
  RowMatrixXf frames;  // T x 3n
  int targets = 0;
  std::vector<std::string> target_names;
  std::vector<float> times;  // s
  bool ok = false;
};

namespace detail {
inline std::vector<float> read_floats(const tinygltf::Model& model, int index) {
  const tinygltf::Accessor& accessor = model.accessors[static_cast<size_t>(index)];
  const int components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(accessor.type));
  std::vector<float> values(accessor.count * static_cast<size_t>(components), 0.0f);
  if (accessor.bufferView >= 0) {
    const tinygltf::BufferView& view = model.bufferViews[static_cast<size_t>(accessor.bufferView)];
    const unsigned char* data = model.buffers[static_cast<size_t>(view.buffer)].data.data() +
                                view.byteOffset + accessor.byteOffset;
    const size_t stride = view.byteStride != 0 ? view.byteStride : components * sizeof(float);
    for (size_t i = 0; i < accessor.count; ++i) {
      std::memcpy(&values[i * static_cast<size_t>(components)], data + i * stride,
                  static_cast<size_t>(components) * sizeof(float));
    }
  }
  if (accessor.sparse.isSparse) {
    const auto& sparse = accessor.sparse;
    const tinygltf::BufferView& iv = model.bufferViews[static_cast<size_t>(sparse.indices.bufferView)];
    const tinygltf::BufferView& vv = model.bufferViews[static_cast<size_t>(sparse.values.bufferView)];
    const unsigned char* idata = model.buffers[static_cast<size_t>(iv.buffer)].data.data() +
                                 iv.byteOffset + sparse.indices.byteOffset;
    const unsigned char* vdata = model.buffers[static_cast<size_t>(vv.buffer)].data.data() +
                                 vv.byteOffset + sparse.values.byteOffset;
    for (int i = 0; i < sparse.count; ++i) {
      uint32_t at = 0;
      if (sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
        std::memcpy(&at, idata + 4 * i, 4);
      } else if (sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
        uint16_t v = 0;
        std::memcpy(&v, idata + 2 * i, 2);
        at = v;
      } else {
        at = idata[i];
      }
      std::memcpy(&values[at * static_cast<size_t>(components)],
                  vdata + static_cast<size_t>(i) * components * sizeof(float),
                  static_cast<size_t>(components) * sizeof(float));
    }
  }
  return values;
}
}  // namespace detail

inline GlbAnimation read_glb_animation(const std::filesystem::path& file) {
  GlbAnimation result;
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string error, warning;
  if (!loader.LoadBinaryFromFile(&model, &error, &warning, file.string())) {
    ADD_FAILURE() << "tinygltf cannot read " << file << ": " << error;
    return result;
  }
  const tinygltf::Primitive& primitive = model.meshes.at(0).primitives.at(0);
  const std::vector<float> base = detail::read_floats(model, primitive.attributes.at("POSITION"));
  result.targets = static_cast<int>(primitive.targets.size());
  std::vector<std::vector<float>> targets;
  for (const auto& target : primitive.targets) {
    targets.push_back(detail::read_floats(model, target.at("POSITION")));
  }
  if (model.meshes[0].extras.Has("targetNames")) {
    const tinygltf::Value& names = model.meshes[0].extras.Get("targetNames");
    for (size_t i = 0; i < names.ArrayLen(); ++i) {
      result.target_names.push_back(names.Get(static_cast<int>(i)).Get<std::string>());
    }
  }
  const size_t values = base.size();
  if (model.animations.empty()) {
    result.frames = Eigen::Map<const RowMatrixXf>(base.data(), 1, static_cast<Eigen::Index>(values));
    result.times = {0.0f};
    result.ok = true;
    return result;
  }
  const tinygltf::AnimationSampler& sampler = model.animations[0].samplers.at(0);
  result.times = detail::read_floats(model, sampler.input);
  const std::vector<float> weights = detail::read_floats(model, sampler.output);
  const size_t frames = result.times.size();
  result.frames.resize(static_cast<Eigen::Index>(frames), static_cast<Eigen::Index>(values));
  for (size_t t = 0; t < frames; ++t) {
    for (size_t v = 0; v < values; ++v) {
      double x = base[v];
      for (size_t k = 0; k < targets.size(); ++k) {
        x += static_cast<double>(weights[t * targets.size() + k]) * targets[k][v];
      }
      result.frames(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(v)) =
          static_cast<float>(x);
    }
  }
  result.ok = true;
  return result;
}

}  // namespace exvis::testing
