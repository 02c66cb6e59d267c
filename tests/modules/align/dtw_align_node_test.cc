// Tests of align.dtw: a time-stretched copy warps back onto the original exactly, features
// frames vs centred, the path's contract, real takes, and mismatched inputs.
#include <gtest/gtest.h>

#include <cmath>

#include "base/npy.h"
#include "base/sequence.h"
#include "formats/npy_sequence.h"
#include "models/dtw/dtw.h"
#include "modules/align/warping_path.h"
#include "tests/modules/support/graphs.h"
#include "tests/support/test_data.h"

namespace exvis::align {
namespace {

namespace fs = std::filesystem;

// T frames of n points on distinct smooth trajectories: no two frames alike.
Frames trajectory(int frames, int points) {
  Frames x(frames, 3 * points);
  for (int t = 0; t < frames; ++t) {
    for (int v = 0; v < 3 * points; ++v) {
      x(t, v) = static_cast<float>(std::sin(0.21 * t * (1 + v % 3) + v) + 0.05 * t);
    }
  }
  return x;
}

// Every third frame said twice: the query is the reference, slower.
Frames stretched(const Frames& x, std::vector<int>& source_of_row) {
  std::vector<int> rows;
  for (int t = 0; t < x.rows(); ++t) {
    rows.push_back(t);
    if (t % 3 == 0) rows.push_back(t);
  }
  source_of_row = rows;
  Frames y(static_cast<Eigen::Index>(rows.size()), x.cols());
  for (size_t r = 0; r < rows.size(); ++r) y.row(static_cast<Eigen::Index>(r)) = x.row(rows[r]);
  return y;
}

std::string graph(const std::string& params) {
  return "nodes:\n"
         "  - {id: ref, type: source.npy, params: {path: ref.npy, frame_rate: 30}}\n"
         "  - {id: query, type: source.npy, params: {path: query.npy, frame_rate: 25}}\n"
         "  - id: align\n"
         "    type: align.dtw\n"
         "    inputs: {reference: ref.sequence, query: query.sequence}\n"
         "    params: {" + params + "}\n";
}

TEST(DtwAlignNode, Contract) {
  pipeline::Registry registry = testing::linked_registry();
  const pipeline::NodeInfo* info = registry.find("align.dtw");
  ASSERT_NE(info, nullptr);
  const pipeline::Contract& c = info->contract;
  ASSERT_EQ(c.inputs().size(), 2u);
  EXPECT_EQ(c.inputs()[0].name, "reference");
  EXPECT_EQ(c.inputs()[1].name, "query");
  EXPECT_EQ(c.inputs()[1].type.name, "sequence");
  ASSERT_EQ(c.outputs().size(), 2u);
  EXPECT_EQ(c.outputs()[0].name, "sequence");
  EXPECT_EQ(c.outputs()[0].type.name, "sequence");
  EXPECT_EQ(c.outputs()[1].name, "path");
  EXPECT_EQ(c.outputs()[1].type.name, "warping_path");
  EXPECT_EQ(c.params()[static_cast<size_t>(c.find_param("band"))].summary(),
            "double in [0, 1], default 0");
  EXPECT_EQ(c.params()[static_cast<size_t>(c.find_param("features"))].summary(),
            "one of frames|centred, default centred");
}

TEST(DtwAlignNode, StretchedCopyWarpsBackExactly) {
  testing::TempDir dir;
  const Frames x = trajectory(20, 4);
  std::vector<int> source_of_row;
  const Frames y = stretched(x, source_of_row);
  ASSERT_EQ(y.rows(), 27);
  ASSERT_TRUE(npy::write_matrix(dir / "ref.npy", x).ok());
  ASSERT_TRUE(npy::write_matrix(dir / "query.npy", y).ok());
  pipeline::Registry registry = testing::linked_registry();

  for (const char* band : {"0", "0.2"}) {
    StatusOr<pipeline::Outputs> outputs = testing::run_yaml(
        dir / "graph.yaml", graph(std::string("band: ") + band + ", features: frames"), registry);
    ASSERT_TRUE(outputs.ok()) << outputs.status().message();
    const auto aligned = outputs->get<Sequence>("align.sequence");
    const auto path = outputs->get<WarpingPath>("align.path");
    ASSERT_NE(aligned, nullptr);
    ASSERT_NE(path, nullptr);
    EXPECT_EQ(aligned->num_frames(), 20);
    EXPECT_EQ(aligned->frame_rate, 30.0);  // the reference's time line
    EXPECT_LT((aligned->frames - x).cwiseAbs().maxCoeff(), 1e-6) << "band " << band;
    EXPECT_EQ(path->reference_frames, 20);
    EXPECT_EQ(path->query_frames, 27);
    EXPECT_NEAR(path->cost, 0.0, 1e-9);
    EXPECT_TRUE(dtw::check_path(path->pairs, 20, 27).ok());
    // Every query row is matched to the reference frame it copies.
    ASSERT_EQ(path->pairs.size(), 27u);
    for (const auto& [i, j] : path->pairs) EXPECT_EQ(source_of_row[static_cast<size_t>(j)], i);
  }
}

TEST(DtwAlignNode, CentredFeaturesIgnoreAStaticOffset) {
  testing::TempDir dir;
  const Frames x = trajectory(20, 4);
  std::vector<int> source_of_row;
  const Frames y = stretched(x, source_of_row).array() + 5.0f;  // e.g. a head 5 mm away
  ASSERT_TRUE(npy::write_matrix(dir / "ref.npy", x).ok());
  ASSERT_TRUE(npy::write_matrix(dir / "query.npy", y).ok());
  pipeline::Registry registry = testing::linked_registry();

  StatusOr<pipeline::Outputs> centred = testing::run_yaml(dir / "graph.yaml", graph(""), registry);
  ASSERT_TRUE(centred.ok()) << centred.status().message();
  const auto path = centred->get<WarpingPath>("align.path");
  const auto aligned = centred->get<Sequence>("align.sequence");
  // The query's own values, re-timed: the offset stays, the stretch is gone.
  EXPECT_LT((aligned->frames.array() - 5.0f - x.array()).abs().maxCoeff(), 1e-5);
  for (const auto& [i, j] : path->pairs) EXPECT_EQ(source_of_row[static_cast<size_t>(j)], i);
  // Centring removes each take's own mean frame; the stretched take repeats some frames, so the
  // two means differ a little and the centred cost is small but not zero.
  StatusOr<pipeline::Outputs> frames =
      testing::run_yaml(dir / "graph.yaml", graph("features: frames"), registry);
  ASSERT_TRUE(frames.ok());
  // On raw frames the true path costs 27 matched pairs x 12 values x 5^2; DTW may find a
  // cheaper one that the offset favours, never a dearer one.
  const double raw_cost = frames->get<WarpingPath>("align.path")->cost;
  EXPECT_LE(raw_cost, 27 * 12 * 25.0 + 1e-6);
  EXPECT_GT(raw_cost, 0.5 * 27 * 12 * 25.0);
  EXPECT_LT(path->cost, 0.01 * frames->get<WarpingPath>("align.path")->cost);
}

TEST(DtwAlignNode, RealTakesAlignOntoTheNeutralTimeLine) {
  const auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << testing::missing_data_message();
  const fs::path takes = *data / "ravdess" / "actor01";
  testing::TempDir dir;
  pipeline::Registry registry = testing::linked_registry();
  const std::string yaml =
      "nodes:\n"
      "  - {id: neutral, type: source.openface_csv, params: {path: " +
      (takes / "01-01-01-01-01-01-01.csv").string() + ", align: true}}\n"
      "  - {id: happy, type: source.openface_csv, params: {path: " +
      (takes / "01-01-03-02-01-01-01.csv").string() + ", align: true}}\n"
      "  - id: align\n"
      "    type: align.dtw\n"
      "    inputs: {reference: neutral.sequence, query: happy.sequence}\n"
      "    params: {band: 0.2}\n";
  StatusOr<pipeline::Outputs> outputs = testing::run_yaml(dir / "graph.yaml", yaml, registry);
  ASSERT_TRUE(outputs.ok()) << outputs.status().message();
  const auto neutral = outputs->get<Sequence>("neutral.sequence");
  const auto happy = outputs->get<Sequence>("happy.sequence");
  const auto aligned = outputs->get<Sequence>("align.sequence");
  const auto path = outputs->get<WarpingPath>("align.path");
  ASSERT_EQ(aligned->num_frames(), neutral->num_frames());
  ASSERT_EQ(path->query_frames, happy->num_frames());
  ASSERT_TRUE(dtw::check_path(path->pairs, neutral->num_frames(), happy->num_frames()).ok());

  // The cost is the sum of squared distances of the centred frames along the path, and no
  // more than that of the diagonal staircase (another valid path).
  const Eigen::MatrixXd a =
      neutral->frames.cast<double>().rowwise() - neutral->frames.cast<double>().colwise().mean();
  const Eigen::MatrixXd b =
      happy->frames.cast<double>().rowwise() - happy->frames.cast<double>().colwise().mean();
  double along = 0.0;
  for (const auto& [i, j] : path->pairs) along += (a.row(i) - b.row(j)).squaredNorm();
  EXPECT_NEAR(path->cost, along, 1e-6 * along);
  // The staircase: row i covers columns s_i .. max(s_i, s_{i+1} - 1), s_i = floor(i (m-1) / (n-1)).
  const long n = neutral->num_frames(), m = happy->num_frames();
  dtw::Path diagonal;
  for (long i = 0; i < n; ++i) {
    const long first = i * (m - 1) / (n - 1);
    const long last = i + 1 < n ? std::max(first, (i + 1) * (m - 1) / (n - 1) - 1) : m - 1;
    for (long j = first; j <= last; ++j) diagonal.emplace_back(static_cast<int>(i), static_cast<int>(j));
  }
  ASSERT_TRUE(dtw::check_path(diagonal, static_cast<int>(n), static_cast<int>(m)).ok());
  double staircase = 0.0;
  for (const auto& [i, j] : diagonal) staircase += (a.row(i) - b.row(j)).squaredNorm();
  EXPECT_LE(path->cost, staircase);
}

TEST(DtwAlignNode, MismatchedTakesAreErrors) {
  testing::TempDir dir;
  ASSERT_TRUE(npy::write_matrix(dir / "ref.npy", trajectory(10, 4)).ok());
  ASSERT_TRUE(npy::write_matrix(dir / "query.npy", trajectory(10, 5)).ok());
  pipeline::Registry registry = testing::linked_registry();
  EXPECT_EQ(testing::run_error(dir / "graph.yaml", graph(""), registry),
            (dir / "graph.yaml").string() + ":4:5: node 'align' (align.dtw): reference '" +
                (dir / "ref.npy").string() + "' has 4 points a frame, query '" +
                (dir / "query.npy").string() + "' has 5");
  StatusOr<pipeline::Graph> graph_status =
      testing::load_yaml(dir / "graph.yaml", graph("band: 1.5, features: pca"), registry);
  ASSERT_FALSE(graph_status.ok());
  EXPECT_NE(graph_status.status().message().find(
                "nodes[2].params.band: expected a number in [0, 1], got 1.5"),
            std::string::npos)
      << graph_status.status().message();
}

}  // namespace
}  // namespace exvis::align
