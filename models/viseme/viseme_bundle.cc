// Saving and loading viseme bundles (bundle.yaml + checksummed .npy arrays).
#include "models/viseme/viseme_bundle.h"

#include <array>
#include <system_error>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "base/file_util.h"
#include "base/npy.h"
#include "base/yaml_reader.h"
#include "models/bundle/arrays.h"

namespace exvis::viseme {
namespace {

namespace fs = std::filesystem;
using bundle::exact;

RowMatrixXd class_matrix(const VisemeModel& m, Eigen::VectorXd VisemeClass::*field) {
  RowMatrixXd out(static_cast<Eigen::Index>(m.classes.size()), m.shape.size());
  for (size_t c = 0; c < m.classes.size(); ++c) {
    out.row(static_cast<Eigen::Index>(c)) = (m.classes[c].*field).transpose();
  }
  return out;
}

Status check_model(const VisemeModel& m) {
  const Eigen::Index k = m.shape.size();
  if (k == 0 || m.classes.empty() || m.mixing.rows() != k || m.mixing.cols() != k ||
      m.unmixing.rows() != k || m.unmixing.cols() != k || m.offset.size() != k ||
      static_cast<Eigen::Index>(m.coarticulation.size()) != k) {
    return invalid_input("the viseme model is incomplete (" + std::to_string(k) + " components, " +
                         std::to_string(m.classes.size()) + " classes)");
  }
  for (const VisemeClass& c : m.classes) {
    if (c.target.size() != k || c.spread.size() != k || c.dominance.size() != k ||
        c.width.size() != k) {
      return invalid_input("the viseme model is incomplete: class '" + c.label + "'");
    }
  }
  return ok_status();
}

}  // namespace

Status save_viseme_bundle(const VisemeModel& m, const fs::path& folder, bool overwrite) {
  if (Status s = check_model(m); !s.ok()) return s;
  std::error_code ec;
  if (fs::exists(folder, ec) && !overwrite) {
    return invalid_input("'" + folder.string() + "' exists already; not overwriting it (use --force)");
  }
  StatusOr<StagedFolder> staged = StagedFolder::create(folder);
  if (!staged.ok()) return staged.status();
  const fs::path temp = staged->path();
  auto fail = [&](Status s) { return s.with_context("saving '" + folder.string() + "'"); };
  const int k = m.shape.size();
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "schema_version" << YAML::Value << kVisemeSchemaVersion;
  out << YAML::Key << "kind" << YAML::Value << "exvis.viseme";
  out << YAML::Key << "basis" << YAML::Value << m.basis;
  out << YAML::Key << "grouping" << YAML::Value << m.grouping_name;
  out << YAML::Key << "dimensions" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "values" << YAML::Value << m.shape.dims();
  out << YAML::Key << "components" << YAML::Value << k;
  out << YAML::Key << "classes" << YAML::Value << m.classes.size() << YAML::EndMap;
  out << YAML::Key << "classes" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const VisemeClass& c : m.classes) out << c.label;
  out << YAML::EndSeq;
  out << YAML::Key << "phones" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const auto& [phone, cls] : m.phone_class) {
    out << YAML::Key << phone << YAML::Value << m.classes[static_cast<size_t>(cls)].label;
  }
  out << YAML::EndMap;
  out << YAML::Key << "backed_off" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const auto& [phone, from] : m.backed_off) out << YAML::Key << phone << YAML::Value << from;
  out << YAML::EndMap;

  RowMatrixXd coart(k, 3);
  for (int j = 0; j < k; ++j) {
    coart(j, 0) = m.coarticulation[j].anticipation;
    coart(j, 1) = m.coarticulation[j].carryover;
    coart(j, 2) = m.coarticulation[j].plateau;
  }
  out << YAML::Key << "arrays" << YAML::Value << YAML::BeginMap;
  if (Status s = bundle::emit_shape_arrays(out, temp, m.shape); !s.ok()) return fail(s);
  const std::vector<std::pair<std::string, npy::Array>> arrays = {
      {"mixing", npy::from_matrix(RowMatrixXd(m.mixing))},
      {"unmixing", npy::from_matrix(RowMatrixXd(m.unmixing))},
      {"offset", npy::from_vector(m.offset)},
      {"targets", npy::from_matrix(class_matrix(m, &VisemeClass::target))},
      {"spread", npy::from_matrix(class_matrix(m, &VisemeClass::spread))},
      {"dominance", npy::from_matrix(class_matrix(m, &VisemeClass::dominance))},
      {"width", npy::from_matrix(class_matrix(m, &VisemeClass::width))},
      {"coarticulation", npy::from_matrix(coart)},
  };
  for (const auto& [name, a] : arrays) {
    if (Status s = bundle::emit_array(out, temp, name, a); !s.ok()) return fail(s);
  }
  if (!m.closure.empty()) {  // the closure constraint, when the model learned one
    if (Status s = bundle::emit_array(out, temp, "closure_offset", npy::from_vector(m.closure.offset)); !s.ok()) {
      return fail(s);
    }
    if (Status s = bundle::emit_array(out, temp, "closure_gain", npy::from_matrix(RowMatrixXd(m.closure.gain)));
        !s.ok()) {
      return fail(s);
    }
  }
  if (!m.topology.empty()) {
    Status s = bundle::emit_array(out, temp, "triangles", bundle::triangles_array(m.topology));
    if (!s.ok()) return fail(s);
  }
  out << YAML::EndMap;
  out << YAML::Key << "shape_model" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "total_variance" << YAML::Value << exact(m.shape.total_variance) << YAML::EndMap;
  out << YAML::Key << "training" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "takes" << YAML::Value << YAML::Flow << m.training_takes;
  out << YAML::Key << "frames" << YAML::Value << m.report.frames;
  out << YAML::Key << "segments" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const VisemeClass& c : m.classes) out << c.segments;
  out << YAML::EndSeq;
  out << YAML::Key << "rms_error" << YAML::Value << exact(m.report.rms_coefficient_error);
  out << YAML::Key << "rms_baseline" << YAML::Value << exact(m.report.rms_baseline);
  out << YAML::Key << "exvis_version" << YAML::Value << EXVIS_VERSION;
  out << YAML::EndMap << YAML::EndMap;
  if (!out.good()) return fail(internal_error("yaml emitter: " + out.GetLastError()));
  if (Status w = write_file_atomically(temp / "bundle.yaml", std::string(out.c_str()) + "\n");
      !w.ok()) {
    return fail(w);
  }
  if (Status s = staged->commit(); !s.ok()) return fail(s);
  return ok_status();
}

StatusOr<VisemeModel> load_viseme_bundle(const fs::path& folder) {
  StatusOr<yaml::MapReader> doc = yaml::MapReader::load_file(folder / "bundle.yaml");
  if (!doc.ok()) return doc.status();
  const bundle::ArrayReader load{*doc, folder};
  StatusOr<std::string> kind = doc->string("kind");
  if (!kind.ok()) return kind.status();
  if (*kind != "exvis.viseme") {
    return invalid_input(doc->where("kind") + ": expected 'exvis.viseme', got '" + *kind +
                         "' (is this an expression bundle?)");
  }
  StatusOr<int64_t> version = doc->integer("schema_version");
  if (!version.ok()) return version.status();
  if (*version != kVisemeSchemaVersion) {
    return invalid_input(doc->where("schema_version") + ": expected " +
                         std::to_string(kVisemeSchemaVersion) + ", got " + std::to_string(*version));
  }
  // After the kind, so that an expression bundle is named as one rather than for its keys.
  if (Status s = doc->check_keys({"schema_version", "kind", "basis", "grouping", "dimensions",
                                  "classes", "phones", "backed_off", "arrays", "shape_model",
                                  "training"});
      !s.ok()) {
    return s;
  }
  VisemeModel m;
  StatusOr<std::string> basis = doc->string("basis");
  if (!basis.ok()) return basis.status();
  if (*basis != "ica" && *basis != "pca") {
    return invalid_input(doc->where("basis") + ": expected ica or pca, got '" + *basis + "'");
  }
  m.basis = *basis;
  if (std::optional<std::string> g = doc->optional_string("grouping")) m.grouping_name = *g;
  StatusOr<yaml::MapReader> dims = doc->map("dimensions");
  if (!dims.ok()) return dims.status();
  StatusOr<int64_t> values = dims->integer("values");
  StatusOr<int64_t> k = dims->integer("components");
  StatusOr<int64_t> declared_classes = dims->integer("classes");
  if (!values.ok()) return values.status();
  if (!k.ok()) return k.status();
  if (!declared_classes.ok()) return declared_classes.status();
  StatusOr<std::vector<std::string>> labels = doc->strings("classes");
  if (!labels.ok()) return labels.status();
  const auto classes = static_cast<int64_t>(labels->size());
  if (*values < 3 || *values % 3 != 0 || *k < 1 || classes < 1) {
    return invalid_input(doc->where("dimensions") +
                         ": expected values a multiple of 3, components >= 1 and classes");
  }
  if (*declared_classes != classes) {
    return invalid_input(dims->where("classes") + ": " + std::to_string(*declared_classes) +
                         " classes, but the classes list has " + std::to_string(classes));
  }
  StatusOr<yaml::MapReader> arrays = doc->map("arrays");
  if (!arrays.ok()) return arrays.status();
  StatusOr<yaml::MapReader> shape_info = doc->map("shape_model");
  if (!shape_info.ok()) return shape_info.status();
  StatusOr<double> total_variance = shape_info->number("total_variance");
  if (!total_variance.ok()) return total_variance.status();
  StatusOr<shape::ShapeModel> shape =
      bundle::load_shape(load, *arrays, *values, *k, *total_variance);
  if (!shape.ok()) return shape.status();
  m.shape = *std::move(shape);
  StatusOr<Eigen::MatrixXd> mixing = load.matrix(*arrays, "mixing", *k, *k);
  if (!mixing.ok()) return mixing.status();
  StatusOr<Eigen::MatrixXd> unmixing = load.matrix(*arrays, "unmixing", *k, *k);
  if (!unmixing.ok()) return unmixing.status();
  StatusOr<Eigen::VectorXd> offset = load.vector(*arrays, "offset", *k);
  if (!offset.ok()) return offset.status();
  m.mixing = *mixing;
  m.unmixing = *unmixing;
  m.offset = *offset;
  std::array<StatusOr<Eigen::MatrixXd>, 4> per_class = {
      load.matrix(*arrays, "targets", classes, *k), load.matrix(*arrays, "spread", classes, *k),
      load.matrix(*arrays, "dominance", classes, *k), load.matrix(*arrays, "width", classes, *k)};
  for (const auto& a : per_class) {
    if (!a.ok()) return a.status();
  }
  StatusOr<Eigen::MatrixXd> coart = load.matrix(*arrays, "coarticulation", *k, 3);
  if (!coart.ok()) return coart.status();
  for (int64_t j = 0; j < *k; ++j) {
    const Coarticulation co{(*coart)(j, 0), (*coart)(j, 1), (*coart)(j, 2)};
    if (!(co.anticipation > 0) || !(co.carryover > 0) || !(co.plateau >= 0)) {
      return invalid_input(doc->file() + ": " + arrays->path("coarticulation") + ": row " +
                           std::to_string(j) + ": widths must be > 0 and the plateau >= 0");
    }
    m.coarticulation.push_back(co);
  }
  if (arrays->has("closure_offset") || arrays->has("closure_gain")) {
    StatusOr<Eigen::VectorXd> closure_offset = load.vector(*arrays, "closure_offset", *k);
    if (!closure_offset.ok()) return closure_offset.status();
    StatusOr<Eigen::MatrixXd> closure_gain = load.matrix(*arrays, "closure_gain", *k, *k);
    if (!closure_gain.ok()) return closure_gain.status();
    m.closure.offset = *closure_offset;
    m.closure.gain = *closure_gain;
  }
  if (Status s = bundle::load_triangles(load, *arrays, *values / 3, m.topology); !s.ok()) return s;
  // The training record is optional, but a field that is there has to read as written.
  std::vector<int64_t> segments;
  if (doc->has("training")) {
    StatusOr<yaml::MapReader> tr = doc->map("training");
    if (!tr.ok()) return tr.status();
    if (tr->has("takes")) {
      StatusOr<std::vector<std::string>> takes = tr->strings("takes");
      if (!takes.ok()) return takes.status();
      m.training_takes = *std::move(takes);
    }
    if (tr->has("frames")) {
      StatusOr<int64_t> frames = tr->integer("frames");
      if (!frames.ok()) return frames.status();
      if (*frames < 0) return invalid_input(tr->where("frames") + ": expected a count >= 0");
      m.report.frames = *frames;
    }
    if (tr->has("segments")) {
      StatusOr<std::vector<int64_t>> s = tr->integers("segments");
      if (!s.ok()) return s.status();
      if (static_cast<int64_t>(s->size()) != classes) {
        return invalid_input(tr->where("segments") + ": " + std::to_string(s->size()) +
                             " counts, expected " + std::to_string(classes) + " (one per class)");
      }
      for (int64_t n : *s) {
        if (n < 0) return invalid_input(tr->where("segments") + ": expected counts >= 0");
      }
      segments = *std::move(s);
    }
    for (auto [key, target] :
         {std::pair<const char*, double*>{"rms_error", &m.report.rms_coefficient_error},
          {"rms_baseline", &m.report.rms_baseline}}) {
      if (!tr->has(key)) continue;
      StatusOr<double> r = tr->number(key);
      if (!r.ok()) return r.status();
      *target = *r;
    }
    m.report.takes = static_cast<int>(m.training_takes.size());
  }
  std::map<std::string, int> index;
  for (int64_t c = 0; c < classes; ++c) {
    VisemeClass vc;
    vc.label = (*labels)[static_cast<size_t>(c)];
    vc.target = per_class[0]->row(c).transpose();
    vc.spread = per_class[1]->row(c).transpose();
    vc.dominance = per_class[2]->row(c).transpose();
    vc.width = per_class[3]->row(c).transpose();
    if (!(vc.dominance.array() > 0).all() || !(vc.width.array() > 0).all()) {
      return invalid_input(doc->file() + ": arrays.dominance/width: class '" + vc.label +
                           "' has a value <= 0");
    }
    if (!segments.empty()) vc.segments = static_cast<int>(segments[static_cast<size_t>(c)]);
    if (!index.emplace(vc.label, static_cast<int>(c)).second) {
      return invalid_input(doc->where("classes") + ": class '" + vc.label + "' is listed twice");
    }
    m.classes.push_back(std::move(vc));
  }
  if (index.count(std::string(kSilence)) == 0) {
    return invalid_input(doc->where("classes") + ": no 'sil' class");
  }
  StatusOr<yaml::MapReader> phones = doc->map("phones");
  if (!phones.ok()) return phones.status();
  for (const auto& item : phones->node()) {
    if (!item.first.IsScalar()) {
      return invalid_input(yaml::location(doc->file(), item.first) +
                           ": phones: expected phone labels as keys");
    }
    const std::string phone = item.first.Scalar();
    if (!item.second.IsScalar()) {
      return invalid_input(phones->where(phone) + ": expected a class label");
    }
    const std::string& cls = item.second.Scalar();
    auto it = index.find(cls);
    if (it == index.end()) {
      return invalid_input(phones->where(phone) + ": unknown class '" + cls + "'");
    }
    m.phone_class.emplace(normalize_phone(phone), it->second);
  }
  if (doc->has("backed_off")) {
    StatusOr<yaml::MapReader> backed = doc->map("backed_off");
    if (!backed.ok()) return backed.status();
    for (const auto& item : backed->node()) {
      if (!item.first.IsScalar()) {
        return invalid_input(yaml::location(doc->file(), item.first) +
                             ": backed_off: expected phone labels as keys");
      }
      const std::string phone = item.first.Scalar();
      if (!item.second.IsScalar()) {
        return invalid_input(backed->where(phone) + ": expected the phone it backs off to");
      }
      m.backed_off.emplace(phone, item.second.Scalar());
    }
  }
  m.phone_class.emplace(std::string(kSilence), index.at(std::string(kSilence)));
  return m;
}

}  // namespace exvis::viseme
