// glTF 2.0 binary writer (morph-target and baked animations) on tinygltf.
#include "formats/gltf.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include "base/file_util.h"
#include "formats/text_scan.h"

namespace exvis::formats {
namespace {

// A .glb chunk length is a uint32; keep clear of it.
constexpr size_t kMaxBufferBytes = size_t{4000} * 1024 * 1024;

// Assembles the single binary buffer of a .glb and the views and accessors into it.
class GlbBuilder {
 public:
  explicit GlbBuilder(size_t expected_bytes) {
    model_.asset.version = "2.0";
    model_.asset.generator = "exvis";
    model_.buffers.emplace_back();
    data().reserve(expected_bytes);
  }

  tinygltf::Model& model() { return model_; }
  size_t size() { return data().size(); }

  // Appends `bytes` zero bytes at a 4-byte boundary (glTF aligns accessors to their component
  // size; 4 covers float and uint32) as a new buffer view; returns {view, pointer to fill}.
  std::pair<int, unsigned char*> add_view(size_t bytes, int target) {
    std::vector<unsigned char>& d = data();
    d.resize((d.size() + 3) / 4 * 4, 0);
    const size_t offset = d.size();
    d.resize(offset + bytes, 0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = bytes;
    view.target = target;
    model_.bufferViews.push_back(view);
    return {static_cast<int>(model_.bufferViews.size() - 1), d.data() + offset};
  }

  // A VEC3 float accessor of `count` points, filled by `fill(float* xyz)`; min and max are those
  // of the stored floats, as the validator checks them exactly.
  template <typename Fill>
  int add_vec3(size_t count, Fill fill, bool min_max) {
    auto [view, bytes] = add_view(count * 3 * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
    float* xyz = reinterpret_cast<float*>(bytes);
    fill(xyz);
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.count = count;
    a.type = TINYGLTF_TYPE_VEC3;
    if (min_max) {
      a.minValues.assign(3, std::numeric_limits<double>::infinity());
      a.maxValues.assign(3, -std::numeric_limits<double>::infinity());
      for (size_t i = 0; i < count; ++i) {
        for (size_t k = 0; k < 3; ++k) {
          a.minValues[k] = std::min(a.minValues[k], static_cast<double>(xyz[3 * i + k]));
          a.maxValues[k] = std::max(a.maxValues[k], static_cast<double>(xyz[3 * i + k]));
        }
      }
    }
    return add_accessor(std::move(a));
  }

  // A SCALAR float accessor (no vertex target: animation data).
  int add_scalars(const std::vector<float>& values, bool min_max) {
    auto [view, bytes] = add_view(values.size() * sizeof(float), 0);
    std::memcpy(bytes, values.data(), values.size() * sizeof(float));
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.count = values.size();
    a.type = TINYGLTF_TYPE_SCALAR;
    if (min_max && !values.empty()) {
      a.minValues = {*std::min_element(values.begin(), values.end())};
      a.maxValues = {*std::max_element(values.begin(), values.end())};
    }
    return add_accessor(std::move(a));
  }

  int add_indices(const Topology& topology) {
    const size_t count = static_cast<size_t>(topology.triangles.size());
    auto [view, bytes] = add_view(count * sizeof(uint32_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    uint32_t* out = reinterpret_cast<uint32_t*>(bytes);
    for (Eigen::Index f = 0; f < topology.triangles.rows(); ++f) {
      for (int k = 0; k < 3; ++k) *out++ = static_cast<uint32_t>(topology.triangles(f, k));
    }
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.count = count;
    a.type = TINYGLTF_TYPE_SCALAR;
    return add_accessor(std::move(a));
  }

  // `count` float scalars, all zero but `values` at the increasing `indices` (a sparse accessor).
  int add_sparse_scalars(size_t count, const std::vector<uint32_t>& indices,
                         const std::vector<float>& values) {
    auto [index_view, index_bytes] = add_view(indices.size() * sizeof(uint32_t), 0);
    std::memcpy(index_bytes, indices.data(), indices.size() * sizeof(uint32_t));
    auto [value_view, value_bytes] = add_view(values.size() * sizeof(float), 0);
    std::memcpy(value_bytes, values.data(), values.size() * sizeof(float));
    tinygltf::Accessor a;
    a.bufferView = -1;  // all zeros but the sparse values
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.count = count;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.sparse.isSparse = true;
    a.sparse.count = static_cast<int>(indices.size());
    a.sparse.indices.bufferView = index_view;
    a.sparse.indices.byteOffset = 0;
    a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.sparse.values.bufferView = value_view;
    a.sparse.values.byteOffset = 0;
    return add_accessor(std::move(a));
  }

  // Node 0 in scene 0 showing `mesh`, and the animation of its weights, if any.
  void finish(tinygltf::Mesh mesh, const GlbOptions& options, int times, int weights,
              WeightInterpolation interpolation) {
    model_.meshes.push_back(std::move(mesh));
    tinygltf::Node node;
    node.mesh = 0;
    node.name = options.name;
    if (options.camera_to_gltf_axes) node.rotation = {1.0, 0.0, 0.0, 0.0};  // (x, y, z, w)
    model_.nodes.push_back(node);
    tinygltf::Scene scene;
    scene.nodes = {0};
    model_.scenes.push_back(scene);
    model_.defaultScene = 0;
    if (times >= 0) {
      tinygltf::AnimationSampler sampler;
      sampler.input = times;
      sampler.output = weights;
      sampler.interpolation = interpolation == WeightInterpolation::kStep ? "STEP" : "LINEAR";
      tinygltf::AnimationChannel channel;
      channel.sampler = 0;
      channel.target_node = 0;
      channel.target_path = "weights";
      tinygltf::Animation animation;
      animation.name = options.name;
      animation.samplers.push_back(sampler);
      animation.channels.push_back(channel);
      model_.animations.push_back(animation);
    }
    data().resize((data().size() + 3) / 4 * 4, 0);
  }

  StatusOr<std::string> serialize() {
    if (data().size() > kMaxBufferBytes) {
      return invalid_input("glTF: " + std::to_string(data().size()) +
                           " bytes of data do not fit in one .glb (at most 4 GB)");
    }
    std::ostringstream out;
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&model_, out, false, true) || !out) {
      return internal_error("glTF: tinygltf could not serialise the model");
    }
    return std::move(out).str();
  }

 private:
  std::vector<unsigned char>& data() { return model_.buffers[0].data; }
  int add_accessor(tinygltf::Accessor a) {
    model_.accessors.push_back(std::move(a));
    return static_cast<int>(model_.accessors.size() - 1);
  }

  tinygltf::Model model_;
};

// Area-weighted vertex normals of `positions` (3n floats) into `normals` (3n floats); `sums` is
// scratch of 3n doubles. A vertex in no (or only degenerate) triangles gets +z, a unit vector.
void vertex_normals(const float* positions, const Topology& topology, std::vector<double>& sums,
                    float* normals) {
  std::fill(sums.begin(), sums.end(), 0.0);
  const size_t n = sums.size() / 3;
  for (Eigen::Index f = 0; f < topology.triangles.rows(); ++f) {
    const int a = topology.triangles(f, 0);
    const int b = topology.triangles(f, 1);
    const int c = topology.triangles(f, 2);
    auto p = [&](int i) {
      return Eigen::Vector3d(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
    };
    const Eigen::Vector3d face = (p(b) - p(a)).cross(p(c) - p(a));  // |face| = 2 x area
    for (int i : {a, b, c}) {
      for (int k = 0; k < 3; ++k)
        sums[3 * static_cast<size_t>(i) + static_cast<size_t>(k)] += face[k];
    }
  }
  for (size_t i = 0; i < n; ++i) {
    Eigen::Vector3d v(sums[3 * i], sums[3 * i + 1], sums[3 * i + 2]);
    const double norm = v.norm();
    v = norm > 0.0 ? Eigen::Vector3d(v / norm) : Eigen::Vector3d::UnitZ();
    for (int k = 0; k < 3; ++k) normals[3 * i + static_cast<size_t>(k)] = static_cast<float>(v[k]);
  }
}

Status check_common(Eigen::Index values, double frame_rate, const Topology& topology,
                    const GlbOptions& options) {
  if (values == 0 || values % 3 != 0) {
    return invalid_input("glTF: " + std::to_string(values) +
                         " values per shape, expected 3 per point (x, y, z)");
  }
  if (!(frame_rate > 0.0) || !std::isfinite(frame_rate)) {
    return invalid_input("glTF: frame rate must be positive, got " + format_number(frame_rate));
  }
  if (!(options.position_scale > 0.0) || !std::isfinite(options.position_scale)) {
    return invalid_input("glTF: position scale must be positive, got " +
                         format_number(options.position_scale));
  }
  const Eigen::Index n = values / 3;
  if (n > std::numeric_limits<uint32_t>::max()) return invalid_input("glTF: too many points");
  if (!topology.empty() &&
      (topology.triangles.minCoeff() < 0 || topology.triangles.maxCoeff() >= n)) {
    return invalid_input("glTF: triangle indices must be in [0, " + std::to_string(n) +
                         "), found " + std::to_string(topology.triangles.minCoeff()) + " to " +
                         std::to_string(topology.triangles.maxCoeff()));
  }
  if (options.normals && topology.empty()) {
    return invalid_input("glTF: normals need triangles, and the topology has none");
  }
  return ok_status();
}

tinygltf::Value names_extras(const std::vector<std::string>& names) {
  tinygltf::Value::Array array;
  for (const std::string& name : names) array.emplace_back(name);
  tinygltf::Value::Object extras;
  extras["targetNames"] = tinygltf::Value(std::move(array));
  return tinygltf::Value(std::move(extras));
}

tinygltf::Primitive base_primitive(GlbBuilder& b, const Topology& topology, int positions,
                                   int normals) {
  tinygltf::Primitive p;
  p.attributes["POSITION"] = positions;
  if (normals >= 0) p.attributes["NORMAL"] = normals;
  if (topology.empty()) {
    p.mode = TINYGLTF_MODE_POINTS;
  } else {
    p.mode = TINYGLTF_MODE_TRIANGLES;
    p.indices = b.add_indices(topology);
  }
  return p;
}

std::vector<float> key_times(Eigen::Index count, double frame_rate) {
  std::vector<float> times(static_cast<size_t>(count));
  for (Eigen::Index t = 0; t < count; ++t) {
    times[static_cast<size_t>(t)] = static_cast<float>(static_cast<double>(t) / frame_rate);
  }
  return times;
}

}  // namespace

StatusOr<std::string> glb_morph_targets(const Eigen::Ref<const Eigen::VectorXf>& mean,
                                        const Eigen::Ref<const RowMatrixXf>& components,
                                        const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                        double frame_rate, const Topology& topology,
                                        const std::vector<std::string>& target_names,
                                        const GlbOptions& options) {
  if (Status s = check_common(mean.size(), frame_rate, topology, options); !s.ok()) return s;
  const Eigen::Index num_targets = components.rows();
  const Eigen::Index num_frames = coefficients.rows();
  if (num_targets == 0) return invalid_input("glTF: no components to write as morph targets");
  if (components.cols() != mean.size()) {
    return invalid_input("glTF: components are " + std::to_string(num_targets) + " x " +
                         std::to_string(components.cols()) + ", expected " +
                         std::to_string(num_targets) + " x " + std::to_string(mean.size()) +
                         " (the mean has " + std::to_string(mean.size()) + " values)");
  }
  if (coefficients.cols() != num_targets) {
    return invalid_input("glTF: coefficients are " + std::to_string(num_frames) + " x " +
                         std::to_string(coefficients.cols()) + ", expected " +
                         std::to_string(num_targets) + " columns (one per component)");
  }
  if (num_frames == 0) return invalid_input("glTF: coefficients have no frames");
  if (!target_names.empty() && static_cast<Eigen::Index>(target_names.size()) != num_targets) {
    return invalid_input("glTF: " + std::to_string(target_names.size()) + " target names for " +
                         std::to_string(num_targets) + " components");
  }
  if (!mean.allFinite())
    return invalid_input("glTF: the mean shape has values that are not finite");
  for (Eigen::Index k = 0; k < num_targets; ++k) {
    if (!components.row(k).allFinite()) {
      return invalid_input("glTF: component " + std::to_string(k) +
                           " has values that are not finite");
    }
  }
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    if (!coefficients.row(t).allFinite()) {
      return invalid_input("glTF: coefficients of frame " + std::to_string(t) +
                           " are not all finite");
    }
  }

  const size_t n = static_cast<size_t>(mean.size() / 3);
  const float scale = static_cast<float>(options.position_scale);
  const size_t vec3_bytes = n * 12;
  GlbBuilder b(vec3_bytes * static_cast<size_t>(num_targets + 1) * (options.normals ? 2 : 1) +
               static_cast<size_t>(topology.triangles.size()) * 4 +
               static_cast<size_t>(num_frames * (num_targets + 1)) * 4 + 64);
  std::vector<float> base(3 * n);
  for (size_t i = 0; i < 3 * n; ++i) base[i] = scale * mean[static_cast<Eigen::Index>(i)];
  const int positions = b.add_vec3(
      n, [&](float* xyz) { std::copy(base.begin(), base.end(), xyz); }, true);
  int normals = -1;
  std::vector<double> sums(3 * n);
  std::vector<float> base_normals;
  std::vector<float> moved;
  std::vector<float> moved_normals;
  if (options.normals) {
    base_normals.resize(3 * n);
    moved.resize(3 * n);
    moved_normals.resize(3 * n);
    vertex_normals(base.data(), topology, sums, base_normals.data());
    normals = b.add_vec3(
        n, [&](float* xyz) { std::copy(base_normals.begin(), base_normals.end(), xyz); }, false);
  }
  tinygltf::Mesh mesh;
  mesh.name = options.name;
  tinygltf::Primitive primitive = base_primitive(b, topology, positions, normals);
  // The size of the mean shape, for the finite-difference step of the normal changes.
  const double extent = static_cast<double>(
      (Eigen::Map<const Eigen::Matrix3Xf>(base.data(), 3, static_cast<Eigen::Index>(n))
           .rowwise()
           .maxCoeff() -
       Eigen::Map<const Eigen::Matrix3Xf>(base.data(), 3, static_cast<Eigen::Index>(n))
           .rowwise()
           .minCoeff())
          .norm());
  for (Eigen::Index k = 0; k < num_targets; ++k) {
    std::map<std::string, int> target;
    target["POSITION"] = b.add_vec3(
        n,
        [&](float* xyz) {
          for (size_t i = 0; i < 3 * n; ++i)
            xyz[i] = scale * components(k, static_cast<Eigen::Index>(i));
        },
        true);
    if (options.normals) {
      // d(normal)/d(weight) by a step that moves the farthest vertex 1e-3 of the shape's size.
      const double largest = static_cast<double>(scale * components.row(k).cwiseAbs().maxCoeff());
      const double step = largest > 0.0 ? 1e-3 * std::max(extent, 1e-12) / largest : 1.0;
      for (size_t i = 0; i < 3 * n; ++i) {
        moved[i] = base[i] +
                   static_cast<float>(step) * scale * components(k, static_cast<Eigen::Index>(i));
      }
      vertex_normals(moved.data(), topology, sums, moved_normals.data());
      target["NORMAL"] = b.add_vec3(
          n,
          [&](float* xyz) {
            for (size_t i = 0; i < 3 * n; ++i) {
              xyz[i] = static_cast<float>((moved_normals[i] - base_normals[i]) / step);
            }
          },
          false);
    }
    primitive.targets.push_back(std::move(target));
  }
  mesh.primitives.push_back(std::move(primitive));
  mesh.weights.assign(static_cast<size_t>(num_targets), 0.0);
  std::vector<std::string> names = target_names;
  if (names.empty()) {
    for (Eigen::Index k = 0; k < num_targets; ++k)
      names.push_back("component_" + std::to_string(k + 1));
  }
  mesh.extras = names_extras(names);

  const int times = b.add_scalars(key_times(num_frames, frame_rate), true);
  std::vector<float> weights(static_cast<size_t>(num_frames * num_targets));
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    for (Eigen::Index k = 0; k < num_targets; ++k) {
      weights[static_cast<size_t>(t * num_targets + k)] = static_cast<float>(coefficients(t, k));
    }
  }
  const int weight_accessor = b.add_scalars(weights, false);
  b.finish(std::move(mesh), options, times, weight_accessor, WeightInterpolation::kLinear);
  return b.serialize();
}

StatusOr<std::string> glb_baked(const Eigen::Ref<const Frames>& frames, double frame_rate,
                                const Topology& topology, const GlbOptions& options) {
  if (Status s = check_common(frames.cols(), frame_rate, topology, options); !s.ok()) return s;
  const Eigen::Index num_frames = frames.rows();
  if (num_frames == 0) return invalid_input("glTF: no frames to write");
  for (Eigen::Index t = 0; t < num_frames; ++t) {
    if (!frames.row(t).allFinite()) {
      return invalid_input("glTF: frame " + std::to_string(t) + " has values that are not finite");
    }
  }
  const size_t n = static_cast<size_t>(frames.cols() / 3);
  const float scale = static_cast<float>(options.position_scale);
  const Eigen::Index num_targets = num_frames - 1;  // frame 0 is the base mesh
  const size_t num_weights = static_cast<size_t>(num_frames) * static_cast<size_t>(num_targets);
  const bool sparse = static_cast<int64_t>(num_weights) > options.max_dense_weights;
  const size_t vec3_bytes = n * 12;
  const size_t expected = vec3_bytes * static_cast<size_t>(num_frames) * (options.normals ? 2 : 1) +
                          static_cast<size_t>(topology.triangles.size()) * 4 +
                          (sparse ? static_cast<size_t>(num_frames) * 12 : num_weights * 4) + 64;
  if (expected > kMaxBufferBytes) {
    return invalid_input("glTF: " + std::to_string(num_frames) + " frames of " + std::to_string(n) +
                         " points need " + std::to_string(expected) +
                         " bytes, more than one .glb holds (4 GB); write shorter pieces or use "
                         "morph-target mode");
  }
  GlbBuilder b(expected);
  const float* first = frames.row(0).data();
  const int positions = b.add_vec3(
      n,
      [&](float* xyz) {
        for (size_t i = 0; i < 3 * n; ++i) xyz[i] = scale * first[i];
      },
      true);
  int normals = -1;
  std::vector<double> sums(3 * n);
  std::vector<float> scratch;  // one frame's scaled positions, reused for every frame
  std::vector<float> base_normals;
  std::vector<float> frame_normals;
  if (options.normals) {
    scratch.resize(3 * n);
    base_normals.resize(3 * n);
    frame_normals.resize(3 * n);
    for (size_t i = 0; i < 3 * n; ++i) scratch[i] = scale * first[i];
    vertex_normals(scratch.data(), topology, sums, base_normals.data());
    normals = b.add_vec3(
        n, [&](float* xyz) { std::copy(base_normals.begin(), base_normals.end(), xyz); }, false);
  }
  tinygltf::Mesh mesh;
  mesh.name = options.name;
  tinygltf::Primitive primitive = base_primitive(b, topology, positions, normals);
  std::vector<std::string> names;
  for (Eigen::Index t = 1; t < num_frames; ++t) {
    const float* row = frames.row(t).data();
    std::map<std::string, int> target;
    target["POSITION"] = b.add_vec3(
        n,
        [&](float* xyz) {
          for (size_t i = 0; i < 3 * n; ++i) xyz[i] = scale * row[i] - scale * first[i];
        },
        true);
    if (options.normals) {
      for (size_t i = 0; i < 3 * n; ++i) scratch[i] = scale * row[i];
      vertex_normals(scratch.data(), topology, sums, frame_normals.data());
      target["NORMAL"] = b.add_vec3(
          n,
          [&](float* xyz) {
            for (size_t i = 0; i < 3 * n; ++i) xyz[i] = frame_normals[i] - base_normals[i];
          },
          false);
    }
    primitive.targets.push_back(std::move(target));
    names.push_back("frame_" + std::to_string(t));
  }
  mesh.primitives.push_back(std::move(primitive));
  if (num_targets == 0) {  // one frame: a still mesh
    b.finish(std::move(mesh), options, -1, -1, options.baked_interpolation);
    return b.serialize();
  }
  mesh.weights.assign(static_cast<size_t>(num_targets), 0.0);
  mesh.extras = names_extras(names);

  // Key t shows frame t: all weights 0 at t = 0, then weight 1 on target t - 1.
  const int times = b.add_scalars(key_times(num_frames, frame_rate), true);
  int weights = -1;
  if (sparse) {
    std::vector<uint32_t> indices;
    std::vector<float> ones(static_cast<size_t>(num_targets), 1.0f);
    for (Eigen::Index t = 1; t < num_frames; ++t) {
      indices.push_back(static_cast<uint32_t>(t * num_targets + (t - 1)));
    }
    weights = b.add_sparse_scalars(num_weights, indices, ones);
  } else {
    std::vector<float> dense(num_weights, 0.0f);
    for (Eigen::Index t = 1; t < num_frames; ++t)
      dense[static_cast<size_t>(t * num_targets + (t - 1))] = 1.0f;
    weights = b.add_scalars(dense, false);
  }
  b.finish(std::move(mesh), options, times, weights, options.baked_interpolation);
  return b.serialize();
}

Status write_glb_morph_targets(const std::filesystem::path& path,
                               const Eigen::Ref<const Eigen::VectorXf>& mean,
                               const Eigen::Ref<const RowMatrixXf>& components,
                               const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                               double frame_rate, const Topology& topology,
                               const std::vector<std::string>& target_names,
                               const GlbOptions& options) {
  StatusOr<std::string> bytes = glb_morph_targets(mean, components, coefficients, frame_rate,
                                                  topology, target_names, options);
  if (!bytes.ok()) return bytes.status().with_context(path.string());
  return write_file_atomically(path, *bytes);
}

Status write_glb_baked(const std::filesystem::path& path, const Eigen::Ref<const Frames>& frames,
                       double frame_rate, const Topology& topology, const GlbOptions& options) {
  StatusOr<std::string> bytes = glb_baked(frames, frame_rate, topology, options);
  if (!bytes.ok()) return bytes.status().with_context(path.string());
  return write_file_atomically(path, *bytes);
}

Status write_glb_baked(const std::filesystem::path& path, const Sequence& sequence,
                       const GlbOptions& options) {
  return write_glb_baked(path, sequence.frames, sequence.frame_rate, sequence.topology, options);
}

}  // namespace exvis::formats
