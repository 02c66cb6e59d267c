// Corpora for reports and forced-choice tests: manifests or the built-in corpus.
#include "models/report/report_corpus.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "formats/corpus.h"
#include "formats/text_scan.h"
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
    // The report turns annotation times into frames, and pages play every take, at one rate.
    // Rates measured from OpenFace timestamps (written to the millisecond) differ by a few parts
    // in 10^4 between takes of a few seconds (RAVDESS actor 01: 29.966 to 29.973 fps); a take
    // captured at another rate differs by far more than 1 %.
    constexpr double kRateTolerance = 0.01;
    if (!corpus->pairs.empty()) {
      const double first = corpus->pairs.front().neutral.sequence.frame_rate;
      for (const formats::CorpusPair& p : corpus->pairs) {
        for (const auto* take : {&p.neutral, &p.expressive}) {
          const double rate = take->sequence.frame_rate;
          if (!(std::abs(rate - first) <= kRateTolerance * first)) {
            const char* which = take == &p.neutral ? "neutral" : "expressive";
            return invalid_input(spec + ": pair '" + p.name + "': the " + which + " take runs at " +
                                 formats::format_number(rate) + " fps, the first take at " +
                                 formats::format_number(first) + " fps; a report needs one rate");
          }
        }
      }
    }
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
