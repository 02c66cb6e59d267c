// The viewer page and the page helpers: what the page carries must play back the input frames.
#include "web/viewer.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include <gtest/gtest.h>

#include "base/file_util.h"
#include "models/expression/expression_model.h"
#include "models/synthetic/corpus.h"
#include "tests/support/page_data.h"
#include "tests/support/test_data.h"
#include "web/assets.h"
#include "web/page.h"

namespace exvis::web {
namespace {

using nlohmann::json;

std::vector<unsigned char> unbase64(const std::string& text) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<unsigned char> out;
  uint32_t bits = 0;
  int count = 0;
  for (char c : text) {
    const int v = value(c);
    if (v < 0) continue;
    bits = (bits << 6) | static_cast<uint32_t>(v);
    count += 6;
    if (count >= 8) {
      count -= 8;
      out.push_back(static_cast<unsigned char>((bits >> count) & 0xff));
    }
  }
  return out;
}

std::vector<float> floats(const std::string& b64) {
  const std::vector<unsigned char> bytes = unbase64(b64);
  std::vector<float> out(bytes.size() / sizeof(float));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(float));
  return out;
}

using testing::page_data;

const synthetic::Corpus& corpus() {
  static const synthetic::Corpus* c = [] {
    synthetic::CorpusOptions o;
    o.sentences = 4;
    o.expressions = {"happy"};
    o.vertices = 800;
    StatusOr<synthetic::Corpus> made = synthetic::make_corpus(o);
    EXPECT_TRUE(made.ok()) << made.status().message();
    return new synthetic::Corpus(*std::move(made));
  }();
  return *c;
}

TEST(ViewerPage, CarriesFramesThatPlayBackTheInputAndTheFigures) {
  const synthetic::Corpus& c = corpus();
  std::vector<expression::TrainingPair> pairs;
  for (int i = 0; i < 4; ++i) {
    pairs.push_back({&c.takes[2 * i].sequence.frames, &c.takes[2 * i + 1].sequence.frames, "p"});
  }
  StatusOr<expression::ExpressionModel> model =
      expression::train_expression_model(pairs, "happy", expression::TrainingOptions());
  ASSERT_TRUE(model.ok()) << model.status().message();
  const Frames& neutral = c.takes[0].sequence.frames;
  const Frames& happy = c.takes[1].sequence.frames;  // another length: held at its last frame

  ViewerInput in;
  in.title = "s01 <happy> & \"quoted\"";
  in.frame_rate = 30;
  in.topology = &c.face.topology;
  in.tracks = {{"neutral", &neutral, "neutral"}, {"happy </script>", &happy, "expressive"}};
  in.model = &*model;
  testing::TempDir dir;
  const auto file = dir.path() / "view.html";
  ASSERT_TRUE(write_viewer_page(file, in).ok());
  StatusOr<std::string> html = read_file(file);
  ASSERT_TRUE(html.ok());
  // The title is escaped, and no label can end a script early.
  EXPECT_NE(html->find("<title>s01 &lt;happy&gt; &amp; &quot;quoted&quot;</title>"), std::string::npos);
  EXPECT_EQ(html->find("happy </script>"), std::string::npos);
  EXPECT_NE(html->find("window.exvisThree"), std::string::npos);  // three.js inlined
  EXPECT_NE(html->find("<input id=\"frame\" type=\"range\""), std::string::npos);

  const json data = page_data(*html);
  const json& mesh = data["mesh"];
  const int points = mesh["points"];
  ASSERT_EQ(points * 3, neutral.cols());
  const int k = mesh["components"];
  ASSERT_GT(k, 0);
  const std::vector<float> mean = floats(mesh["mean"]);
  const std::vector<float> basis = floats(mesh["basis"]);
  ASSERT_EQ(mean.size(), static_cast<size_t>(neutral.cols()));
  ASSERT_EQ(basis.size(), static_cast<size_t>(k * neutral.cols()));
  const double max_error = mesh["max_error"];
  // mm, on a face ~150 mm across; what is dropped is the 0.05 mm per-coordinate noise (max ~3 sd).
  EXPECT_LT(max_error, 0.25);
  // Reconstruct every frame of both tracks as the page's script does.
  const Frames* inputs[] = {&neutral, &happy};
  for (int t = 0; t < 2; ++t) {
    const json& track = mesh["tracks"][t];
    EXPECT_EQ(track["frames"].get<int>(), inputs[t]->rows());
    const std::vector<float> b = floats(track["coefficients"]);
    ASSERT_EQ(b.size(), static_cast<size_t>(k * inputs[t]->rows()));
    double worst = 0.0;
    for (Eigen::Index f = 0; f < inputs[t]->rows(); ++f) {
      for (Eigen::Index i = 0; i < inputs[t]->cols(); ++i) {
        double x = mean[i];
        for (int j = 0; j < k; ++j) x += b[f * k + j] * basis[j * inputs[t]->cols() + i];
        worst = std::max(worst, std::abs(x - (*inputs[t])(f, i)));
      }
    }
    EXPECT_LE(worst, max_error + 1e-4) << "track " << t;
  }
  EXPECT_EQ(unbase64(mesh["triangles"]).size(), c.face.topology.triangles.size() * 4);

  // Figures: the model's signatures, and the ICs of each track with a role.
  const json& fig = data["figures"];
  ASSERT_EQ(fig["components"].get<int>(), model->components());
  for (int j = 0; j < model->components(); ++j) {
    EXPECT_DOUBLE_EQ(fig["energy"]["expressive"][j].get<double>(), model->expressive.energy[j]);
    EXPECT_DOUBLE_EQ(fig["amplitude"]["neutral"][j].get<double>(), model->neutral.amplitude[j]);
  }
  ASSERT_EQ(fig["trajectories"].size(), 2u);
  const Eigen::MatrixXd s = model->sources(model->shape.project(happy));
  EXPECT_NEAR(fig["trajectories"][1]["sources"][0][5].get<double>(), s(5, 0), 1e-9);
}

TEST(ViewerPage, BadInputIsNamedAndWritesNothing) {
  const Frames& neutral = corpus().takes[0].sequence.frames;
  testing::TempDir dir;
  const auto file = dir.path() / "view.html";
  auto error = [&](const ViewerInput& in) {
    const Status s = write_viewer_page(file, in);
    EXPECT_FALSE(std::filesystem::exists(file));
    return s.ok() ? std::string("ok") : s.message();
  };
  ViewerInput in;
  EXPECT_NE(error(in).find("expected 1-4 tracks, got 0"), std::string::npos);
  Frames narrow = neutral.leftCols(30);
  in.tracks = {{"neutral", &neutral, ""}, {"other", &narrow, ""}};
  EXPECT_NE(error(in).find("track 'other' has 30 values a frame"), std::string::npos);
  Frames bad = neutral;
  bad(3, 7) = std::nanf("");
  in.tracks = {{"broken", &bad, ""}};
  EXPECT_NE(error(in).find("track 'broken' has NaN"), std::string::npos);
  in.tracks = {{"neutral", &neutral, "sideways"}};
  EXPECT_NE(error(in).find("role 'sideways'"), std::string::npos);
  in.tracks = {{"neutral", &neutral, ""}};
  in.max_frames = 10;
  EXPECT_NE(error(in).find("the page plays at most 10"), std::string::npos);
  EXPECT_NE(error(in).find(file.string()), std::string::npos);  // the file is named
}

// Takes that span few dimensions (synthesized speech, a still face) keep only the components
// that have variance, and play back exactly.
TEST(ViewerPage, LowRankAndStillTakesPlayBack) {
  const Frames& neutral = corpus().takes[0].sequence.frames;
  Frames low(neutral.rows(), neutral.cols());
  for (Eigen::Index t = 0; t < low.rows(); ++t) {
    const float a = std::sin(0.2f * static_cast<float>(t)), b = std::cos(0.05f * static_cast<float>(t));
    low.row(t) = neutral.row(0) + a * (neutral.row(5) - neutral.row(0)) + b * (neutral.row(9) - neutral.row(0));
  }
  Frames still = neutral.topRows(1).replicate(20, 1);
  testing::TempDir dir;
  for (const Frames* frames : {&low, &still}) {
    ViewerInput in;
    in.tracks = {{"take", frames, ""}};
    const Status s = write_viewer_page(dir.path() / "v.html", in);
    ASSERT_TRUE(s.ok()) << (frames == &low ? "low rank: " : "still: ") << s.message();
    StatusOr<std::string> html = read_file(dir.path() / "v.html");
    ASSERT_TRUE(html.ok());
    const json mesh = page_data(*html)["mesh"];
    EXPECT_LE(mesh["components"].get<int>(), frames == &low ? 2 : 1);
    EXPECT_LT(mesh["max_error"].get<double>(), 1e-3);
  }
}

TEST(PageHelpers, EscapeAndScriptSafety) {
  EXPECT_EQ(escape_html("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
  EXPECT_EQ(script_safe("x = '</script>'; y = 1 < 2;"), "x = '<\\/script>'; y = 1 < 2;");
  StatusOr<std::string> unknown = library_html("d3");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("expected one of: chart, three"), std::string::npos);
  Page page;
  page.title = "t";
  page.libraries = {"chart"};
  page.data_json = R"({"label": "</script><b>"})";
  page.script = "console.log(window.EXVIS_DATA.label);";
  StatusOr<std::string> html = render_page(page);
  ASSERT_TRUE(html.ok()) << html.status().message();
  EXPECT_NE(html->find("Chart"), std::string::npos);
  EXPECT_EQ(html->find("</script><b>"), std::string::npos);
  EXPECT_EQ(json::parse(page_data(*html).dump())["label"], "</script><b>");
}

}  // namespace
}  // namespace exvis::web
