// Phones, coarticulated speech parameters and the duration model: bilabials seal the lips in
// every context, open vowels open, rounding is anticipated, bad annotations are named.
#include "models/synthetic/speech.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "models/synthetic/pose.h"
#include "models/synthetic/sentences.h"

namespace exvis::synthetic {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// Back-to-back segments from (label, duration ms) pairs, starting at 0.
Annotation timed(std::initializer_list<std::pair<const char*, double>> phones,
                 const std::string& name = "test") {
  Annotation a;
  a.name = name;
  double t = 0.0;
  for (const auto& [label, ms] : phones) {
    a.segments.push_back({label, t, t + ms / 1000.0});
    t += ms / 1000.0;
  }
  return a;
}

double centre(const Annotation& a, size_t i) {
  return 0.5 * (a.segments[i].start + a.segments[i].end);
}

Eigen::RowVectorXd at_time(const Annotation& a, double t) {
  StatusOr<SpeechPlan> plan = plan_speech(a);
  EXPECT_TRUE(plan.ok()) << plan.status().to_string();
  Eigen::VectorXd times(1);
  times << t;
  return speech_parameters(*plan, times).row(0);
}

const FaceModel& face() {
  static const FaceModel model = *make_face({});
  return model;
}

// Mouth opening (mm) of one frame with these speech parameters and an expression at full intensity.
double opening(const Eigen::RowVectorXd& s, Expression e) {
  const auto profile = expression_profile(e);
  const Eigen::RowVectorXd x =
      Eigen::Map<const Eigen::RowVectorXd>(profile.data(), kNumExpressionParams);
  StatusOr<Frames> f = pose(face(), s, x);
  EXPECT_TRUE(f.ok());
  return mouth_opening(face(), *f)[0];
}

TEST(PhonesTest, InventoryHasTheCmuPhonesAndSilence) {
  const std::span<const Phone> inventory = phone_inventory();
  EXPECT_EQ(inventory.size(), 40u);
  for (size_t i = 1; i < inventory.size(); ++i)
    EXPECT_LT(inventory[i - 1].label, inventory[i].label);
  for (const char* label :
       {"aa", "ae", "ah", "ao", "aw", "ay", "b",  "ch", "d", "dh", "eh", "er", "ey",
        "f",  "g",  "hh", "ih", "iy", "jh", "k",  "l",  "m", "n",  "ng", "ow", "oy",
        "p",  "r",  "s",  "sh", "t",  "th", "uh", "uw", "v", "w",  "y",  "z",  "zh"}) {
    const Phone* p = find_phone(label);
    ASSERT_NE(p, nullptr) << label;
    EXPECT_EQ(p->label, label);
    EXPECT_NE(p->phone_class, PhoneClass::kSilence);
  }
  for (const char* diphthong : {"aw", "ay", "ey", "ow", "oy"})
    EXPECT_EQ(find_phone(diphthong)->num_gestures, 2);
}

TEST(PhonesTest, LabelsAreNormalised) {
  EXPECT_EQ(find_phone("AA1")->label, "aa");
  EXPECT_EQ(find_phone("Sh")->label, "sh");
  EXPECT_EQ(find_phone("iy0")->label, "iy");
  for (const char* silence : {"", "sil", "SIL", "sp", "pau"})
    EXPECT_EQ(find_phone(silence)->label, "sil") << silence;
  for (const char* unknown : {"xx", "a", "aa3", "spn", "1"})
    EXPECT_EQ(find_phone(unknown), nullptr) << unknown;
  EXPECT_THAT(known_phone_labels(), StartsWith("aa ae ah ao aw ay b ch d"));
  EXPECT_THAT(known_phone_labels(), HasSubstr("z zh, silence: sil sp pau ''"));
}

TEST(SpeechTest, UnknownPhoneNamesTheFileSegmentAndTimes) {
  StatusOr<SpeechPlan> plan =
      plan_speech(timed({{"sil", 200}, {"k", 100}, {"xx", 80}}, "take_03.TextGrid"));
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().code(), ErrorCode::kInvalidInput);
  EXPECT_THAT(plan.status().message(), StartsWith("take_03.TextGrid: segment 2 (0.300-0.380 s): "
                                                  "unknown phone 'xx'; expected one of aa ae ah"));
}

TEST(SpeechTest, BadTimesAndOrderAreNamed) {
  Annotation a = timed({{"sil", 100}, {"aa", 100}}, "a.lab");
  a.segments[1].end = a.segments[1].start;
  StatusOr<SpeechPlan> plan = plan_speech(a);
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().message(),
            "a.lab: segment 1 (0.100-0.100 s): times must be finite with 0 <= start < end");
  a = timed({{"sil", 100}, {"aa", 100}}, "a.lab");
  a.segments[1].start = 0.05;
  plan = plan_speech(a);
  ASSERT_FALSE(plan.ok());
  EXPECT_THAT(plan.status().message(),
              StartsWith("a.lab: segment 1 (0.050-0.200 s): starts before the previous "
                         "segment ends (0.100 s)"));
  plan = plan_speech(Annotation{});
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().message(), "phone annotation: no segments; at least one phone expected");
}

TEST(SpeechTest, BilabialsSealTheLipsInEveryContext) {
  // Short closures between vowels that pull the jaw and lips every way; the closure centre
  // must still be sealed (mouth opening ~0) with and without expression.
  for (const char* vowel : {"aa", "ae", "ao", "iy", "uw", "ay"}) {
    for (const char* bilabial : {"p", "b", "m"}) {
      for (double ms : {35.0, 60.0}) {
        const Annotation a =
            timed({{"sil", 200}, {vowel, 90}, {bilabial, ms}, {vowel, 90}, {"sil", 200}});
        const Eigen::RowVectorXd s = at_time(a, centre(a, 2));
        EXPECT_GT(s[kLipClosure], 0.99)
            << vowel << " " << bilabial << " " << vowel << " " << ms << " ms";
        for (Expression e :
             {Expression::kNeutral, Expression::kHappy, Expression::kSad, Expression::kAngry}) {
          EXPECT_LT(opening(s, e), 0.5) << vowel << " " << bilabial << " " << expression_name(e);
        }
      }
    }
  }
}

TEST(SpeechTest, OpenVowelsOpenEvenBetweenBilabials) {
  for (const char* vowel : {"aa", "ae", "ao"}) {
    const Annotation a = timed({{"sil", 200}, {"b", 60}, {vowel, 100}, {"m", 60}, {"sil", 200}});
    const Eigen::RowVectorXd s = at_time(a, centre(a, 2));
    EXPECT_LT(s[kLipClosure], 0.05) << vowel;
    EXPECT_GT(opening(s, Expression::kNeutral), 6.0) << vowel;
  }
  // Close vowels open the mouth less than open ones.
  const Annotation open = timed({{"sil", 200}, {"aa", 120}, {"sil", 200}});
  const Annotation close = timed({{"sil", 200}, {"iy", 120}, {"sil", 200}});
  EXPECT_GT(opening(at_time(open, centre(open, 1)), Expression::kNeutral),
            2.0 * opening(at_time(close, centre(close, 1)), Expression::kNeutral));
}

TEST(SpeechTest, RoundingIsAnticipatedAcrossConsonants) {
  // "k uw" rounds the lips already during the k, "k iy" spreads them: the lip shape of k is
  // left to its neighbours (coarticulation), not a target of its own.
  const Annotation round = timed({{"sil", 200}, {"s", 80}, {"k", 70}, {"uw", 120}, {"sil", 200}});
  const Annotation spread = timed({{"sil", 200}, {"s", 80}, {"k", 70}, {"iy", 120}, {"sil", 200}});
  const Eigen::RowVectorXd k_round = at_time(round, centre(round, 2));
  const Eigen::RowVectorXd k_spread = at_time(spread, centre(spread, 2));
  EXPECT_GT(k_round[kRounding], 0.4);
  EXPECT_LT(k_spread[kRounding], 0.05);
  EXPECT_GT(k_spread[kSpreading], 0.4);
  // The vowels themselves reach (nearly) their targets.
  EXPECT_GT(at_time(round, centre(round, 3))[kRounding], 0.9);
  EXPECT_GT(at_time(spread, centre(spread, 3))[kSpreading], 0.9);
}

TEST(SpeechTest, LabiodentalsTuckTheLowerLip) {
  const Annotation a = timed({{"sil", 200}, {"aa", 100}, {"f", 80}, {"aa", 100}, {"sil", 200}});
  const Eigen::RowVectorXd s = at_time(a, centre(a, 2));
  EXPECT_GT(s[kLabiodental], 0.95);
  const double tucked =
      std::sqrt(kLabiodentalGap[0] * kLabiodentalGap[0] + kLabiodentalGap[1] * kLabiodentalGap[1] +
                kLabiodentalGap[2] * kLabiodentalGap[2]);
  EXPECT_NEAR(opening(s, Expression::kNeutral), tucked, 0.5);
}

TEST(SpeechTest, ParametersMoveSmoothlyAndStayInRange) {
  const std::span<const Sentence> sentences = builtin_sentences();
  StatusOr<Annotation> a = time_phones(split_phones(sentences[2].phones), {}, 5, "s03");
  ASSERT_TRUE(a.ok());
  StatusOr<SpeechPlan> plan = plan_speech(*a);
  ASSERT_TRUE(plan.ok());
  const int n = static_cast<int>(plan->duration * 1000.0);
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(n, 0.0, (n - 1) / 1000.0);
  const Eigen::MatrixXd s = speech_parameters(*plan, times);
  // No jumps: per millisecond the jaw moves less than 0.4 mm and no lip parameter more than a
  // tenth of its range (the fastest, a bilabial release, takes about 15 ms from shut to open).
  const Eigen::MatrixXd step = (s.bottomRows(n - 1) - s.topRows(n - 1)).cwiseAbs();
  EXPECT_LT(step.col(kJaw).maxCoeff(), 0.4);
  for (int p : {kLipClosure, kRounding, kSpreading, kLabiodental})
    EXPECT_LT(step.col(p).maxCoeff(), 0.1) << p;
  EXPECT_GE(s.col(kJaw).minCoeff(), 0.0);
  EXPECT_LE(s.col(kJaw).maxCoeff(), 12.0);
  for (int p : {kLipClosure, kRounding, kSpreading, kLabiodental}) {
    EXPECT_GE(s.col(p).minCoeff(), 0.0);
    EXPECT_LE(s.col(p).maxCoeff(), 1.0);
  }
}

TEST(SpeechTest, GapsAndTheTimeBeforeTheFirstPhoneAreSilence) {
  Annotation a;
  a.segments = {{"aa", 0.5, 0.6}, {"aa", 1.6, 1.7}};
  const Eigen::RowVectorXd before = at_time(a, 0.1), gap = at_time(a, 1.1),
                           vowel = at_time(a, 0.55);
  EXPECT_LT(before[kJaw], 1.0);
  EXPECT_LT(gap[kJaw], 1.0);
  EXPECT_GT(gap[kLipClosure], 0.9) << "lips rest closed in a pause";
  EXPECT_GT(vowel[kJaw], 9.0);
}

TEST(DurationTest, TimesPhonesDeterministicallyFromTheSeed) {
  const std::vector<std::string> phones = split_phones("k ih d z  aa r\tt ao k ih ng");
  ASSERT_EQ(phones.size(), 11u);
  StatusOr<Annotation> a = time_phones(phones, {}, 42, "kids");
  StatusOr<Annotation> b = time_phones(phones, {}, 42, "kids");
  StatusOr<Annotation> c = time_phones(phones, {}, 43, "kids");
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(a->segments.size(), phones.size() + 2);
  EXPECT_EQ(a->name, "kids");
  EXPECT_EQ(a->segments.front().label, "sil");
  EXPECT_EQ(a->segments.back().label, "sil");
  EXPECT_EQ(a->segments.front().start, 0.0);
  EXPECT_NEAR(a->segments.front().end, 0.45, 1e-12);
  bool differs = false;
  for (size_t i = 0; i < a->segments.size(); ++i) {
    EXPECT_EQ(a->segments[i].start, b->segments[i].start);
    EXPECT_EQ(a->segments[i].end, b->segments[i].end);
    if (i > 0) {
      EXPECT_EQ(a->segments[i].start, a->segments[i - 1].end) << "contiguous";
    }
    if (i > 0 && i + 1 < a->segments.size()) {
      EXPECT_EQ(a->segments[i].label, phones[i - 1]);
      const double mean = mean_duration(find_phone(phones[i - 1])->phone_class);
      const double d = a->segments[i].end - a->segments[i].start;
      // Log-normal jitter clamped at 3 sigma; the last vowel may be lengthened 1.3 times.
      EXPECT_GE(d, mean * std::exp(-0.45) - 1e-12);
      EXPECT_LE(d, 1.3 * mean * std::exp(0.45) + 1e-12);
      differs |=
          a->segments[i].end - a->segments[i].start != c->segments[i].end - c->segments[i].start;
    }
  }
  EXPECT_TRUE(differs) << "another seed, other durations";
  // Tempo 2 halves the speech, not the silences (no phone hits the minimum duration here).
  StatusOr<Annotation> fast =
      time_phones(phones, {.tempo = 2.0, .min_duration = 0.005}, 42, "kids");
  ASSERT_TRUE(fast.ok());
  const auto speech_time = [](const Annotation& x) {
    return x.segments[x.segments.size() - 2].end - x.segments[1].start;
  };
  EXPECT_NEAR(speech_time(*fast), 0.5 * speech_time(*a), 1e-9);
  EXPECT_NEAR(fast->segments.front().end, a->segments.front().end, 1e-12);
}

TEST(DurationTest, UnknownPhonesAndBadOptionsAreNamed) {
  StatusOr<Annotation> a = time_phones({"k", "ih", "qq", "z"}, {}, 1, "sentence 4");
  ASSERT_FALSE(a.ok());
  EXPECT_THAT(a.status().message(),
              StartsWith("sentence 4: phone 3 of 4: unknown phone 'qq'; expected one of aa"));
  a = time_phones({"k"}, {.tempo = 0.0}, 1, "x");
  ASSERT_FALSE(a.ok());
  EXPECT_THAT(a.status().message(), StartsWith("x: duration options out of range"));
  a = time_phones({}, {}, 1, "x");
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(), "x: no phones to time");
}

TEST(SentencesTest, BuiltInSentencesAreValidArpabet) {
  const std::span<const Sentence> sentences = builtin_sentences();
  ASSERT_GE(sentences.size(), 10u);
  EXPECT_EQ(sentences[0].text, "kids are talking by the door");
  EXPECT_EQ(sentences[0].phones, "k ih d z aa r t ao k ih ng b ay dh ah d ao r");
  EXPECT_EQ(sentences[1].text, "dogs are sitting by the door");
  std::set<std::string> ids, used;
  for (const Sentence& s : sentences) {
    EXPECT_TRUE(ids.insert(std::string(s.id)).second) << s.id;
    for (const std::string& p : split_phones(s.phones)) {
      ASSERT_NE(find_phone(p), nullptr) << s.id << ": " << p;
      used.insert(p);
    }
  }
  // Every lip gesture the model knows is exercised by the corpus.
  for (const char* p : {"p", "b", "m", "f", "v", "w", "uw", "iy", "ow", "sh", "aa"})
    EXPECT_TRUE(used.count(p)) << p;
}

}  // namespace
}  // namespace exvis::synthetic
