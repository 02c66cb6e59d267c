// The viseme model on the built-in corpus: trained on some sentences, tested on held-out ones.
#include "models/viseme/viseme_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "models/synthetic/corpus.h"
#include "tests/support/test_data.h"

namespace exvis::viseme {
namespace {

struct NeutralCorpus {
  synthetic::Corpus corpus;
  std::vector<const synthetic::Take*> neutral;
  std::vector<TrainingTake> takes() const {
    std::vector<TrainingTake> out;
    for (const synthetic::Take* t : neutral) out.push_back({&t->sequence, &t->annotation});
    return out;
  }
  MouthPoints mouth() const {
    return {corpus.face.key_points.inner_upper_lip_mid, corpus.face.key_points.inner_lower_lip_mid};
  }
};

const NeutralCorpus& neutral_corpus() {
  static const NeutralCorpus* c = [] {
    synthetic::CorpusOptions o;
    o.sentences = 14;
    o.expressions = {};
    o.vertices = 1200;
    StatusOr<synthetic::Corpus> corpus = synthetic::make_corpus(o);
    EXPECT_TRUE(corpus.ok()) << corpus.status().message();
    auto* nc = new NeutralCorpus{*std::move(corpus), {}};
    for (const synthetic::Take& t : nc->corpus.takes) {
      if (t.expression == "neutral") nc->neutral.push_back(&t);
    }
    return nc;
  }();
  return *c;
}

// Leave one of the first eight sentences out (trained on seven; fewer leave a held-out phone
// unseen): the same measures on a smaller corpus, cheap enough for the sanitizer build, where the
// 14-sentence test below is not built. Measured: error 0.28-0.47 mm (mean face 0.76-0.97 mm),
// r 0.68-0.95, mouth r 0.79-0.97, lips at the 19 held-out p, b, m open 1.09 mm at most.
TEST(VisemeModel, LeaveOneOutOfEightSentences) {
  const NeutralCorpus& c = neutral_corpus();
  std::vector<TrainingTake> takes = c.takes();
  takes.resize(8);
  VisemeTrainOptions options;
  StatusOr<Grouping> backoff = default_backoff();
  ASSERT_TRUE(backoff.ok()) << backoff.status().message();
  options.backoff = *backoff;
  StatusOr<std::vector<SynthesisScore>> scores = leave_one_out(takes, options, c.mouth());
  ASSERT_TRUE(scores.ok()) << scores.status().message();
  ASSERT_EQ(scores->size(), 8u);
  int bilabials = 0;
  for (const SynthesisScore& s : *scores) {
    EXPECT_LT(s.mean_point_error, 0.65 * s.baseline_point_error) << s.name;
    EXPECT_GT(s.correlation, 0.6) << s.name;
    EXPECT_GT(s.mouth_correlation, 0.7) << s.name;
    if (s.bilabials > 0) {
      EXPECT_LT(s.max_bilabial_opening, 1.5) << s.name;
    }
    bilabials += s.bilabials;
  }
  EXPECT_EQ(bilabials, 19);
}

// The full evaluation: 14 folds of 13 training sentences (7 minutes under AddressSanitizer, so
// the sanitizer build runs the five-sentence test above instead).
#if !defined(__SANITIZE_ADDRESS__)
TEST(VisemeModel, LeaveOneSentenceOutMatchesHeldOutTakes) {
  const NeutralCorpus& c = neutral_corpus();
  ASSERT_EQ(c.neutral.size(), 14u);
  VisemeTrainOptions options;
  StatusOr<Grouping> backoff = default_backoff();
  ASSERT_TRUE(backoff.ok()) << backoff.status().message();
  options.backoff = *backoff;
  StatusOr<std::vector<SynthesisScore>> scores = leave_one_out(c.takes(), options, c.mouth());
  ASSERT_TRUE(scores.ok()) << scores.status().message();
  ASSERT_EQ(scores->size(), 14u);
  double error = 0, baseline = 0, r = 0, mouth_r = 0, opening = 0, mean_bilabial = 0,
         mean_open = 0;
  int bilabials = 0;
  for (const SynthesisScore& s : *scores) {
    error += s.mean_point_error / 14;
    baseline += s.baseline_point_error / 14;
    r += s.correlation / 14;
    mouth_r += s.mouth_correlation / 14;
    if (s.bilabials > 0) opening = std::max(opening, s.max_bilabial_opening);
    bilabials += s.bilabials;
    mean_bilabial += s.mean_bilabial_opening * s.bilabials;
    mean_open += s.mean_opening / 14;
    // Every held-out sentence is followed closely, well beyond the mean face.
    EXPECT_LT(s.mean_point_error, 0.45) << s.name;
    EXPECT_LT(s.mean_point_error, 0.6 * s.baseline_point_error) << s.name;
    EXPECT_GT(s.correlation, 0.75) << s.name;
    EXPECT_GT(s.mouth_correlation, 0.7) << s.name;
    std::printf("%s: frames %d error %.3f mm (mean face %.3f) r %.3f mouth r %.3f bilabials %d "
                "max opening %.3f mm (real %.3f)\n",
                s.name.c_str(), s.frames, s.mean_point_error, s.baseline_point_error,
                s.correlation, s.mouth_correlation, s.bilabials, s.max_bilabial_opening,
                s.real_max_bilabial_opening);
  }
  mean_bilabial /= bilabials;
  std::printf("mean: error %.3f mm (mean face %.3f) r %.3f mouth r %.3f, %d bilabials, opening at "
              "them %.2f mm on average, %.2f mm at most (mean opening of speech %.2f mm)\n",
              error, baseline, r, mouth_r, bilabials, mean_bilabial, opening, mean_open);
  EXPECT_LT(error, 0.33);
  EXPECT_GT(r, 0.9);
  EXPECT_GT(mouth_r, 0.9);
  EXPECT_EQ(bilabials, 28);
  // The lips close at every held-out p, b, m. Measured: 0.26 mm on average, 0.69 mm at most
  // (the real takes <= 0.2 mm; open vowels > 5 mm; speech 2.3 mm on average). Without the
  // closure constraint the dominance blend alone left 1.1 mm on average and 3.3 mm at most,
  // where a bilabial sits between open vowels.
  EXPECT_LT(opening, 1.0);
  EXPECT_LT(mean_bilabial, 0.4);
  EXPECT_LT(mean_bilabial, 0.2 * mean_open);
}
#endif

VisemeModel trained_model() {
  const NeutralCorpus& c = neutral_corpus();
  VisemeTrainOptions options;
  options.backoff = *default_backoff();
  StatusOr<VisemeModel> m = train_viseme_model(c.takes(), options);
  EXPECT_TRUE(m.ok()) << m.status().message();
  return *std::move(m);
}

// One training shared by the tests that only read the model; the determinism test trains its own.
const VisemeModel& cached_model() {
  static const VisemeModel m = trained_model();
  return m;
}

TEST(VisemeModel, TrainingAndSynthesisAreDeterministic) {
  const NeutralCorpus& c = neutral_corpus();
  VisemeModel a = trained_model();
  VisemeModel b = trained_model();
  ASSERT_EQ(a.classes.size(), b.classes.size());
  for (size_t i = 0; i < a.classes.size(); ++i) {
    EXPECT_EQ(a.classes[i].target, b.classes[i].target) << a.classes[i].label;
    EXPECT_EQ(a.classes[i].dominance, b.classes[i].dominance) << a.classes[i].label;
  }
  StatusOr<Sequence> x = synthesize(a, c.neutral[0]->annotation, 30.0);
  StatusOr<Sequence> y = synthesize(b, c.neutral[0]->annotation, 30.0);
  ASSERT_TRUE(x.ok() && y.ok());
  EXPECT_EQ(x->frames, y->frames);
  // Frames cover [0, end of the last segment) at the chosen rate, with the take's topology.
  EXPECT_EQ(x->num_frames(), c.neutral[0]->sequence.num_frames());
  EXPECT_EQ(x->topology.triangles, c.neutral[0]->sequence.topology.triangles);
  StatusOr<Sequence> fast = synthesize(a, c.neutral[0]->annotation, 60.0);
  ASSERT_TRUE(fast.ok());
  EXPECT_NEAR(fast->num_frames(), 2 * x->num_frames(), 1);
  // Trained on it, the model reproduces a take better than held out.
  SynthesisScore s = score_synthesis(x->frames, c.neutral[0]->sequence, c.neutral[0]->annotation,
                                     a.shape.mean, c.mouth());
  EXPECT_LT(s.mean_point_error, 0.3);
}

TEST(VisemeModel, UnknownPhonesAreAnErrorOrSilenceOnRequest) {
  const VisemeModel& m = cached_model();
  Annotation phones{{{"sil", 0.0, 0.2}, {"b", 0.2, 0.3}, {"xx", 0.3, 0.45}, {"aa", 0.45, 0.6}},
                    "take.TextGrid"};
  StatusOr<Sequence> bad = synthesize(m, phones, 30.0);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("take.TextGrid: segment 2 (0.300-0.450 s): unknown phone "
                                        "'xx'; expected one of aa"),
            std::string::npos)
      << bad.status().message();
  StatusOr<Sequence> quiet = synthesize(m, phones, 30.0, UnknownPhone::kSilence);
  ASSERT_TRUE(quiet.ok()) << quiet.status().message();
  phones.segments[2].label = "sil";
  StatusOr<Sequence> silent = synthesize(m, phones, 30.0);
  ASSERT_TRUE(silent.ok());
  EXPECT_EQ(quiet->frames, silent->frames);
}

TEST(VisemeModel, EmptyOrBrokenAnnotationIsAnError) {
  const VisemeModel& m = cached_model();
  StatusOr<Sequence> empty = synthesize(m, Annotation{{}, "empty.lab"}, 30.0);
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.status().message(), "empty.lab: no phone segments");
  StatusOr<Sequence> backwards = synthesize(m, Annotation{{{"aa", 0.5, 0.4}}, "x.lab"}, 30.0);
  ASSERT_FALSE(backwards.ok());
  EXPECT_NE(backwards.status().message().find("segment 0 (0.500-0.400 s)"), std::string::npos);
  StatusOr<Sequence> overlap =
      synthesize(m, Annotation{{{"aa", 0.0, 0.4}, {"b", 0.3, 0.5}}, "x.lab"}, 30.0);
  ASSERT_FALSE(overlap.ok());
  EXPECT_NE(overlap.status().message().find("starts before the previous segment ends"),
            std::string::npos);
  EXPECT_FALSE(synthesize(m, Annotation{{{"aa", 0.0, 0.4}}, "x.lab"}, 0.0).ok());
}

TEST(VisemeModel, BackoffGivesUntrainedPhonesAVisemeMate) {
  const VisemeModel& m = cached_model();
  // "th", "y" and "zh" are in no built-in sentence; Neti et al. group them with trained phones.
  for (const char* phone : {"th", "y", "zh"}) {
    EXPECT_GE(m.find_class(phone), 0) << phone;
    ASSERT_EQ(m.backed_off.count(phone), 1u) << phone;
    EXPECT_EQ(m.find_class(phone), m.find_class(m.backed_off.at(phone))) << phone;
  }
  EXPECT_EQ(m.backed_off.count("b"), 0u);
  EXPECT_EQ(m.find_class("AA1"), m.find_class("aa"));
  EXPECT_EQ(m.find_class("sp"), m.find_class("sil"));
}

}  // namespace
}  // namespace exvis::viseme
