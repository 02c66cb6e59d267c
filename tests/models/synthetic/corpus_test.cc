// The built-in corpus with known truth: layout, determinism, closures, the known time warps,
// speech truth under the warp, expressions in the mesh, options, and synthesis from phones.
#include "models/synthetic/corpus.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "models/synthetic/pose.h"
#include "models/synthetic/sentences.h"

namespace exvis::synthetic {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

const Corpus& default_corpus() {
  static const Corpus corpus = [] {
    StatusOr<Corpus> c = make_corpus({});
    EXPECT_TRUE(c.ok()) << c.status().to_string();
    return std::move(*c);
  }();
  return corpus;
}

const Take& neutral_of(const Corpus& corpus, const Take& take) {
  const Take* neutral = corpus.find(take.sentence_id, "neutral");
  EXPECT_NE(neutral, nullptr) << take.sentence_id;
  return *neutral;
}

// Linear interpolation of per-frame values (frame k at k / fps) at time t, s.
double at_time(const Eigen::Ref<const Eigen::VectorXd>& values, double fps, double t) {
  const double x = std::clamp(t * fps, 0.0, static_cast<double>(values.size() - 1));
  const int k = std::min(static_cast<int>(x), static_cast<int>(values.size()) - 2);
  const double w = x - k;
  return (1.0 - w) * values[k] + w * values[k + 1];
}

double correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd x = a.array() - a.mean(), y = b.array() - b.mean();
  return x.dot(y) / std::sqrt(x.squaredNorm() * y.squaredNorm());
}

TEST(CorpusTest, DefaultCorpusHasEveryStyleOfEverySentence) {
  const Corpus& corpus = default_corpus();
  ASSERT_EQ(corpus.takes.size(), 32u);
  const int n = corpus.face.num_vertices();
  EXPECT_NEAR(n, 3000, 150);
  const std::vector<std::string> styles = {"neutral", "happy", "sad", "angry"};
  for (size_t i = 0; i < corpus.takes.size(); ++i) {
    const Take& take = corpus.takes[i];
    const Sentence& sentence = builtin_sentences()[i / 4];
    EXPECT_EQ(take.sentence_id, sentence.id);
    EXPECT_EQ(take.text, sentence.text);
    EXPECT_EQ(take.expression, styles[i % 4]);
    EXPECT_EQ(take.sequence.name, take.sentence_id + "_" + take.expression);
    EXPECT_EQ(take.annotation.name, take.sequence.name);
    const int frames = frame_count(take.time_warp.expressive_duration(), 30.0);
    EXPECT_EQ(take.sequence.num_frames(), frames);
    EXPECT_EQ(take.sequence.num_points(), n);
    EXPECT_EQ(take.sequence.frame_rate, 30.0);
    EXPECT_EQ(take.sequence.topology.triangles, corpus.face.topology.triangles);
    EXPECT_EQ(take.speech_truth.rows(), frames);
    EXPECT_EQ(take.speech_truth.cols(), kNumSpeechParams);
    EXPECT_EQ(take.expression_truth.rows(), frames);
    EXPECT_EQ(take.expression_truth.cols(), kNumExpressionParams);
    EXPECT_EQ(take.intensity.size(), frames);
    EXPECT_EQ(take.warp.size(), frames);
    // About 2-3 s a take, silence first and last.
    EXPECT_GT(take.time_warp.expressive_duration(), 1.2);
    EXPECT_LT(take.time_warp.expressive_duration(), 3.5);
    EXPECT_EQ(take.annotation.segments.front().label, "sil");
    EXPECT_EQ(take.annotation.segments.back().label, "sil");
    EXPECT_NEAR(take.annotation.segments.back().end, take.time_warp.expressive_duration(), 1e-9);
  }
  EXPECT_EQ(corpus.find("s03", "sad"), &corpus.takes[10]);
  EXPECT_EQ(corpus.find("s03", "bored"), nullptr);
}

TEST(CorpusTest, SameSeedSameCorpusOtherSeedAnother) {
  CorpusOptions options;
  options.sentences = 2;
  options.vertices = 1000;
  StatusOr<Corpus> a = make_corpus(options), b = make_corpus(options);
  options.seed = 2;
  StatusOr<Corpus> c = make_corpus(options);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(a->takes.size(), b->takes.size());
  for (size_t i = 0; i < a->takes.size(); ++i) {
    EXPECT_EQ(a->takes[i].sequence.frames, b->takes[i].sequence.frames) << i;
    EXPECT_EQ(a->takes[i].speech_truth, b->takes[i].speech_truth);
    EXPECT_EQ(a->takes[i].expression_truth, b->takes[i].expression_truth);
    EXPECT_EQ(a->takes[i].warp, b->takes[i].warp);
    ASSERT_EQ(a->takes[i].annotation.segments.size(), b->takes[i].annotation.segments.size());
    for (size_t s = 0; s < a->takes[i].annotation.segments.size(); ++s) {
      EXPECT_EQ(a->takes[i].annotation.segments[s].end, b->takes[i].annotation.segments[s].end);
    }
  }
  // Another seed draws other durations (so other frame counts or at least other frames).
  EXPECT_NE(a->takes[0].annotation.segments[3].end, c->takes[0].annotation.segments[3].end);
  EXPECT_EQ(a->face.rest, c->face.rest) << "the face itself depends on face_seed only";
}

TEST(CorpusTest, EveryBilabialClosesTheMouthAndOpenVowelsOpenIt) {
  const Corpus& corpus = default_corpus();
  int closures = 0, vowels = 0;
  for (const Take& take : corpus.takes) {
    const Eigen::VectorXd opening = mouth_opening(corpus.face, take.sequence.frames);
    const double fps = take.sequence.frame_rate;
    for (const Segment& s : take.annotation.segments) {
      if (s.label == "p" || s.label == "b" || s.label == "m") {
        const int k = std::min(static_cast<int>(std::lround(0.5 * (s.start + s.end) * fps)),
                               static_cast<int>(opening.size()) - 1);
        EXPECT_LT(opening[k], 0.5)
            << take.sequence.name << ": '" << s.label << "' at " << s.start << " s";
        ++closures;
      }
      const bool open_vowel = s.label == "aa" || s.label == "ae" || s.label == "ao" ||
                              s.label == "aw" || s.label == "ay";
      if (take.expression == "neutral" && open_vowel) {
        double widest = 0.0;
        for (int k = static_cast<int>(std::ceil(s.start * fps));
             k <= s.end * fps && k < opening.size(); ++k) {
          widest = std::max(widest, opening[k]);
        }
        EXPECT_GT(widest, 5.0) << take.sequence.name << ": '" << s.label << "' at " << s.start
                               << " s";
        ++vowels;
      }
    }
  }
  int bilabials = 0;
  for (int i = 0; i < 8; ++i) {
    for (const std::string& p : split_phones(builtin_sentences()[i].phones))
      bilabials += p == "p" || p == "b" || p == "m";
  }
  EXPECT_EQ(closures, 4 * bilabials);  // every one, in every style
  EXPECT_GT(vowels, 15);
}

TEST(CorpusTest, MouthCavityStaysBehindTheFaceInEveryFrame) {
  // Rendered with a depth buffer, the cavity must only show through the open mouth: in every
  // frame each cavity vertex lies behind the face surface in front of it.
  const Corpus& corpus = default_corpus();
  const FaceModel& face = corpus.face;
  std::vector<int> cavity, surface;
  for (int v = 0; v < face.num_vertices(); ++v) {
    (face.region(Region::kMouthCavity)[v] == 1.0f ? cavity : surface).push_back(v);
  }
  ASSERT_FALSE(cavity.empty());
  // Candidates in front of each cavity vertex: the 40 surface vertices nearest to it at rest.
  std::vector<std::vector<int>> near(cavity.size());
  for (size_t c = 0; c < cavity.size(); ++c) {
    std::vector<std::pair<float, int>> d;
    for (int s : surface) {
      d.push_back(
          {(face.rest.segment<2>(3 * s) - face.rest.segment<2>(3 * cavity[c])).squaredNorm(), s});
    }
    std::partial_sort(d.begin(), d.begin() + 40, d.end());
    for (int k = 0; k < 40; ++k) near[c].push_back(d[k].second);
  }
  double clearance = 1e9;
  for (const Take& take : corpus.takes) {
    const Frames& f = take.sequence.frames;
    for (int t = 0; t < f.rows(); ++t) {
      for (size_t c = 0; c < cavity.size(); ++c) {
        const int v = cavity[c];
        int front = near[c][0];
        float best = 1e30f;
        for (int s : near[c]) {
          const float d = std::pow(f(t, 3 * s) - f(t, 3 * v), 2.0f) +
                          std::pow(f(t, 3 * s + 1) - f(t, 3 * v + 1), 2.0f);
          if (d < best) best = d, front = s;
        }
        clearance = std::min(clearance, static_cast<double>(f(t, 3 * front + 2) - f(t, 3 * v + 2)));
      }
    }
  }
  EXPECT_GT(clearance, 2.0) << "mm between the cavity and the face in front of it";
}

TEST(CorpusTest, ExpressiveTakesFollowTheirKnownWarp) {
  const Corpus& corpus = default_corpus();
  for (const Take& take : corpus.takes) {
    const Take& neutral = neutral_of(corpus, take);
    const double fps = take.sequence.frame_rate;
    if (take.expression == "neutral") {
      for (int k = 0; k < take.warp.size(); ++k) EXPECT_EQ(take.warp[k], k / fps);
      continue;
    }
    const double neutral_duration = neutral.time_warp.neutral_duration();
    EXPECT_NEAR(take.time_warp.neutral_duration(), neutral_duration, 1e-12);
    EXPECT_EQ(take.warp[0], 0.0);
    EXPECT_LE(take.warp[take.warp.size() - 1], neutral_duration);
    double slowest = 1e9, fastest = 0.0;
    for (int k = 0; k + 1 < take.warp.size(); ++k) {
      const double rate = (take.warp[k + 1] - take.warp[k]) * fps;  // neutral s per expressive s
      slowest = std::min(slowest, rate);
      fastest = std::max(fastest, rate);
    }
    EXPECT_GE(slowest, 0.8) << take.sequence.name;
    EXPECT_LE(fastest, 1.25) << take.sequence.name;
    EXPECT_GT(fastest - slowest, 0.03) << take.sequence.name << ": the warp is not uniform";
    const double ratio = take.time_warp.expressive_duration() / neutral_duration;
    if (take.expression == "sad") {
      EXPECT_GT(ratio, 1.05) << "sad speech is slower";
    } else {
      EXPECT_LT(ratio, 0.97) << take.expression << " speech is faster";
    }
    // The annotation is the neutral one carried through the warp.
    ASSERT_EQ(take.annotation.segments.size(), neutral.annotation.segments.size());
    for (size_t s = 0; s < take.annotation.segments.size(); ++s) {
      EXPECT_EQ(take.annotation.segments[s].label, neutral.annotation.segments[s].label);
      EXPECT_NEAR(take.time_warp.neutral_time(take.annotation.segments[s].start),
                  neutral.annotation.segments[s].start, 1e-9);
      EXPECT_NEAR(take.time_warp.neutral_time(take.annotation.segments[s].end),
                  neutral.annotation.segments[s].end, 1e-9);
    }
  }
}

TEST(CorpusTest, ExpressiveSpeechTruthIsTheNeutralSpeechUnderTheWarp) {
  const Corpus& corpus = default_corpus();
  for (const Take& take : corpus.takes) {
    const Take& neutral = neutral_of(corpus, take);
    // Exactly: the neutral phones, read at the warped times.
    StatusOr<SpeechPlan> plan = plan_speech(neutral.annotation);
    ASSERT_TRUE(plan.ok());
    EXPECT_LT((speech_parameters(*plan, take.warp) - take.speech_truth).cwiseAbs().maxCoeff(),
              1e-12)
        << take.sequence.name;
    if (take.expression == "neutral") continue;
    // From the recorded truth alone: speech_expressive(t) ~ speech_neutral(warp(t)), up to the
    // error of interpolating the neutral frames (30 fps) between samples.
    const double fps = take.sequence.frame_rate;
    for (int p : {kJaw, kRounding, kSpreading}) {
      Eigen::VectorXd resampled(take.warp.size());
      for (int k = 0; k < take.warp.size(); ++k)
        resampled[k] = at_time(neutral.speech_truth.col(p), fps, take.warp[k]);
      const Eigen::VectorXd expressive = take.speech_truth.col(p);
      const double range =
          neutral.speech_truth.col(p).maxCoeff() - neutral.speech_truth.col(p).minCoeff();
      if (range < 0.05) continue;  // e.g. no rounded phone in the sentence
      EXPECT_GT(correlation(expressive, resampled), 0.995)
          << take.sequence.name << " " << kSpeechParamNames[p];
      EXPECT_LT((expressive - resampled).cwiseAbs().mean(), 0.02 * range)
          << take.sequence.name << " " << kSpeechParamNames[p];
    }
  }
}

TEST(CorpusTest, MouthMovementsSurviveTheExpression) {
  const Corpus& corpus = default_corpus();
  for (const Take& take : corpus.takes) {
    if (take.expression == "neutral") continue;
    const Take& neutral = neutral_of(corpus, take);
    const Eigen::VectorXd opening = mouth_opening(corpus.face, take.sequence.frames);
    const Eigen::VectorXd neutral_opening = mouth_opening(corpus.face, neutral.sequence.frames);
    Eigen::VectorXd resampled(opening.size());
    for (int k = 0; k < opening.size(); ++k)
      resampled[k] = at_time(neutral_opening, 30.0, take.warp[k]);
    EXPECT_GT(correlation(opening, resampled), 0.88) << take.sequence.name;
    // ...scaled by the emotion: sad speech opens the jaw less (labiodentals, which tuck the lip
    // to the teeth whatever the jaw, are why this compares the widest openings).
    if (take.expression == "sad") {
      EXPECT_LT(opening.maxCoeff(), 0.85 * neutral_opening.maxCoeff()) << take.sequence.name;
    }
  }
}

TEST(CorpusTest, ExpressionsShowInTheMesh) {
  const Corpus& corpus = default_corpus();
  const KeyPoints& key = corpus.face.key_points;
  for (const Take& take : corpus.takes) {
    if (take.expression == "neutral") continue;
    const Take& neutral = neutral_of(corpus, take);
    // Compare each well-expressed frame with the neutral frame saying the same thing.
    double corner_up = 0, corner_out = 0, inner_brow_up = 0, brow_down = 0;
    int count = 0;
    for (int k = 0; k < take.sequence.num_frames(); ++k) {
      if (take.intensity[k] < 0.7) continue;
      const int j = std::min(static_cast<int>(std::lround(take.warp[k] * 30.0)),
                             neutral.sequence.num_frames() - 1);
      const auto d = [&](int point, int axis) {
        return take.sequence.frames(k, 3 * point + axis) -
               neutral.sequence.frames(j, 3 * point + axis);
      };
      corner_up += 0.5 * (d(key.lip_corner_left, 1) + d(key.lip_corner_right, 1));
      corner_out += 0.5 * (d(key.lip_corner_left, 0) - d(key.lip_corner_right, 0));
      inner_brow_up += 0.5 * (d(key.brow_inner_left, 1) + d(key.brow_inner_right, 1));
      brow_down -= 0.25 * (d(key.brow_inner_left, 1) + d(key.brow_inner_right, 1) +
                           d(key.brow_mid_left, 1) + d(key.brow_mid_right, 1));
      ++count;
    }
    ASSERT_GT(count, 20) << take.sequence.name;
    corner_up /= count, corner_out /= count, inner_brow_up /= count, brow_down /= count;
    if (take.expression == "happy") {
      EXPECT_GT(corner_up, 2.5) << take.sequence.name;
      EXPECT_GT(corner_out, 2.0) << take.sequence.name;
    } else if (take.expression == "sad") {
      EXPECT_GT(inner_brow_up, 2.0) << take.sequence.name;
      EXPECT_LT(corner_up, -1.5) << take.sequence.name;
    } else if (take.expression == "angry") {
      EXPECT_GT(brow_down, 2.5) << take.sequence.name;
      EXPECT_LT(corner_out, -0.5) << take.sequence.name;
    }
  }
}

TEST(CorpusTest, ExpressionTruthIsTheEnvelopeTimesTheProfile) {
  const Corpus& corpus = default_corpus();
  for (const Take& take : corpus.takes) {
    if (take.expression == "neutral") {
      EXPECT_EQ(take.expression_truth.cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ(take.intensity.cwiseAbs().maxCoeff(), 0.0);
      continue;
    }
    const auto profile = expression_profile(*parse_expression(take.expression));
    EXPECT_EQ(take.intensity[0], 0.0) << "each take starts neutral";
    EXPECT_GT(take.intensity.maxCoeff(), 0.75);
    EXPECT_LT(take.intensity.maxCoeff(), 1.13);
    for (int k = 0; k < take.intensity.size(); ++k) {
      EXPECT_DOUBLE_EQ(take.intensity[k],
                       intensity_at(take.track, k / 30.0, take.time_warp.expressive_duration()));
      for (int q = 0; q < kNumExpressionParams; ++q) {
        ASSERT_DOUBLE_EQ(take.expression_truth(k, q), take.intensity[k] * profile[q]);
      }
    }
  }
}

TEST(CorpusTest, NoiseHasTheRequestedLevel) {
  CorpusOptions options;
  options.sentences = 1;
  options.vertices = 1000;
  options.expressions = {"happy"};
  options.noise_mm = 0.0;
  StatusOr<Corpus> clean = make_corpus(options);
  options.noise_mm = 0.05;
  StatusOr<Corpus> noisy = make_corpus(options);
  ASSERT_TRUE(clean.ok() && noisy.ok());
  for (size_t i = 0; i < clean->takes.size(); ++i) {
    const Eigen::ArrayXXd d =
        (noisy->takes[i].sequence.frames - clean->takes[i].sequence.frames).cast<double>().array();
    EXPECT_NEAR(d.mean(), 0.0, 0.002);
    EXPECT_NEAR(std::sqrt(d.square().mean()), 0.05, 0.0025);
    EXPECT_LE(d.abs().maxCoeff(), 0.05 * 2.0 * std::sqrt(3.0) + 1e-4) << "bounded noise";
    EXPECT_EQ(noisy->takes[i].speech_truth, clean->takes[i].speech_truth) << "truth is noise-free";
  }
}

TEST(CorpusTest, Landmarks68AreTheLandmarkColumnsOfTheMesh) {
  CorpusOptions options;
  options.sentences = 1;
  options.vertices = 1000;
  options.noise_mm = 0.0;
  StatusOr<Corpus> mesh = make_corpus(options);
  options.landmarks68 = true;
  StatusOr<Corpus> landmarks = make_corpus(options);
  ASSERT_TRUE(mesh.ok() && landmarks.ok());
  const std::vector<int> indices(mesh->face.landmarks68.begin(), mesh->face.landmarks68.end());
  for (size_t i = 0; i < mesh->takes.size(); ++i) {
    const Sequence& s = landmarks->takes[i].sequence;
    EXPECT_EQ(s.num_points(), 68);
    EXPECT_TRUE(s.topology.empty());
    const Frames expected = select_points(mesh->takes[i].sequence.frames, indices);
    EXPECT_LT((s.frames - expected).cwiseAbs().maxCoeff(), 1e-3f);
    // The OpenFace mouth opening |62 - 66| is the mesh's.
    EXPECT_LT((point_distance(s.frames, 62, 66) -
               mouth_opening(mesh->face, mesh->takes[i].sequence.frames))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-3);
  }
}

TEST(CorpusTest, SizeRateSentenceAndWarpOptions) {
  CorpusOptions options;
  options.sentences = 1;
  options.vertices = 1500;
  options.frame_rate = 60.0;
  options.expressions = {"sad"};
  StatusOr<Corpus> c = make_corpus(options);
  ASSERT_TRUE(c.ok());
  EXPECT_NEAR(c->face.num_vertices(), 1500, 75);
  ASSERT_EQ(c->takes.size(), 2u);
  EXPECT_EQ(c->takes[0].sequence.num_frames(),
            frame_count(c->takes[0].time_warp.expressive_duration(), 60.0));
  EXPECT_EQ(c->takes[0].sequence.frame_rate, 60.0);
  EXPECT_EQ(c->takes[1].expression, "sad");

  // More sentences than built in: they repeat with new durations.
  options = {};
  options.sentences = 16;
  options.vertices = 500;
  options.expressions = {};
  c = make_corpus(options);
  ASSERT_TRUE(c.ok());
  ASSERT_EQ(c->takes.size(), 16u);
  EXPECT_EQ(c->takes[14].sentence_id, "s01_r2");
  EXPECT_EQ(c->takes[14].text, c->takes[0].text);
  EXPECT_NE(c->takes[14].annotation.segments[2].end, c->takes[0].annotation.segments[2].end);

  // Without warps the expressive take keeps the neutral timing.
  options = {};
  options.sentences = 1;
  options.vertices = 500;
  options.time_warp = false;
  c = make_corpus(options);
  ASSERT_TRUE(c.ok());
  for (const Take& take : c->takes) {
    EXPECT_EQ(take.sequence.num_frames(), c->takes[0].sequence.num_frames());
    EXPECT_EQ(take.warp, c->takes[0].warp);
  }
}

TEST(CorpusTest, BadOptionsAreNamed) {
  const auto message = [](CorpusOptions o) { return make_corpus(o).status().message(); };
  CorpusOptions o;
  o.sentences = 0;
  EXPECT_EQ(message(o), "synthetic corpus: sentences = 0, expected a count in [1, 10000]");
  o = {};
  o.expressions = {"happy", "joyful"};
  EXPECT_EQ(message(o),
            "synthetic corpus: expressions[1]: unknown expression 'joyful'; expected one of "
            "neutral, happy, sad, angry");
  o.expressions = {"neutral"};
  EXPECT_EQ(message(o),
            "synthetic corpus: expressions[0]: 'neutral' is always generated; list only expressive "
            "styles");
  o.expressions = {"sad", "angry", "sad"};
  EXPECT_EQ(message(o), "synthetic corpus: expressions[2]: 'sad' is listed twice");
  o = {};
  o.frame_rate = 0.0;
  EXPECT_EQ(message(o),
            "synthetic corpus: frame_rate = 0.000000, expected frames per second in (0, 1000]");
  o = {};
  o.noise_mm = -1.0;
  EXPECT_EQ(message(o),
            "synthetic corpus: noise_mm = -1.000000, expected a standard deviation in [0, 10] mm");
  o = {};
  o.vertices = 10;
  EXPECT_EQ(message(o),
            "synthetic corpus: synthetic face: vertices = 10, expected a count in [500, 250000]");
}

TEST(AnimateTest, AnyPhoneAnnotationWithGapsAndStressMarks) {
  const FaceModel& face = default_corpus().face;
  Annotation phones;
  phones.name = "hello.TextGrid";
  phones.segments = {{"HH", 0.30, 0.36},  {"AH0", 0.36, 0.42}, {"L", 0.42, 0.48},
                     {"OW1", 0.48, 0.66}, {"sp", 0.66, 0.80},  {"M", 1.00, 1.07},
                     {"AY1", 1.07, 1.25}};
  ExpressionTrack happy;
  happy.expression = Expression::kHappy;
  StatusOr<Performance> p = perform(face, phones, happy, {.frame_rate = 25.0});
  ASSERT_TRUE(p.ok()) << p.status().to_string();
  const int frames = frame_count(1.25, 25.0);
  EXPECT_EQ(p->sequence.num_frames(), frames);
  EXPECT_EQ(p->sequence.num_points(), face.num_vertices());
  EXPECT_EQ(p->sequence.frame_rate, 25.0);
  EXPECT_EQ(p->sequence.name, "hello.TextGrid");
  EXPECT_EQ(p->speech_truth.rows(), frames);
  EXPECT_EQ(p->expression_truth.rows(), frames);
  EXPECT_GT(p->intensity.maxCoeff(), 0.8);
  // The m at 1.00-1.07 s closes the lips after a pause; the ow before it rounds them.
  const Eigen::VectorXd opening = mouth_opening(face, p->sequence.frames);
  EXPECT_LT(opening[static_cast<int>(std::lround(1.035 * 25.0))], 0.5);
  EXPECT_GT(p->speech_truth(static_cast<int>(std::lround(0.6 * 25.0)), kRounding), 0.5);
  // animate gives the same frames; landmarks on request.
  StatusOr<Sequence> s = animate(face, phones, happy, {.frame_rate = 25.0});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->frames, p->sequence.frames);
  s = animate(face, phones, happy, {.frame_rate = 25.0, .landmarks68 = true});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->num_points(), 68);
  EXPECT_TRUE(s->topology.empty());
}

TEST(AnimateTest, ReproducesACorpusTakeFromItsAnnotation) {
  CorpusOptions options;
  options.sentences = 1;
  options.vertices = 800;
  options.noise_mm = 0.0;
  StatusOr<Corpus> c = make_corpus(options);
  ASSERT_TRUE(c.ok());
  const Take& neutral = c->takes[0];
  StatusOr<Sequence> s = animate(c->face, neutral.annotation, {}, {.frame_rate = 30.0});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->frames, neutral.sequence.frames);
}

TEST(AnimateTest, BadInputIsNamed) {
  const FaceModel& face = default_corpus().face;
  Annotation phones;
  phones.name = "hello.TextGrid";
  phones.segments = {{"hh", 0.30, 0.36}, {"ah", 0.36, 0.42}, {"xq", 0.42, 0.48}};
  StatusOr<Sequence> s = animate(face, phones, {});
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(
      s.status().message(),
      StartsWith(
          "hello.TextGrid: segment 2 (0.420-0.480 s): unknown phone 'xq'; expected one of aa"));
  phones.segments[2].label = "l";
  ExpressionTrack track;
  track.peak = 3.0;
  s = animate(face, phones, track);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().message(), "expression track: peak = 3.000000, expected a value in [0, 2]");
  s = animate(face, phones, {}, {.frame_rate = 0.0});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().message(),
            "animate: frame_rate = 0.000000, expected frames per second in (0, 1000]");
}

}  // namespace
}  // namespace exvis::synthetic
