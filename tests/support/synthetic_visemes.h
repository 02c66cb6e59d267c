// A viseme model trained once per test program on 6 neutral sentences of the built-in corpus
// (800-vertex face), with the default back-off. Header-only: link exvis_synthetic, exvis_viseme.
#pragma once

#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "models/synthetic/corpus.h"
#include "models/viseme/viseme_model.h"

namespace exvis::testing {

struct VisemeFixture {
  synthetic::Corpus corpus;
  viseme::VisemeModel model;
};

inline const VisemeFixture& viseme_fixture() {
  static const VisemeFixture* trained = [] {
    synthetic::CorpusOptions o;
    o.sentences = 6;
    o.expressions = {};
    o.vertices = 800;
    StatusOr<synthetic::Corpus> corpus = synthetic::make_corpus(o);
    EXPECT_TRUE(corpus.ok()) << corpus.status().message();
    auto* out = new VisemeFixture{*std::move(corpus), {}};
    std::vector<viseme::TrainingTake> takes;
    for (const synthetic::Take& t : out->corpus.takes) takes.push_back({&t.sequence, &t.annotation});
    viseme::VisemeTrainOptions options;
    options.backoff = *viseme::default_backoff();
    StatusOr<viseme::VisemeModel> m = viseme::train_viseme_model(takes, options);
    EXPECT_TRUE(m.ok()) << m.status().message();
    out->model = *std::move(m);
    return out;
  }();
  return *trained;
}

}  // namespace exvis::testing
