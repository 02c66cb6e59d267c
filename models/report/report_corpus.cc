// Corpora for reports and forced-choice tests: manifests or the built-in corpus.
#include "models/report/report_corpus.h"

#include <algorithm>
#include <charconv>

#include "formats/corpus.h"
#include "models/synthetic/corpus.h"

namespace exvis::report {

std::vector<std::string> ReportCorpus::expressions() const {
  std::vector<std::string> out;
  for (const CorpusPairTakes& p : pairs) {
    if (std::find(out.begin(), out.end(), p.expression) == out.end()) out.push_back(p.expression);
  }
  return out;
}

std::vector<ReportPair> ReportCorpus::report_pairs(const std::string& expression) const {
  std::vector<ReportPair> out;
  for (const CorpusPairTakes& p : pairs) {
    if (p.expression == expression) {
      out.push_back({&p.neutral, &p.expressive, p.name, p.annotation ? &*p.annotation : nullptr});
    }
  }
  return out;
}

StatusOr<ReportCorpus> load_report_corpus(const std::string& spec, const std::optional<std::string>& only,
                                          uint64_t seed) {
  ReportCorpus out;
  out.name = spec;
  if (spec == "builtin" || spec.rfind("builtin:", 0) == 0) {
    synthetic::CorpusOptions options;
    if (spec != "builtin") {
      const std::string count = spec.substr(8);
      int sentences = 0;
      const auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), sentences);
      if (ec != std::errc() || end != count.data() + count.size() || sentences < 3 || sentences > 40) {
        return invalid_input("corpus '" + spec + "': expected builtin:N with N sentences in [3, 40]");
      }
      options.sentences = sentences;
    }
    out.name = "builtin:" + std::to_string(options.sentences);
    options.landmarks68 = true;
    options.seed = seed;
    if (only) options.expressions = {*only};
    StatusOr<synthetic::Corpus> corpus = synthetic::make_corpus(options);
    if (!corpus.ok()) return corpus.status().with_context("corpus '" + spec + "'");
    out.frame_rate = options.frame_rate;
    for (const synthetic::Take& neutral : corpus->takes) {
      if (neutral.expression != "neutral") continue;
      for (const std::string& e : options.expressions) {
        const synthetic::Take* expressive = corpus->find(neutral.sentence_id, e);
        if (!expressive) continue;
        out.pairs.push_back({neutral.sentence_id, e, neutral.sequence.frames, expressive->sequence.frames,
                             neutral.annotation});
      }
    }
  } else {
    formats::CorpusLoadOptions options;
    options.expression = only;
    StatusOr<formats::Corpus> corpus = formats::load_corpus(spec, options);
    if (!corpus.ok()) return corpus.status();
    out.topology = corpus->topology;
    for (formats::CorpusPair& p : corpus->pairs) {
      out.frame_rate = p.neutral.sequence.frame_rate;
      out.pairs.push_back({p.name, p.expression, std::move(p.neutral.sequence.frames),
                           std::move(p.expressive.sequence.frames), std::move(p.annotation)});
    }
  }
  if (out.pairs.empty()) {
    return invalid_input("corpus '" + spec + "' has no pairs" + (only ? " of expression '" + *only + "'" : ""));
  }
  out.points = static_cast<int>(out.pairs.front().neutral.cols() / 3);
  if (out.points == 68) {
    out.mouth_points = expression::kInnerLips68;
    out.lip_corner_points = expression::kLipCorners68;
  }
  return out;
}

}  // namespace exvis::report
