// Corpus manifests: the neutral/expressive pairs a user trains and evaluates expression models
// on, as one YAML file. Takes are read by their format and rigidly aligned to one reference.
//
//   # corpus.yaml (paths relative to this file)
//   format: openface_csv        # openface_csv | obj | npy; default: by extension (.csv, .npy,
//                               # a folder or glob of .obj files)
//   frame_rate: 30              # frames per second for formats without timing (obj, npy)
//   topology: face.obj          # optional: triangles for takes without (npy), from an OBJ mesh
//   align:                      # rigid alignment (Procrustes) of every take to one reference
//     fit_points: stable        # stable (68-landmark nose + eye corners) | all | [27, 28, ...]
//     with_scale: false
//   pairs:
//     - name: s01r01            # optional; default "pair N"
//       expression: happy
//       neutral: takes/01-01-01-01-01-01-01.csv
//       expressive: takes/01-01-03-02-01-01-01.csv
//       annotation: takes/s01r01.TextGrid   # optional phone annotation of the neutral take
//
// Alignment: the reference is the generalized Procrustes mean of every frame of every take in
// the manifest; `align: none` keeps the frames as they are (meshes already in one frame).
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "base/sequence.h"
#include "base/status.h"

namespace exvis::formats {

struct CorpusTake {
  Sequence sequence;     // aligned frames when the corpus is aligned
  std::string path;      // as written in the manifest
  std::filesystem::path resolved;
  std::string sha256;    // of the file (of the sorted files' hashes for an OBJ folder)
};

struct CorpusPair {
  std::string name;
  std::string expression;
  CorpusTake neutral;
  CorpusTake expressive;
  std::optional<Annotation> annotation;
  std::string annotation_path;
  std::string annotation_sha256;
};

struct CorpusAlignment {
  bool enabled = false;
  std::vector<int> fit_points;  // empty = all points
  bool with_scale = false;
  Eigen::VectorXf reference;    // 3n, set after loading when enabled
};

struct Corpus {
  std::filesystem::path file;
  std::vector<CorpusPair> pairs;
  CorpusAlignment alignment;
  Topology topology;  // of the first take (OBJ), empty for landmarks

  std::vector<std::string> expressions() const;  // in order of first appearance
};

struct CorpusLoadOptions {
  std::optional<std::string> expression;  // load only the pairs of this expression
  // Called after each take is read: (takes read, takes in all, path).
  std::function<void(int, int, const std::string&)> progress;
};

StatusOr<Corpus> load_corpus(const std::filesystem::path& manifest, const CorpusLoadOptions& options = {});

// Reads a phone annotation by extension: .lab is an HTK label file, anything else a Praat
// TextGrid (its "phones" tier).
StatusOr<Annotation> read_annotation(const std::filesystem::path& path);

// Reads one take by format name ("openface_csv", "obj", "npy" or "" = by extension).
StatusOr<Sequence> read_take(const std::filesystem::path& path, const std::string& format,
                             double frame_rate);

}  // namespace exvis::formats
