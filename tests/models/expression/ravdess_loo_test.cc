// Leave-one-out on the real RAVDESS actor-01 takes (4 neutral/happy and 4 neutral/sad pairs):
// the centring trap of DESIGN.md is detected, the paper's eq. 8 moves nothing, and the default
// `level` mode moves the held-out neutral toward its own (unseen) expressive take while keeping
// the mouth movements.
#include <cstdio>
#include <map>

#include <gtest/gtest.h>

#include "formats/openface_csv.h"
#include "formats/rigid_align.h"
#include "models/expression/evaluation.h"
#include "tests/support/test_data.h"

namespace exvis::expression {
namespace {

namespace fs = std::filesystem;

// RAVDESS names: 01-01-EE-II-SS-RR-01.csv (emotion 01 neutral, 03 happy, 04 sad; intensity 02
// for the emotions; statement SS and repetition RR).
std::string take_name(const std::string& emotion, const std::string& statement, const std::string& rep) {
  const std::string intensity = emotion == "01" ? "01" : "02";
  return "01-01-" + emotion + "-" + intensity + "-" + statement + "-" + rep + "-01.csv";
}

class Ravdess : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto data = testing::shared_data_dir();
    if (!data) return;
    const fs::path dir = *data / "ravdess" / "actor01";
    std::vector<std::string> names;
    for (const char* e : {"01", "03", "04"}) {
      for (const char* s : {"01", "02"}) {
        for (const char* r : {"01", "02"}) names.push_back(take_name(e, s, r));
      }
    }
    // All takes are rigidly aligned to one reference on the points that move least.
    std::vector<Frames> raw;
    Eigen::Index total = 0;
    for (const std::string& n : names) {
      StatusOr<formats::OpenFaceTake> take = formats::read_openface_csv(dir / n);
      ASSERT_TRUE(take.ok()) << take.status().message();
      total += take->sequence.frames.rows();
      raw.push_back(std::move(take->sequence.frames));
    }
    Frames all(total, raw.front().cols());
    Eigen::Index row = 0;
    for (const Frames& f : raw) {
      all.middleRows(row, f.rows()) = f;
      row += f.rows();
    }
    formats::RigidAlignOptions align;
    align.fit_points = formats::kOpenFaceStablePoints;
    StatusOr<formats::RigidAlignment> aligned = formats::align_to_mean(all, align);
    ASSERT_TRUE(aligned.ok()) << aligned.status().message();
    row = 0;
    takes_ = new std::map<std::string, Frames>();
    for (size_t i = 0; i < names.size(); ++i) {
      (*takes_)[names[i]] = aligned->frames.middleRows(row, raw[i].rows());
      row += raw[i].rows();
    }
  }
  static void TearDownTestSuite() {
    delete takes_;
    takes_ = nullptr;
  }
  void SetUp() override {
    if (takes_ == nullptr) GTEST_SKIP() << testing::missing_data_message();
  }

  static std::vector<TrainingPair> pairs(const std::string& emotion) {
    std::vector<TrainingPair> out;
    for (const char* s : {"01", "02"}) {
      for (const char* r : {"01", "02"}) {
        out.push_back({&takes_->at(take_name("01", s, r)), &takes_->at(take_name(emotion, s, r)),
                       std::string("statement ") + s + " rep " + r});
      }
    }
    return out;
  }

  static Evaluation evaluate(const std::string& emotion, const std::string& label,
                             EvaluationOptions options) {
    options.mouth_points = kInnerLips68;
    options.lip_corner_points = kLipCorners68;
    StatusOr<Evaluation> e = leave_one_out(pairs(emotion), label, options);
    EXPECT_TRUE(e.ok()) << e.status().message();
    if (!e.ok()) return {};
    std::printf("%s\n", format_evaluation(*e).c_str());
    return *e;
  }

  static const ModeSummary& summary(const Evaluation& e, TransformMode mode) {
    for (const ModeSummary& s : e.summary) {
      if (s.mode == mode) return s;
    }
    static const ModeSummary kNone;
    ADD_FAILURE() << "no summary for mode " << transform_mode_name(mode);
    return kNone;
  }

  static std::map<std::string, Frames>* takes_;
};

std::map<std::string, Frames>* Ravdess::takes_ = nullptr;

TEST_F(Ravdess, CentredSourcesMakeEquation8FlipEveryComponent) {
  // The trap: ICA sources measured from the aligned stack's mean, with a shape model fitted on
  // the same frames, give a_n = -a_e exactly, so eq. 8 flips every component by construction.
  TrainingOptions centred;
  centred.origin = IcaOrigin::kStackMean;
  for (const char* emotion : {"03", "04"}) {
    TrainingReport report;
    StatusOr<ExpressionModel> m = train_expression_model(pairs(emotion), "x", centred, nullptr, &report);
    ASSERT_TRUE(m.ok()) << m.status().message();
    EXPECT_TRUE(report.flipped_by_construction);
    EXPECT_EQ(report.flipped_components, m->components());
    EXPECT_LT((m->neutral.amplitude + m->expressive.amplitude).cwiseAbs().maxCoeff(), 1e-9);
  }
  // The default (paper eq. 3: s = W b) does not make the amplitudes cancel by construction.
  for (const char* emotion : {"03", "04"}) {
    TrainingReport report;
    StatusOr<ExpressionModel> m = train_expression_model(pairs(emotion), "x", TrainingOptions(), nullptr, &report);
    ASSERT_TRUE(m.ok()) << m.status().message();
    EXPECT_FALSE(report.flipped_by_construction);
    EXPECT_GT((m->neutral.amplitude + m->expressive.amplitude).cwiseAbs().maxCoeff(), 1e-3);
  }
}

TEST_F(Ravdess, LeaveOneOutHappy) {
  const Evaluation e = evaluate("03", "happy", {});
  ASSERT_EQ(e.folds.size(), 4 * all_transform_modes().size());
  const ModeSummary& level = summary(e, TransformMode::kLevel);
  const ModeSummary& paper = summary(e, TransformMode::kPaper);
  // The paper's eq. 8 barely moves the distributions; level moves them toward the unseen
  // expressive take and keeps the mouth opening's time course.
  EXPECT_GT(paper.w1_ratio, 0.9);
  EXPECT_LT(level.w1_ratio, 0.75);
  EXPECT_GT(level.in_range, level.in_range_neutral + 0.04);
  EXPECT_GT(level.mouth_r, 0.8);
  EXPECT_GT(level.mouth_r, paper.mouth_r + 0.3);
}

TEST_F(Ravdess, LeaveOneOutSad) {
  const Evaluation e = evaluate("04", "sad", {});
  const ModeSummary& level = summary(e, TransformMode::kLevel);
  const ModeSummary& paper = summary(e, TransformMode::kPaper);
  EXPECT_GT(paper.w1_ratio, 0.9);
  EXPECT_LT(level.w1_ratio, 0.75);
  EXPECT_GT(level.in_range, level.in_range_neutral + 0.04);
  EXPECT_GT(level.mouth_r, 0.9);
  EXPECT_GT(level.mouth_r, paper.mouth_r + 0.3);
}

}  // namespace
}  // namespace exvis::expression
