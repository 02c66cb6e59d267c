// glTF binary output: contents read back with tinygltf, and every mode passes the Khronos
// validator.
//
// The validator is the npm package gltf-validator, installed in the source tree by
//   npm install --prefix formats/tools/gltf_validator
// (or found through EXVIS_GLTF_VALIDATOR = path of validate.js). Without it the validation test
// fails and says how to install it.
#include "formats/gltf.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <tiny_gltf.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>

#include "base/file_util.h"
#include "formats/obj.h"
#include "tests/support/gltf_check.h"
#include "tests/support/test_data.h"

namespace exvis::formats {
namespace {

tinygltf::Model load(const std::string& bytes) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string error;
  std::string warning;
  const bool ok = loader.LoadBinaryFromMemory(&model, &error, &warning,
                                              reinterpret_cast<const unsigned char*>(bytes.data()),
                                              static_cast<unsigned int>(bytes.size()));
  EXPECT_TRUE(ok) << error << warning;
  return model;
}

// The float values of a (dense, tightly packed) float accessor.
std::vector<float> floats(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[static_cast<size_t>(accessor)];
  const int components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  std::vector<float> out(a.count * static_cast<size_t>(components), 0.0f);
  if (a.bufferView >= 0) {
    const tinygltf::BufferView& v = m.bufferViews[static_cast<size_t>(a.bufferView)];
    std::memcpy(out.data(), m.buffers[0].data.data() + v.byteOffset + a.byteOffset, out.size() * 4);
  }
  if (a.sparse.isSparse) {
    const tinygltf::BufferView& iv =
        m.bufferViews[static_cast<size_t>(a.sparse.indices.bufferView)];
    const tinygltf::BufferView& vv = m.bufferViews[static_cast<size_t>(a.sparse.values.bufferView)];
    for (int i = 0; i < a.sparse.count; ++i) {
      uint32_t index = 0;
      float value = 0;
      std::memcpy(&index, m.buffers[0].data.data() + iv.byteOffset + 4 * static_cast<size_t>(i), 4);
      std::memcpy(&value, m.buffers[0].data.data() + vv.byteOffset + 4 * static_cast<size_t>(i), 4);
      out[index] = value;
    }
  }
  return out;
}

// A small talking "face": a 6 x 5 grid of points (30 points, 40 triangles) whose lower rows move.
struct Grid {
  Frames frames;
  Topology topology;
};

Grid grid_face(int num_frames) {
  Grid g;
  const int w = 6;
  const int h = 5;
  g.frames.resize(num_frames, 3 * w * h);
  for (int t = 0; t < num_frames; ++t) {
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int i = y * w + x;
        const float open =
            y < 2 ? 4.0f * std::sin(0.3f * static_cast<float>(t)) * static_cast<float>(2 - y)
                  : 0.0f;
        g.frames(t, 3 * i) = 10.0f * static_cast<float>(x) - 25.0f;
        g.frames(t, 3 * i + 1) = 10.0f * static_cast<float>(y) - 20.0f - open;
        g.frames(t, 3 * i + 2) = 1400.0f + 0.5f * static_cast<float>(x * x);
      }
    }
  }
  g.topology.triangles.resize(2 * (w - 1) * (h - 1), 3);
  int f = 0;
  for (int y = 0; y + 1 < h; ++y) {
    for (int x = 0; x + 1 < w; ++x) {
      const int a = y * w + x;
      g.topology.triangles.row(f++) << a, a + 1, a + w + 1;
      g.topology.triangles.row(f++) << a, a + w + 1, a + w;
    }
  }
  return g;
}

// A shape model of the grid: mean + 3 components with known coefficients.
struct Model {
  Eigen::VectorXf mean;
  RowMatrixXf components;
  Eigen::MatrixXd coefficients;
};

Model grid_model(const Grid& g, int num_frames) {
  Model m;
  m.mean = g.frames.row(0).transpose();
  std::mt19937 rng(3);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  m.components = RowMatrixXf::NullaryExpr(3, g.frames.cols(), [&]() { return normal(rng); });
  m.coefficients.resize(num_frames, 3);
  for (int t = 0; t < num_frames; ++t) {
    m.coefficients.row(t) << std::sin(0.2 * t), 0.5 * std::cos(0.1 * t), 0.01 * t;
  }
  return m;
}

TEST(Glb, MorphTargetModeStoresMeanComponentsAndCoefficients) {
  const Grid g = grid_face(20);
  const Model m = grid_model(g, 20);
  GlbOptions options;
  options.position_scale = 0.001;
  StatusOr<std::string> bytes = glb_morph_targets(m.mean, m.components, m.coefficients, 29.97,
                                                  g.topology, {"open", "round", "smile"}, options);
  ASSERT_TRUE(bytes.ok()) << bytes.status().message();
  const tinygltf::Model model = load(*bytes);
  ASSERT_EQ(model.meshes.size(), 1u);
  const tinygltf::Primitive& p = model.meshes[0].primitives[0];
  EXPECT_EQ(p.mode, TINYGLTF_MODE_TRIANGLES);
  ASSERT_EQ(p.targets.size(), 3u);
  EXPECT_EQ(model.meshes[0].weights, std::vector<double>(3, 0.0));
  const tinygltf::Value& names = model.meshes[0].extras.Get("targetNames");
  ASSERT_TRUE(names.IsArray());
  ASSERT_EQ(names.ArrayLen(), 3u);
  EXPECT_EQ(names.Get(2).Get<std::string>(), "smile");

  // Frame t reconstructed as a viewer would: base + sum_k w_k(t) target_k = scale (mean + P^T b).
  const std::vector<float> base = floats(model, p.attributes.at("POSITION"));
  const tinygltf::Animation& anim = model.animations.at(0);
  EXPECT_EQ(anim.samplers[0].interpolation, "LINEAR");
  EXPECT_EQ(anim.channels[0].target_path, "weights");
  const std::vector<float> times = floats(model, anim.samplers[0].input);
  const std::vector<float> weights = floats(model, anim.samplers[0].output);
  ASSERT_EQ(times.size(), 20u);
  ASSERT_EQ(weights.size(), 60u);
  EXPECT_FLOAT_EQ(times[19], static_cast<float>(19 / 29.97));
  std::vector<std::vector<float>> targets;
  for (const auto& t : p.targets) targets.push_back(floats(model, t.at("POSITION")));
  for (int t : {0, 7, 19}) {
    const Eigen::VectorXf expected =
        0.001f *
        (m.mean + m.components.transpose() * m.coefficients.row(t).transpose().cast<float>());
    for (Eigen::Index i = 0; i < expected.size(); ++i) {
      float value = base[static_cast<size_t>(i)];
      for (size_t k = 0; k < 3; ++k)
        value += weights[static_cast<size_t>(t) * 3 + k] * targets[k][static_cast<size_t>(i)];
      EXPECT_NEAR(value, expected[i], 1e-6f) << "frame " << t << " value " << i;
    }
  }
  // min/max of the base POSITION are the extremes of the stored floats.
  const tinygltf::Accessor& pos = model.accessors[static_cast<size_t>(p.attributes.at("POSITION"))];
  ASSERT_EQ(pos.minValues.size(), 3u);
  EXPECT_DOUBLE_EQ(pos.minValues[0], static_cast<double>(0.001f * -25.0f));
  EXPECT_DOUBLE_EQ(pos.maxValues[2], static_cast<double>(0.001f * 1412.5f));
}

TEST(Glb, BakedModeReproducesEveryFrame) {
  const Grid g = grid_face(12);
  for (bool sparse : {false, true}) {
    GlbOptions options;
    options.max_dense_weights = sparse ? 0 : int64_t{1} << 22;
    options.baked_interpolation = WeightInterpolation::kStep;
    StatusOr<std::string> bytes = glb_baked(g.frames, 25.0, g.topology, options);
    ASSERT_TRUE(bytes.ok()) << bytes.status().message();
    const tinygltf::Model model = load(*bytes);
    const tinygltf::Primitive& p = model.meshes[0].primitives[0];
    ASSERT_EQ(p.targets.size(), 11u);
    const tinygltf::Animation& anim = model.animations.at(0);
    EXPECT_EQ(anim.samplers[0].interpolation, "STEP");
    const tinygltf::Accessor& w = model.accessors[static_cast<size_t>(anim.samplers[0].output)];
    EXPECT_EQ(w.sparse.isSparse, sparse);
    EXPECT_EQ(w.count, 12u * 11u);
    const std::vector<float> base = floats(model, p.attributes.at("POSITION"));
    const std::vector<float> weights = floats(model, anim.samplers[0].output);
    for (int t = 0; t < 12; ++t) {
      for (Eigen::Index i = 0; i < g.frames.cols(); ++i) {
        float value = base[static_cast<size_t>(i)];
        for (size_t k = 0; k < 11; ++k) {
          const float wk = weights[static_cast<size_t>(t) * 11 + k];
          if (wk != 0.0f)
            value += wk * floats(model, p.targets[k].at("POSITION"))[static_cast<size_t>(i)];
        }
        EXPECT_NEAR(value, g.frames(t, i), 2e-4f) << "frame " << t << " value " << i;
      }
    }
  }
  // One frame: a still mesh without animation.
  StatusOr<std::string> still = glb_baked(g.frames.topRows(1), 25.0, g.topology);
  ASSERT_TRUE(still.ok());
  const tinygltf::Model model = load(*still);
  EXPECT_TRUE(model.animations.empty());
  EXPECT_TRUE(model.meshes[0].primitives[0].targets.empty());
}

TEST(Glb, LandmarksWithoutTrianglesArePoints) {
  const Grid g = grid_face(5);
  StatusOr<std::string> bytes = glb_baked(g.frames, 30.0, Topology{});
  ASSERT_TRUE(bytes.ok()) << bytes.status().message();
  const tinygltf::Model model = load(*bytes);
  const tinygltf::Primitive& p = model.meshes[0].primitives[0];
  EXPECT_EQ(p.mode, TINYGLTF_MODE_POINTS);
  EXPECT_EQ(p.indices, -1);
  GlbOptions normals;
  normals.normals = true;
  bytes = glb_baked(g.frames, 30.0, Topology{}, normals);
  ASSERT_FALSE(bytes.ok());
  EXPECT_EQ(bytes.status().message(), "glTF: normals need triangles, and the topology has none");
}

TEST(Glb, NormalsAreUnitAndFollowTheFrames) {
  const Grid g = grid_face(6);
  GlbOptions options;
  options.normals = true;
  StatusOr<std::string> bytes = glb_baked(g.frames, 30.0, g.topology, options);
  ASSERT_TRUE(bytes.ok()) << bytes.status().message();
  const tinygltf::Model model = load(*bytes);
  const tinygltf::Primitive& p = model.meshes[0].primitives[0];
  const std::vector<float> n = floats(model, p.attributes.at("NORMAL"));
  for (size_t i = 0; i < n.size(); i += 3) {
    EXPECT_NEAR(Eigen::Vector3f(n[i], n[i + 1], n[i + 2]).norm(), 1.0f, 1e-5f);
  }
  // Vertex 0 (x = 0) sits where the surface z = 1400 + x^2 / 2 is flat: its normal is along z.
  EXPECT_GT(std::abs(n[2]), 0.99f);
  ASSERT_TRUE(p.targets[0].count("NORMAL"));
}

TEST(Glb, RefusesMismatchedShapes) {
  const Grid g = grid_face(4);
  const Model m = grid_model(g, 4);
  StatusOr<std::string> bytes =
      glb_morph_targets(m.mean.head(87), m.components, m.coefficients, 30.0, Topology{}, {});
  ASSERT_FALSE(bytes.ok());
  EXPECT_EQ(bytes.status().message(),
            "glTF: components are 3 x 90, expected 3 x 87 (the mean has 87 values)");
  bytes = glb_morph_targets(m.mean, m.components, m.coefficients.leftCols(2), 30.0, Topology{}, {});
  ASSERT_FALSE(bytes.ok());
  EXPECT_EQ(bytes.status().message(),
            "glTF: coefficients are 4 x 2, expected 3 columns (one per component)");
  bytes = glb_morph_targets(m.mean, m.components, m.coefficients, 30.0, Topology{}, {"a"});
  ASSERT_FALSE(bytes.ok());
  EXPECT_EQ(bytes.status().message(), "glTF: 1 target names for 3 components");
  Topology bad = g.topology;
  bad.triangles(3, 1) = 30;
  bytes = glb_baked(g.frames, 30.0, bad);
  ASSERT_FALSE(bytes.ok());
  EXPECT_EQ(bytes.status().message(), "glTF: triangle indices must be in [0, 30), found 0 to 30");
  Eigen::MatrixXd nan = m.coefficients;
  nan(2, 1) = std::nan("");
  bytes = glb_morph_targets(m.mean, m.components, nan, 30.0, Topology{}, {});
  ASSERT_FALSE(bytes.ok());
  EXPECT_EQ(bytes.status().message(), "glTF: coefficients of frame 2 are not all finite");
  bytes = glb_baked(g.frames, 0.0, g.topology);
  ASSERT_FALSE(bytes.ok());
  EXPECT_EQ(bytes.status().message(), "glTF: frame rate must be positive, got 0");
  testing::TempDir dir;
  Status s = write_glb_baked(dir / "x.glb", g.frames, -1.0, g.topology);
  EXPECT_EQ(s.message(), (dir / "x.glb").string() + ": glTF: frame rate must be positive, got -1");
  EXPECT_FALSE(std::filesystem::exists(dir / "x.glb"));
}

// --- Khronos validator ---------------------------------------------------------------------

TEST(GlbValidator, EveryModePassesTheKhronosValidator) {
  std::string why_not;
  const std::optional<std::filesystem::path> script = testing::validator_script(why_not);
  ASSERT_TRUE(script.has_value()) << why_not;

  testing::TempDir dir;
  std::vector<std::filesystem::path> files;
  const Grid g = grid_face(30);
  const Model m = grid_model(g, 30);
  GlbOptions mm;
  mm.position_scale = 0.001;
  mm.camera_to_gltf_axes = true;
  GlbOptions with_normals = mm;
  with_normals.normals = true;
  GlbOptions sparse = mm;
  sparse.max_dense_weights = 0;
  auto add = [&](const std::string& name, const Status& s) {
    ASSERT_TRUE(s.ok()) << name << ": " << s.message();
    files.push_back(dir / name);
  };
  add("morph_triangles.glb",
      write_glb_morph_targets(dir / "morph_triangles.glb", m.mean, m.components, m.coefficients,
                              30.0, g.topology, {}, mm));
  add("morph_normals.glb",
      write_glb_morph_targets(dir / "morph_normals.glb", m.mean, m.components, m.coefficients, 30.0,
                              g.topology, {}, with_normals));
  add("morph_points.glb",
      write_glb_morph_targets(dir / "morph_points.glb", m.mean, m.components, m.coefficients, 30.0,
                              Topology{}, {"a", "b", "c"}, mm));
  add("baked_triangles.glb",
      write_glb_baked(dir / "baked_triangles.glb", g.frames, 30.0, g.topology, mm));
  add("baked_normals.glb",
      write_glb_baked(dir / "baked_normals.glb", g.frames, 30.0, g.topology, with_normals));
  add("baked_points.glb",
      write_glb_baked(dir / "baked_points.glb", g.frames, 30.0, Topology{}, mm));
  add("baked_sparse.glb",
      write_glb_baked(dir / "baked_sparse.glb", g.frames, 30.0, g.topology, sparse));
  add("still.glb", write_glb_baked(dir / "still.glb", g.frames.topRows(1), 30.0, g.topology, mm));
  if (auto data = testing::shared_data_dir()) {
    // The real MediaPipe face topology, animated by baked frames and by morph targets.
    StatusOr<Sequence> face = read_obj(*data / "mesh" / "mediapipe_canonical_face.obj");
    ASSERT_TRUE(face.ok()) << face.status().message();
    Frames frames = face->frames.replicate(8, 1);
    for (int t = 0; t < 8; ++t) frames.row(t) *= 1.0f + 0.01f * static_cast<float>(t);
    GlbOptions cm;
    cm.position_scale = 0.01;  // the canonical face is in cm
    cm.normals = true;
    add("mediapipe_baked.glb",
        write_glb_baked(dir / "mediapipe_baked.glb", frames, 30.0, face->topology, cm));
    RowMatrixXf components = (frames.bottomRows(2).rowwise() - face->frames.row(0));
    Eigen::MatrixXd coefficients = Eigen::MatrixXd::Random(8, 2);
    add("mediapipe_morph.glb",
        write_glb_morph_targets(dir / "mediapipe_morph.glb", face->frames.row(0).transpose(),
                                components, coefficients, 30.0, face->topology, {}, cm));
  }

  const nlohmann::json reports = testing::validate_gltf(*script, files, dir.path());
  ASSERT_TRUE(reports.is_array());
  ASSERT_EQ(reports.size(), files.size());
  for (const nlohmann::json& report : reports) {
    testing::expect_clean_gltf_report(report);
    // The validator saw the mesh, and (except for the still mesh) the animated morph targets.
    const std::string uri = report.value("uri", "?");
    const nlohmann::json& info = report.at("info");
    EXPECT_EQ(info.at("animationCount").get<int>(), uri == "still.glb" ? 0 : 1) << uri;
    EXPECT_EQ(info.at("hasMorphTargets").get<bool>(), uri != "still.glb") << uri;
  }
}

}  // namespace
}  // namespace exvis::formats
