// Saving and loading expression bundles (bundle.yaml + .npy arrays).
#include "models/bundle/bundle.h"

#include <cstdio>
#include <tuple>
#include <system_error>

#include <yaml-cpp/yaml.h>

#include "base/file_util.h"
#include "base/npy.h"
#include "base/sha256.h"
#include "base/yaml_reader.h"
#include "models/bundle/arrays.h"

namespace exvis::bundle {
namespace {

namespace fs = std::filesystem;
using expression::ExpressionModel;

void emit_numbers(YAML::Emitter& out, const Eigen::Ref<const Eigen::VectorXd>& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < v.size(); ++i) out << exact(v(i));
  out << YAML::EndSeq;
}

void emit_signature(YAML::Emitter& out, const expression::Signature& sig,
                    const expression::IcStats& stats) {
  out << YAML::BeginMap;
  out << YAML::Key << "frames" << YAML::Value << sig.frames;
  out << YAML::Key << "energy" << YAML::Value;
  emit_numbers(out, sig.energy);
  out << YAML::Key << "amplitude" << YAML::Value;
  emit_numbers(out, sig.amplitude);
  out << YAML::Key << "movement_energy" << YAML::Value;
  emit_numbers(out, stats.movement_energy);
  out << YAML::EndMap;
}

std::string solver_name(shape::PcaOptions::Solver s) {
  switch (s) {
    case shape::PcaOptions::Solver::kAuto: return "auto";
    case shape::PcaOptions::Solver::kExact: return "exact";
    case shape::PcaOptions::Solver::kRandomized: return "randomized";
  }
  return "auto";
}

void emit_input(YAML::Emitter& out, const char* key, const InputFile& f) {
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "path"
      << YAML::Value << f.path << YAML::Key << "sha256" << YAML::Value << f.sha256 << YAML::EndMap;
}

void emit_training(YAML::Emitter& out, const Provenance& p) {
  const expression::TrainingOptions& o = p.options;
  out << YAML::Key << "training" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "pairs" << YAML::Value << YAML::BeginSeq;
  for (const PairRecord& r : p.pairs) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << r.name;
    emit_input(out, "neutral", r.neutral);
    emit_input(out, "expressive", r.expressive);
    if (r.annotation) emit_input(out, "annotation", *r.annotation);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "neutral_frames" << YAML::Value << p.neutral_frames;
  out << YAML::Key << "expressive_frames" << YAML::Value << p.expressive_frames;
  out << YAML::Key << "pca" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "components" << YAML::Value << o.pca.components;
  out << YAML::Key << "variance_fraction" << YAML::Value << exact(o.pca.variance_fraction);
  out << YAML::Key << "solver" << YAML::Value << solver_name(o.pca.solver);
  out << YAML::Key << "seed" << YAML::Value << o.pca.seed << YAML::EndMap;
  out << YAML::Key << "dtw" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "band" << YAML::Value << exact(o.dtw.band);
  out << YAML::Key << "diagonal_weight" << YAML::Value << exact(o.dtw.diagonal_weight);
  out << YAML::Key << "vertical_weight" << YAML::Value << exact(o.dtw.vertical_weight);
  out << YAML::Key << "horizontal_weight" << YAML::Value << exact(o.dtw.horizontal_weight)
      << YAML::EndMap;
  out << YAML::Key << "ica" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "algorithm" << YAML::Value
      << (o.ica.algorithm == ica::IcaAlgorithm::kParallel ? "parallel" : "deflation");
  out << YAML::Key << "contrast" << YAML::Value
      << (o.ica.contrast == ica::IcaContrast::kLogcosh ? "logcosh"
          : o.ica.contrast == ica::IcaContrast::kExp   ? "exp"
                                                       : "cube");
  out << YAML::Key << "alpha" << YAML::Value << exact(o.ica.alpha);
  out << YAML::Key << "max_iterations" << YAML::Value << o.ica.max_iterations;
  out << YAML::Key << "tolerance" << YAML::Value << exact(o.ica.tolerance);
  out << YAML::Key << "seed" << YAML::Value << o.ica.seed;
  out << YAML::Key << "iterations" << YAML::Value << p.ica_iterations;
  out << YAML::Key << "converged" << YAML::Value << p.ica_converged << YAML::EndMap;
  out << YAML::Key << "exvis_version" << YAML::Value << p.exvis_version;
  out << YAML::Key << "date" << YAML::Value << p.date;
  out << YAML::EndMap;
}

Status check_model(const ExpressionModel& m) {
  const Eigen::Index k = m.shape.size();
  if (k == 0 || m.unmixing.rows() != k || m.unmixing.cols() != k || m.mixing.rows() != k ||
      m.mixing.cols() != k || m.origin.size() != k || m.weights.size() != k ||
      static_cast<Eigen::Index>(m.flips.size()) != k) {
    return invalid_input("the '" + m.expression + "' model is incomplete: " + std::to_string(k) +
                         " shape components, W " + std::to_string(m.unmixing.rows()) + "x" +
                         std::to_string(m.unmixing.cols()) + ", " + std::to_string(m.weights.size()) +
                         " weights");
  }
  return ok_status();
}

std::string shape_yaml(const fs::path& folder, const shape::ShapeModel& s, Status& status) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "schema_version" << YAML::Value << kSchemaVersion;
  out << YAML::Key << "kind" << YAML::Value << "exvis.shape";
  out << YAML::Key << "total_variance" << YAML::Value << exact(s.total_variance);
  out << YAML::Key << "arrays" << YAML::Value << YAML::BeginMap;
  status = emit_shape_arrays(out, folder, s);
  out << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

// ---------------------------------------------------------------- loading

StatusOr<Eigen::VectorXd> vector_of(const yaml::MapReader& m, std::string_view key, Eigen::Index k) {
  StatusOr<std::vector<double>> v = m.numbers(key);
  if (!v.ok()) return v.status();
  if (static_cast<Eigen::Index>(v->size()) != k) {
    return invalid_input(m.where(key) + ": " + std::to_string(v->size()) + " values, expected " +
                         std::to_string(k) + " (one per component)");
  }
  return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v->data(), k));
}

Status load_signature(const yaml::MapReader& m, Eigen::Index k, expression::Signature& sig,
                      expression::IcStats& stats) {
  if (Status s = m.check_keys({"frames", "energy", "amplitude", "movement_energy"}); !s.ok()) {
    return s;
  }
  StatusOr<int64_t> frames = m.integer("frames");
  if (!frames.ok()) return frames.status();
  sig.frames = *frames;
  for (auto [key, target] : {std::pair<const char*, Eigen::VectorXd*>{"energy", &sig.energy},
                             {"amplitude", &sig.amplitude},
                             {"movement_energy", &stats.movement_energy}}) {
    StatusOr<Eigen::VectorXd> v = vector_of(m, key, k);
    if (!v.ok()) return v.status();
    *target = std::move(*v);
  }
  return ok_status();
}

}  // namespace

Status save_bundle(const Bundle& bundle, const fs::path& folder, const SaveOptions& options) {
  const ExpressionModel& m = bundle.model;
  if (Status s = check_model(m); !s.ok()) return s;
  std::error_code ec;
  if (fs::exists(folder, ec) && !options.overwrite) {
    return invalid_input("'" + folder.string() + "' exists already; not overwriting it (use --force)");
  }
  StatusOr<StagedFolder> staged = StagedFolder::create(folder);
  if (!staged.ok()) return staged.status();
  const fs::path temp = staged->path();
  auto fail = [&](Status s) { return s.with_context("saving '" + folder.string() + "'"); };

  const Eigen::Index k = m.shape.size();
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "schema_version" << YAML::Value << kSchemaVersion;
  out << YAML::Key << "kind" << YAML::Value << "exvis.expression";
  out << YAML::Key << "expression" << YAML::Value << m.expression;
  out << YAML::Key << "default_mode" << YAML::Value
      << std::string(expression::transform_mode_name(bundle.default_mode));
  out << YAML::Key << "dimensions" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "values" << YAML::Value << m.shape.dims();
  out << YAML::Key << "points" << YAML::Value << m.shape.dims() / 3;
  out << YAML::Key << "components" << YAML::Value << k << YAML::EndMap;

  out << YAML::Key << "arrays" << YAML::Value << YAML::BeginMap;
  Status st;
  if (!options.shared_shape) st = emit_shape_arrays(out, temp, m.shape);
  if (st.ok()) st = emit_array(out, temp, "ica_unmixing", npy::from_matrix(RowMatrixXd(m.unmixing)));
  if (st.ok()) st = emit_array(out, temp, "ica_mixing", npy::from_matrix(RowMatrixXd(m.mixing)));
  if (st.ok()) st = emit_array(out, temp, "ica_origin", npy::from_vector(m.origin));
  if (st.ok() && !bundle.alignment.empty()) {
    st = emit_array(out, temp, "alignment_reference", npy::from_vector(bundle.alignment.reference));
  }
  if (st.ok() && !bundle.topology.empty()) {
    st = emit_array(out, temp, "triangles", triangles_array(bundle.topology));
  }
  if (!st.ok()) return fail(st);
  out << YAML::EndMap;

  out << YAML::Key << "shape_model" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "total_variance" << YAML::Value << exact(m.shape.total_variance);
  if (options.shared_shape) {
    // The shared folder is written once; later bundles check that they use the same model.
    const fs::path shared_abs = fs::absolute(*options.shared_shape);
    const fs::path shape_file = shared_abs / "shape.yaml";
    std::error_code e2;
    fs::create_directories(shared_abs, e2);
    Status shape_status;
    // The arrays are written to a scratch folder (removed when it goes out of scope) and moved
    // into the shared folder only when this bundle is the first to use it.
    StatusOr<StagedFolder> scratch = StagedFolder::create(shared_abs / "scratch");
    if (!scratch.ok()) return fail(scratch.status());
    const std::string text = shape_yaml(scratch->path(), m.shape, shape_status);
    if (!shape_status.ok()) return fail(shape_status);
    if (!fs::exists(shape_file, e2)) {
      for (const auto& entry : fs::directory_iterator(scratch->path())) {
        fs::rename(entry.path(), shared_abs / entry.path().filename(), e2);
      }
      if (Status w = write_file_atomically(shape_file, text); !w.ok()) return fail(w);
    } else if (StatusOr<std::string> old = read_file(shape_file); !old.ok() || *old != text) {
      return fail(invalid_input("shared shape model '" + shape_file.string() +
                                "' differs from this bundle's shape model"));
    }
    const fs::path relative = fs::relative(shared_abs, fs::absolute(folder));
    out << YAML::Key << "shared" << YAML::Value << relative.generic_string();
    out << YAML::Key << "sha256" << YAML::Value << sha256_hex(text);
  }
  out << YAML::EndMap;

  out << YAML::Key << "ica" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "origin"
      << YAML::Value << std::string(expression::ica_origin_name(m.origin_convention)) << YAML::EndMap;
  if (!bundle.alignment.empty()) {
    out << YAML::Key << "alignment" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "fit_points" << YAML::Value << YAML::Flow << bundle.alignment.fit_points;
    out << YAML::Key << "with_scale" << YAML::Value << bundle.alignment.with_scale << YAML::EndMap;
  }
  out << YAML::Key << "signatures" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "neutral" << YAML::Value;
  emit_signature(out, m.neutral, m.neutral_stats);
  out << YAML::Key << "expressive" << YAML::Value;
  emit_signature(out, m.expressive, m.expressive_stats);
  out << YAML::Key << "weights" << YAML::Value;
  emit_numbers(out, m.weights);
  out << YAML::Key << "flips" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (bool f : m.flips) out << f;
  out << YAML::EndSeq << YAML::EndMap;
  emit_training(out, bundle.provenance);
  out << YAML::EndMap;
  if (!out.good()) return fail(internal_error("yaml emitter: " + out.GetLastError()));
  if (Status w = write_file_atomically(temp / "bundle.yaml", std::string(out.c_str()) + "\n"); !w.ok()) {
    return fail(w);
  }

  // Move the finished folder into place; an old bundle is removed only after that works.
  if (Status s = staged->commit(); !s.ok()) return fail(s);
  return ok_status();
}

StatusOr<Bundle> load_bundle(const fs::path& folder) {
  const fs::path yaml_path = folder / "bundle.yaml";
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    return not_found("no bundle at '" + folder.string() + "' (expected a folder with bundle.yaml)");
  }
  StatusOr<yaml::MapReader> doc = yaml::MapReader::load_file(yaml_path);
  if (!doc.ok()) return doc.status();
  if (Status s = doc->check_keys({"schema_version", "kind", "expression", "default_mode",
                                  "dimensions", "arrays", "shape_model", "ica", "alignment",
                                  "signatures", "training"});
      !s.ok()) {
    return s;
  }
  StatusOr<int64_t> version = doc->integer("schema_version");
  if (!version.ok()) return version.status();
  if (*version != kSchemaVersion) {
    return unsupported(doc->where("schema_version") + ": schema version " +
                       std::to_string(*version) + " is not supported, this exvis reads version " +
                       std::to_string(kSchemaVersion));
  }
  StatusOr<std::string> kind = doc->string("kind");
  if (!kind.ok()) return kind.status();
  if (*kind != "exvis.expression") {
    return invalid_input(doc->where("kind") + ": expected 'exvis.expression', got '" + *kind + "'");
  }
  Bundle b;
  ExpressionModel& m = b.model;
  StatusOr<std::string> expression = doc->string("expression");
  if (!expression.ok()) return expression.status();
  m.expression = *expression;
  if (auto mode = doc->optional_string("default_mode")) {
    StatusOr<expression::TransformMode> parsed = expression::parse_transform_mode(*mode);
    if (!parsed.ok()) return invalid_input(doc->where("default_mode") + ": " + parsed.status().message());
    b.default_mode = *parsed;
  }
  StatusOr<yaml::MapReader> dims = doc->map("dimensions");
  if (!dims.ok()) return dims.status();
  StatusOr<int64_t> values = dims->integer("values");
  if (!values.ok()) return values.status();
  StatusOr<int64_t> k = dims->integer("components");
  if (!k.ok()) return k.status();
  if (*values <= 0 || *values % 3 != 0 || *k <= 0 || *k > *values) {
    return invalid_input(dims->where("values") + ": " + std::to_string(*values) + " values and " +
                         std::to_string(*k) +
                         " components: expected a positive multiple of 3 and 1..values components");
  }

  StatusOr<yaml::MapReader> arrays = doc->map("arrays");
  if (!arrays.ok()) return arrays.status();
  StatusOr<yaml::MapReader> shape_info = doc->map("shape_model");
  if (!shape_info.ok()) return shape_info.status();
  StatusOr<double> total_variance = shape_info->number("total_variance");
  if (!total_variance.ok()) return total_variance.status();
  ArrayReader loader{*doc, folder};
  if (auto shared = shape_info->optional_string("shared")) {
    const fs::path shared_folder = folder / *shared;
    StatusOr<std::string> text = read_file(shared_folder / "shape.yaml");
    if (!text.ok()) {
      return invalid_input(shape_info->where("shared") + ": " + text.status().message());
    }
    StatusOr<std::string> sha = shape_info->string("sha256");
    if (!sha.ok()) return sha.status();
    if (sha256_hex(*text) != *sha) {
      return invalid_input(shape_info->where("sha256") + ": the shared shape model '" +
                           (shared_folder / "shape.yaml").string() + "' does not match its sha256");
    }
    StatusOr<yaml::MapReader> shape_doc =
        yaml::MapReader::parse(*text, (shared_folder / "shape.yaml").string());
    if (!shape_doc.ok()) return shape_doc.status();
    StatusOr<yaml::MapReader> shape_arrays = shape_doc->map("arrays");
    if (!shape_arrays.ok()) return shape_arrays.status();
    ArrayReader shared_loader{*shape_doc, shared_folder};
    StatusOr<shape::ShapeModel> s = load_shape(shared_loader, *shape_arrays, *values, *k, *total_variance);
    if (!s.ok()) return s.status();
    m.shape = std::move(*s);
  } else {
    StatusOr<shape::ShapeModel> s = load_shape(loader, *arrays, *values, *k, *total_variance);
    if (!s.ok()) return s.status();
    m.shape = std::move(*s);
  }
  for (auto [key, target] : {std::pair<const char*, Eigen::MatrixXd*>{"ica_unmixing", &m.unmixing},
                             {"ica_mixing", &m.mixing}}) {
    StatusOr<npy::Array> a = loader.array(*arrays, key, npy::DType::kFloat64, {*k, *k});
    if (!a.ok()) return a.status();
    *target = *npy::to_matrix(*a, key);
  }
  StatusOr<npy::Array> origin = loader.array(*arrays, "ica_origin", npy::DType::kFloat64, {*k});
  if (!origin.ok()) return origin.status();
  m.origin = npy::to_matrix(*origin, "ica_origin")->col(0);
  StatusOr<yaml::MapReader> ica_info = doc->map("ica");
  if (!ica_info.ok()) return ica_info.status();
  StatusOr<std::string> origin_name = ica_info->string("origin");
  if (!origin_name.ok()) return origin_name.status();
  StatusOr<expression::IcaOrigin> convention = expression::parse_ica_origin(*origin_name);
  if (!convention.ok()) return invalid_input(ica_info->where("origin") + ": " + convention.status().message());
  m.origin_convention = *convention;

  if (arrays->has("alignment_reference")) {
    StatusOr<npy::Array> ref =
        loader.array(*arrays, "alignment_reference", npy::DType::kFloat32, {*values});
    if (!ref.ok()) return ref.status();
    b.alignment.reference = npy::to_matrix_f(*ref, "alignment_reference")->col(0);
    StatusOr<yaml::MapReader> al = doc->map("alignment");
    if (!al.ok()) return al.status();
    StatusOr<std::vector<int64_t>> pts = al->integers("fit_points");
    if (!pts.ok()) return pts.status();
    for (int64_t p : *pts) {
      if (p < 0 || p >= *values / 3) {
        return invalid_input(al->where("fit_points") + ": point " + std::to_string(p) +
                             " is outside the " + std::to_string(*values / 3) + " points");
      }
      b.alignment.fit_points.push_back(static_cast<int>(p));
    }
    StatusOr<bool> scale = al->boolean("with_scale");
    if (!scale.ok()) return scale.status();
    b.alignment.with_scale = *scale;
  }
  if (Status s = load_triangles(loader, *arrays, *values / 3, b.topology); !s.ok()) return s;

  StatusOr<yaml::MapReader> sigs = doc->map("signatures");
  if (!sigs.ok()) return sigs.status();
  for (auto [key, sig, stats] :
       {std::tuple<const char*, expression::Signature*, expression::IcStats*>{
            "neutral", &m.neutral, &m.neutral_stats},
        {"expressive", &m.expressive, &m.expressive_stats}}) {
    StatusOr<yaml::MapReader> s = sigs->map(key);
    if (!s.ok()) return s.status();
    if (Status st = load_signature(*s, *k, *sig, *stats); !st.ok()) return st;
  }
  StatusOr<Eigen::VectorXd> weights = vector_of(*sigs, "weights", *k);
  if (!weights.ok()) return weights.status();
  m.weights = std::move(*weights);
  StatusOr<YAML::Node> flips_node = sigs->node()["flips"] ? StatusOr<YAML::Node>(sigs->node()["flips"])
                                                         : StatusOr<YAML::Node>(invalid_input(
                                                               sigs->where("flips") + ": missing"));
  if (!flips_node.ok()) return flips_node.status();
  if (!flips_node->IsSequence() || static_cast<int64_t>(flips_node->size()) != *k) {
    return invalid_input(sigs->where("flips") + ": expected a list of " + std::to_string(*k) +
                         " true/false values");
  }
  for (const YAML::Node& f : *flips_node) {
    const std::string s = f.IsScalar() ? f.Scalar() : "";
    if (s != "true" && s != "false") {
      return invalid_input(yaml::location(doc->file(), f) + ": signatures.flips: expected true or false");
    }
    m.flips.push_back(s == "true");
  }

  if (doc->has("training")) {
    StatusOr<yaml::MapReader> t = doc->map("training");
    if (!t.ok()) return t.status();
    if (auto v = t->optional_string("exvis_version")) b.provenance.exvis_version = *v;
    if (auto d = t->optional_string("date")) b.provenance.date = *d;
    for (auto [key, target] : {std::pair<const char*, long*>{"neutral_frames", &b.provenance.neutral_frames},
                               {"expressive_frames", &b.provenance.expressive_frames}}) {
      if (!t->has(key)) continue;
      StatusOr<int64_t> n = t->integer(key);
      if (!n.ok()) return n.status();
      *target = static_cast<long>(*n);
    }
    if (t->has("pairs")) {
      StatusOr<std::vector<yaml::MapReader>> pairs = t->maps("pairs");
      if (!pairs.ok()) return pairs.status();
      for (const yaml::MapReader& p : *pairs) {
        PairRecord r;
        r.name = p.optional_string("name").value_or("");
        for (auto [key, target] : {std::pair<const char*, InputFile*>{"neutral", &r.neutral},
                                   {"expressive", &r.expressive}}) {
          if (StatusOr<yaml::MapReader> f = p.map(key); f.ok()) {
            target->path = f->optional_string("path").value_or("");
            target->sha256 = f->optional_string("sha256").value_or("");
          }
        }
        b.provenance.pairs.push_back(std::move(r));
      }
    }
    if (StatusOr<yaml::MapReader> ica = t->map("ica"); ica.ok()) {
      if (StatusOr<int64_t> it = ica->integer("iterations"); it.ok()) b.provenance.ica_iterations = static_cast<int>(*it);
      if (StatusOr<bool> c = ica->boolean("converged"); c.ok()) b.provenance.ica_converged = *c;
    }
  }
  return b;
}

Status check_compatible(const Bundle& bundle, const fs::path& folder, const Sequence& sequence) {
  if (sequence.frames.cols() != bundle.model.shape.dims()) {
    return invalid_input(folder.string() + ": the shape model has " +
                         std::to_string(bundle.model.shape.dims()) + " values per frame (" +
                         std::to_string(bundle.model.shape.dims() / 3) + " points), the sequence '" +
                         sequence.name + "' has " + std::to_string(sequence.frames.cols()));
  }
  return ok_status();
}

std::string describe_bundle(const Bundle& b) {
  const ExpressionModel& m = b.model;
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "expression      %s (default mode %s)\n", m.expression.c_str(),
                std::string(expression::transform_mode_name(b.default_mode)).c_str());
  out += line;
  std::snprintf(line, sizeof line, "frames          %d values (%d points), %s\n", m.shape.dims(),
                m.shape.dims() / 3, b.topology.empty() ? "no triangles" : (std::to_string(b.topology.triangles.rows()) + " triangles").c_str());
  out += line;
  std::snprintf(line, sizeof line, "shape model     %d components, %.1f %% of the variance\n",
                m.shape.size(), 100.0 * m.shape.explained_fraction());
  out += line;
  std::snprintf(line, sizeof line, "ICA             origin %s\n",
                std::string(expression::ica_origin_name(m.origin_convention)).c_str());
  out += line;
  std::snprintf(line, sizeof line, "training        %zu pairs, %ld neutral + %ld expressive frames, exvis %s, %s\n",
                b.provenance.pairs.size(), b.provenance.neutral_frames,
                b.provenance.expressive_frames, b.provenance.exvis_version.c_str(),
                b.provenance.date.c_str());
  out += line;
  out += "signatures (per-frame means, paper eq. 5-7):\n";
  out += "  IC    e_neutral  e_expressive    a_neutral  a_expressive   weight  flip\n";
  for (int j = 0; j < m.components(); ++j) {
    std::snprintf(line, sizeof line, "  %2d  %10.4f  %12.4f  %11.4f  %12.4f  %7.3f  %s\n", j,
                  m.neutral.energy(j), m.expressive.energy(j), m.neutral.amplitude(j),
                  m.expressive.amplitude(j), m.weights(j), m.flips[j] ? "yes" : "no");
    out += line;
  }
  return out;
}

}  // namespace exvis::bundle
