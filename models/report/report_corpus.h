// The takes a report or a forced-choice test is made from: a corpus manifest, or the built-in
// talking-face corpus (68 landmarks, with phone annotation, nothing to download).
//
//   "configs/ravdess_actor01.yaml"   a corpus manifest (formats/corpus.h)
//   "builtin"                        the built-in corpus: 8 sentences x happy, sad, angry
//   "builtin:12"                     the same with 12 sentences
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "base/sequence.h"
#include "base/status.h"
#include "models/report/report.h"

namespace exvis::report {

struct CorpusPairTakes {
  std::string name;
  std::string expression;
  Frames neutral;                        // T_n x 3n, rigidly aligned
  Frames expressive;                     // T_e x 3n
  std::optional<Annotation> annotation;  // phones of the neutral take
};

struct ReportCorpus {
  std::string name;                     // the manifest path, or "builtin:N"
  std::vector<CorpusPairTakes> pairs;
  double frame_rate = 30.0;
  int points = 0;
  Topology topology;                    // empty for landmarks
  // Mouth opening and lip-corner points (68-landmark data), nullopt otherwise.
  std::optional<std::pair<int, int>> mouth_points;
  std::optional<std::pair<int, int>> lip_corner_points;

  std::vector<std::string> expressions() const;  // in order of first appearance
  // The pairs of one expression as the report takes them (pointing into this corpus).
  std::vector<ReportPair> report_pairs(const std::string& expression) const;
};

// Reads a corpus spelled as above. `only` keeps the pairs of one expression; `seed` is the
// built-in corpus's seed. Errors name the manifest, or the bad "builtin:" count.
StatusOr<ReportCorpus> load_report_corpus(const std::string& spec,
                                          const std::optional<std::string>& only = std::nullopt,
                                          uint64_t seed = 1);

}  // namespace exvis::report
