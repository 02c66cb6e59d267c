// Models trained once per test program on small built-in corpora (models/synthetic), for tests
// that need a real model rather than hand-made numbers. Header-only: a test links the libraries
// of the models it uses (exvis_synthetic, exvis_expression, exvis_viseme).
#pragma once

#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "models/expression/expression_model.h"
#include "models/synthetic/corpus.h"

namespace exvis::testing {

// 4 sentences (neutral and happy takes, in corpus order: s01 neutral, s01 happy, ...) of a
// 600-vertex face; the model is trained on the first 3 pairs, so s04 is held out.
struct HappyModel {
  synthetic::Corpus corpus;
  expression::ExpressionModel model;
};

inline const HappyModel& happy_model() {
  static const HappyModel* trained = [] {
    synthetic::CorpusOptions o;
    o.sentences = 4;
    o.expressions = {"happy"};
    o.vertices = 600;
    StatusOr<synthetic::Corpus> c = synthetic::make_corpus(o);
    EXPECT_TRUE(c.ok()) << c.status().message();
    auto* out = new HappyModel{*std::move(c), {}};
    std::vector<expression::TrainingPair> pairs;
    for (int i = 0; i < 3; ++i) {
      pairs.push_back({&out->corpus.takes[2 * i].sequence.frames,
                       &out->corpus.takes[2 * i + 1].sequence.frames, out->corpus.takes[2 * i].sentence_id});
    }
    StatusOr<expression::ExpressionModel> model =
        expression::train_expression_model(pairs, "happy", expression::TrainingOptions());
    EXPECT_TRUE(model.ok()) << model.status().message();
    out->model = *std::move(model);
    return out;
  }();
  return *trained;
}

}  // namespace exvis::testing
