// Corpus manifests: reading, checking and aligning the pairs.
#include "formats/corpus.h"

#include <algorithm>

#include "base/sha256.h"
#include "base/yaml_reader.h"
#include "formats/htk_lab.h"
#include "formats/npy_sequence.h"
#include "formats/obj.h"
#include "formats/openface_csv.h"
#include "formats/rigid_align.h"
#include "formats/textgrid.h"

namespace exvis::formats {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

StatusOr<std::string> checksum(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return sha256_file(path);
  StatusOr<std::vector<fs::path>> files = list_obj_frames(path);
  if (!files.ok()) return files.status();
  Sha256 h;
  for (const fs::path& f : *files) {
    StatusOr<std::string> one = sha256_file(f);
    if (!one.ok()) return one.status();
    h.update(f.filename().string() + " " + *one + "\n");
  }
  return h.hex_digest();
}

}  // namespace

StatusOr<Annotation> read_annotation(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".lab") return read_htk_lab(path);
  return read_textgrid(path);
}

std::vector<std::string> Corpus::expressions() const {
  std::vector<std::string> out;
  for (const CorpusPair& p : pairs) {
    if (std::find(out.begin(), out.end(), p.expression) == out.end()) out.push_back(p.expression);
  }
  return out;
}

StatusOr<Sequence> read_take(const fs::path& path, const std::string& format, double frame_rate) {
  std::string kind = format;
  std::error_code ec;
  if (kind.empty()) {
    const std::string ext = lower_extension(path);
    if (ext == ".csv") kind = "openface_csv";
    else if (ext == ".npy") kind = "npy";
    else if (ext == ".obj" || fs::is_directory(path, ec) || path.string().find('*') != std::string::npos) kind = "obj";
    else {
      return invalid_input("'" + path.string() +
                           "': cannot tell the format from the name; expected .csv (OpenFace), .npy, "
                           "or a folder or glob of .obj files, or set 'format'");
    }
  }
  if (kind == "openface_csv") {
    OpenFaceOptions o;
    if (frame_rate > 0) o.frame_rate = frame_rate;
    StatusOr<OpenFaceTake> take = read_openface_csv(path, o);
    if (!take.ok()) return take.status();
    return std::move(take->sequence);
  }
  if (kind == "npy") return read_npy_sequence(path, frame_rate > 0 ? frame_rate : 30.0);
  if (kind == "obj") return read_obj_sequence(path, frame_rate > 0 ? frame_rate : 30.0);
  return invalid_input("unknown take format '" + kind + "', expected openface_csv, obj or npy");
}

StatusOr<Corpus> load_corpus(const fs::path& manifest, const CorpusLoadOptions& options) {
  StatusOr<yaml::MapReader> doc = yaml::MapReader::load_file(manifest);
  if (!doc.ok()) return doc.status();
  if (Status s = doc->check_keys({"format", "frame_rate", "align", "topology", "pairs"}); !s.ok()) return s;
  const fs::path base = manifest.parent_path();
  const std::string format = doc->optional_string("format").value_or("");
  double frame_rate = 0.0;
  if (doc->has("frame_rate")) {
    StatusOr<double> fr = doc->number("frame_rate");
    if (!fr.ok()) return fr.status();
    if (!(*fr > 0.0 && *fr < 10000.0)) {
      return invalid_input(doc->where("frame_rate") + ": expected frames per second in (0, 10000), got " +
                           std::to_string(*fr));
    }
    frame_rate = *fr;
  }

  Corpus corpus;
  corpus.file = manifest;
  // Alignment settings; the default depends on the data (stable points for 68 landmarks).
  std::optional<std::vector<int>> fit_points;
  bool align_default = true;
  if (doc->has("align")) {
    const YAML::Node node = doc->node()["align"];
    if (node.IsScalar() && (node.Scalar() == "none" || node.Scalar() == "false")) {
      align_default = false;
    } else {
      StatusOr<yaml::MapReader> align = doc->map("align");
      if (!align.ok()) return align.status();
      if (Status s = align->check_keys({"fit_points", "with_scale"}); !s.ok()) return s;
      if (align->has("with_scale")) {
        StatusOr<bool> ws = align->boolean("with_scale");
        if (!ws.ok()) return ws.status();
        corpus.alignment.with_scale = *ws;
      }
      if (align->has("fit_points")) {
        const YAML::Node fp = align->node()["fit_points"];
        if (fp.IsScalar() && fp.Scalar() == "stable") {
          fit_points = kOpenFaceStablePoints;
        } else if (fp.IsScalar() && fp.Scalar() == "all") {
          fit_points = std::vector<int>{};
        } else {
          StatusOr<std::vector<int64_t>> pts = align->integers("fit_points");
          if (!pts.ok()) {
            return invalid_input(align->where("fit_points") +
                                 ": expected 'stable', 'all' or a list of point indices");
          }
          fit_points = std::vector<int>(pts->begin(), pts->end());
        }
      }
    }
  }

  StatusOr<std::vector<yaml::MapReader>> pairs = doc->maps("pairs");
  if (!pairs.ok()) return pairs.status();
  if (pairs->empty()) return invalid_input(doc->where("pairs") + ": no pairs listed");
  struct Pending {
    const yaml::MapReader* entry;
    CorpusPair pair;
  };
  std::vector<Pending> pending;
  for (size_t i = 0; i < pairs->size(); ++i) {
    const yaml::MapReader& p = (*pairs)[i];
    if (Status s = p.check_keys({"name", "expression", "neutral", "expressive", "annotation"}); !s.ok()) {
      return s;
    }
    CorpusPair pair;
    pair.name = p.optional_string("name").value_or("pair " + std::to_string(i + 1));
    StatusOr<std::string> expression = p.string("expression");
    if (!expression.ok()) return expression.status();
    pair.expression = *expression;
    if (options.expression && *options.expression != pair.expression) continue;
    for (auto [key, take] : {std::pair<const char*, CorpusTake*>{"neutral", &pair.neutral},
                             {"expressive", &pair.expressive}}) {
      StatusOr<std::string> path = p.string(key);
      if (!path.ok()) return path.status();
      take->path = *path;
      take->resolved = fs::path(*path).is_absolute() ? fs::path(*path) : base / *path;
    }
    if (auto a = p.optional_string("annotation")) pair.annotation_path = *a;
    pending.push_back({&p, std::move(pair)});
  }
  if (pending.empty()) {
    std::string known;
    for (const yaml::MapReader& p : *pairs) {
      const std::string e = p.optional_string("expression").value_or("");
      if (known.find("'" + e + "'") == std::string::npos) known += (known.empty() ? "" : ", ") + ("'" + e + "'");
    }
    return not_found(manifest.string() + ": no pairs of expression '" + options.expression.value_or("") +
                     "'; the corpus has " + known);
  }

  const int total = static_cast<int>(2 * pending.size());
  // Triangles for takes that carry none (npy): the faces of an OBJ mesh named by `topology`.
  std::optional<Topology> topology;
  if (doc->has("topology")) {
    StatusOr<std::string> rel = doc->string("topology");
    if (!rel.ok()) return rel.status();
    StatusOr<Sequence> mesh = read_obj(base / *rel);
    if (!mesh.ok()) return mesh.status().with_context(doc->where("topology"));
    if (mesh->topology.empty()) {
      return invalid_input(doc->where("topology") + ": '" + *rel + "' has no faces");
    }
    topology = std::move(mesh->topology);
  }
  int done = 0;
  Eigen::Index values = -1;
  for (Pending& item : pending) {
    CorpusPair& pair = item.pair;
    for (auto [key, take] : {std::pair<const char*, CorpusTake*>{"neutral", &pair.neutral},
                             {"expressive", &pair.expressive}}) {
      StatusOr<Sequence> seq = read_take(take->resolved, format, frame_rate);
      if (!seq.ok()) return seq.status().with_context(item.entry->where(key));
      if (seq->frames.rows() < 2) {
        return invalid_input(item.entry->where(key) + ": '" + take->path + "' has " +
                             std::to_string(seq->frames.rows()) + " frames, expected at least 2");
      }
      if (values < 0) {
        values = seq->frames.cols();
        corpus.topology = topology && seq->topology.empty() ? *topology : seq->topology;
      } else if (seq->frames.cols() != values) {
        return invalid_input(item.entry->where(key) + ": '" + take->path + "' has " +
                             std::to_string(seq->frames.cols() / 3) + " points per frame, the first take has " +
                             std::to_string(values / 3));
      }
      StatusOr<std::string> sha = checksum(take->resolved);
      if (!sha.ok()) return sha.status().with_context(item.entry->where(key));
      take->sha256 = *sha;
      if (topology && seq->topology.empty()) {
        if (topology->triangles.maxCoeff() >= seq->frames.cols() / 3) {
          return invalid_input(item.entry->where(key) + ": '" + take->path + "' has " +
                               std::to_string(seq->frames.cols() / 3) + " points, the topology "
                               "mesh indexes point " + std::to_string(topology->triangles.maxCoeff()));
        }
        seq->topology = *topology;
      }
      take->sequence = std::move(*seq);
      if (options.progress) options.progress(++done, total, take->path);
    }
    if (!pair.annotation_path.empty()) {
      const fs::path resolved = fs::path(pair.annotation_path).is_absolute() ? fs::path(pair.annotation_path)
                                                                             : base / pair.annotation_path;
      StatusOr<Annotation> a = read_annotation(resolved);
      if (!a.ok()) return a.status().with_context(item.entry->where("annotation"));
      StatusOr<std::string> sha = sha256_file(resolved);
      if (!sha.ok()) return sha.status();
      pair.annotation = std::move(*a);
      pair.annotation_sha256 = *sha;
    }
    corpus.pairs.push_back(std::move(pair));
  }

  // Rigid alignment of every take to one reference (default: on for 68-landmark data).
  const int points = static_cast<int>(values / 3);
  corpus.alignment.enabled = align_default && (fit_points.has_value() || points == kOpenFaceLandmarks);
  if (corpus.alignment.enabled) {
    corpus.alignment.fit_points = fit_points.value_or(points == kOpenFaceLandmarks ? kOpenFaceStablePoints
                                                                                   : std::vector<int>{});
    for (int p : corpus.alignment.fit_points) {
      if (p < 0 || p >= points) {
        return invalid_input(doc->where("align") + ": fit point " + std::to_string(p) +
                             " is outside the " + std::to_string(points) + " points of the takes");
      }
    }
    Eigen::Index rows = 0;
    for (const CorpusPair& p : corpus.pairs) rows += p.neutral.sequence.frames.rows() + p.expressive.sequence.frames.rows();
    Frames all(rows, values);
    Eigen::Index row = 0;
    for (const CorpusPair& p : corpus.pairs) {
      for (const CorpusTake* t : {&p.neutral, &p.expressive}) {
        all.middleRows(row, t->sequence.frames.rows()) = t->sequence.frames;
        row += t->sequence.frames.rows();
      }
    }
    RigidAlignOptions align;
    align.fit_points = corpus.alignment.fit_points;
    align.with_scale = corpus.alignment.with_scale;
    StatusOr<RigidAlignment> aligned = align_to_mean(all, align);
    if (!aligned.ok()) return aligned.status().with_context(manifest.string() + ": rigid alignment");
    corpus.alignment.reference = aligned->reference;
    row = 0;
    for (CorpusPair& p : corpus.pairs) {
      for (CorpusTake* t : {&p.neutral, &p.expressive}) {
        t->sequence.frames = aligned->frames.middleRows(row, t->sequence.frames.rows());
        row += t->sequence.frames.rows();
      }
    }
  }
  return corpus;
}

}  // namespace exvis::formats
