// DTW against the dtaidistance oracle, a known time warp, a full-matrix reference, and bad input.
#include "models/dtw/dtw.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "base/npy.h"
#include "tests/support/test_data.h"

namespace exvis::dtw {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The Sakoe-Chiba rule of dtw.h written out cell by cell: within band * max(n, m) columns of
// the diagonal line, or on the diagonal staircase.
bool in_window(int i, int j, int n, int m, double band) {
  if (band == 0.0) return true;
  const double half_width = band * std::max(n, m);
  const double centre = n == 1 ? 0.0 : static_cast<double>(i) * (m - 1) / (n - 1);
  if (j >= centre - half_width && j <= centre + half_width) return true;
  if (n == 1) return true;
  const long stair_first = long{i} * (m - 1) / (n - 1);
  const long next_first = long{i + 1} * (m - 1) / (n - 1);
  const long stair_last = i == n - 1 ? m - 1 : std::max(stair_first, next_first - 1);
  return j >= stair_first && j <= stair_last;
}

struct Reference {
  double cost = 0.0;
  Path path;
};

// Straightforward O(nm) DTW on the full matrix, ties to diagonal, then vertical, then horizontal.
Reference reference_dtw(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                        const DtwOptions& options) {
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(b.rows());
  std::vector<std::vector<double>> cost(n, std::vector<double>(m, kInf));
  std::vector<std::vector<int>> from(n, std::vector<int>(m, -1));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      if (!in_window(i, j, n, m, options.band)) continue;
      double c = 0.0;
      for (int k = 0; k < a.cols(); ++k) c += (a(i, k) - b(j, k)) * (a(i, k) - b(j, k));
      if (i == 0 && j == 0) {
        cost[i][j] = c;
        continue;
      }
      const double diagonal =
          i > 0 && j > 0 ? cost[i - 1][j - 1] + options.diagonal_weight * c : kInf;
      const double vertical = i > 0 ? cost[i - 1][j] + options.vertical_weight * c : kInf;
      const double horizontal = j > 0 ? cost[i][j - 1] + options.horizontal_weight * c : kInf;
      double best = diagonal;
      int step = 0;
      if (vertical < best) {
        best = vertical;
        step = 1;
      }
      if (horizontal < best) {
        best = horizontal;
        step = 2;
      }
      cost[i][j] = best;
      from[i][j] = step;
    }
  }
  Reference ref;
  ref.cost = cost[n - 1][m - 1];
  int i = n - 1;
  int j = m - 1;
  ref.path.emplace_back(i, j);
  while (i > 0 || j > 0) {
    const int step = from[i][j];
    if (step == 0) {
      --i;
      --j;
    } else if (step == 1) {
      --i;
    } else {
      --j;
    }
    ref.path.emplace_back(i, j);
  }
  std::reverse(ref.path.begin(), ref.path.end());
  return ref;
}

// The weighted cost of a path, recomputed from its cells and steps.
double path_cost(const Path& path, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                 const DtwOptions& options) {
  double total = 0.0;
  for (size_t l = 0; l < path.size(); ++l) {
    const auto [i, j] = path[l];
    const double c = (a.row(i) - b.row(j)).squaredNorm();
    if (l == 0) {
      total += c;
      continue;
    }
    const int di = i - path[l - 1].first;
    const int dj = j - path[l - 1].second;
    total += c * (di == 1 && dj == 1 ? options.diagonal_weight
                  : di == 1          ? options.vertical_weight
                                     : options.horizontal_weight);
  }
  return total;
}

Eigen::MatrixXd random_walk(int n, int d, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd x(n, d);
  for (int k = 0; k < d; ++k) {
    double value = 0.0;
    for (int i = 0; i < n; ++i) x(i, k) = value += normal(rng);
  }
  return x;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Dtw, MatchesDtaidistanceOracleOnRandomWalks) {
  const auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << testing::missing_data_message();
  const std::filesystem::path dir = *data / "oracles";
  StatusOr<Eigen::MatrixXd> a = npy::read_matrix(dir / "dtw_walk_a.npy");
  StatusOr<Eigen::MatrixXd> b = npy::read_matrix(dir / "dtw_walk_b.npy");
  StatusOr<Eigen::MatrixXd> oracle_path = npy::read_matrix(dir / "dtw_walk_path.npy");
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_TRUE(b.ok()) << b.status().message();
  ASSERT_TRUE(oracle_path.ok()) << oracle_path.status().message();
  ASSERT_EQ(a->rows(), 300);
  ASSERT_EQ(b->rows(), 340);
  ASSERT_EQ(oracle_path->rows(), 414);

  const std::string json = read_text(dir / "dtw_oracle.json");
  const size_t key = json.find("\"distance\":");
  ASSERT_NE(key, std::string::npos) << json;
  const double distance = std::stod(json.substr(key + 11));
  EXPECT_NEAR(distance, 647.6252716928407, 1e-9);  // the oracle file is the one described

  StatusOr<DtwResult> result = dtw(*a, *b);
  ASSERT_TRUE(result.ok()) << result.status().message();
  EXPECT_NEAR(std::sqrt(result->cost), distance, 1e-12 * distance);

  // dtaidistance lists the path from the end back to (0, 0).
  Path expected;
  for (Eigen::Index l = oracle_path->rows() - 1; l >= 0; --l) {
    expected.emplace_back(static_cast<int>((*oracle_path)(l, 0)),
                          static_cast<int>((*oracle_path)(l, 1)));
  }
  ASSERT_EQ(expected.front(), std::make_pair(0, 0));
  EXPECT_EQ(result->path, expected);
}

// f(s) for a continuous time s, 3 channels with no repeats over the range used.
Eigen::RowVector3d smooth_signal(double s) {
  return Eigen::RowVector3d(std::sin(0.21 * s) + 0.3 * std::sin(0.05 * s), std::cos(0.13 * s + 0.4),
                            0.5 * std::sin(0.33 * s + 1.0));
}

TEST(Dtw, RecoversAKnownPiecewiseLinearTimeWarp) {
  // a(i) = f(i), i = 0..n-1; b(t) = f(phi(t)), t = 0..m-1, phi piecewise linear through the
  // knots below: slow, fast, slow. The path must follow i ~ phi(j).
  const int n = 150;
  const int m = 190;
  const std::vector<std::pair<double, double>> knots = {
      {0.0, 0.0}, {60.0, 30.0}, {110.0, 110.0}, {189.0, 149.0}};  // (t, phi(t))
  auto phi = [&](double t) {
    for (size_t k = 1; k < knots.size(); ++k) {
      if (t <= knots[k].first) {
        const double u = (t - knots[k - 1].first) / (knots[k].first - knots[k - 1].first);
        return knots[k - 1].second + u * (knots[k].second - knots[k - 1].second);
      }
    }
    return knots.back().second;
  };
  Eigen::MatrixXd a(n, 3);
  Eigen::MatrixXd b(m, 3);
  for (int i = 0; i < n; ++i) a.row(i) = smooth_signal(i);
  for (int t = 0; t < m; ++t) b.row(t) = smooth_signal(phi(t));

  for (double band : {0.0, 0.2}) {
    StatusOr<DtwResult> result = dtw(a, b, {.band = band});
    ASSERT_TRUE(result.ok()) << result.status().message();
    ASSERT_TRUE(check_path(result->path, n, m).ok());
    double worst = 0.0;
    for (const auto& [i, j] : result->path) worst = std::max(worst, std::abs(i - phi(j)));
    EXPECT_LE(worst, 1.5) << "band " << band;
  }
}

TEST(Dtw, EqualsFullMatrixReferenceOnRandomSequences) {
  std::mt19937 rng(20240611);
  const std::vector<DtwOptions> weightings = {
      {},
      {.diagonal_weight = 2.0},
      {.diagonal_weight = 1.0, .vertical_weight = 0.5, .horizontal_weight = 3.0}};
  const std::vector<std::pair<int, int>> sizes = {{1, 1},   {1, 7},   {9, 1},  {2, 2},  {13, 40},
                                                  {40, 13}, {37, 37}, {3, 61}, {61, 4}, {50, 57}};
  int cases = 0;
  for (const auto& [n, m] : sizes) {
    for (int d : {1, 3}) {
      const Eigen::MatrixXd a = random_walk(n, d, rng);
      const Eigen::MatrixXd b = random_walk(m, d, rng);
      for (double band : {0.0, 0.01, 0.1, 0.3, 1.0}) {
        for (DtwOptions options : weightings) {
          options.band = band;
          const Reference ref = reference_dtw(a, b, options);
          StatusOr<DtwResult> result = dtw(a, b, options);
          ASSERT_TRUE(result.ok()) << result.status().message();
          SCOPED_TRACE(std::to_string(n) + " x " + std::to_string(m) + " d " + std::to_string(d) +
                       " band " + std::to_string(band));
          EXPECT_NEAR(result->cost, ref.cost, 1e-12 * ref.cost);
          EXPECT_EQ(result->path, ref.path);
          EXPECT_NEAR(path_cost(result->path, a, b, options), result->cost, 1e-9 * ref.cost);
          for (const auto& [i, j] : result->path) {
            ASSERT_TRUE(in_window(i, j, n, m, band)) << i << ", " << j;
          }
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 10 * 2 * 5 * 3);
}

TEST(Dtw, BreaksTiesTowardsDiagonalThenVertical) {
  // Small integers make many equal sums, all exact in double: the reference's documented rule
  // must be reproduced cell for cell.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> level(0, 2);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 5 + trial % 11;
    const int m = 4 + (trial * 7) % 13;
    Eigen::MatrixXd a(n, 2);
    Eigen::MatrixXd b(m, 2);
    for (Eigen::Index k = 0; k < a.size(); ++k) a.data()[k] = level(rng);
    for (Eigen::Index k = 0; k < b.size(); ++k) b.data()[k] = level(rng);
    const DtwOptions options{.band = trial % 2 == 0 ? 0.0 : 0.2};
    const Reference ref = reference_dtw(a, b, options);
    StatusOr<DtwResult> result = dtw(a, b, options);
    ASSERT_TRUE(result.ok()) << result.status().message();
    EXPECT_EQ(result->cost, ref.cost) << "trial " << trial;
    EXPECT_EQ(result->path, ref.path) << "trial " << trial;
  }
  // Two constant sequences: every path costs 0. The backtrack from (3, 1) takes the diagonal
  // step at once, so the extra frames of a are matched at the start, by vertical steps.
  StatusOr<DtwResult> flat = dtw(Eigen::MatrixXd::Zero(4, 1), Eigen::MatrixXd::Zero(2, 1));
  ASSERT_TRUE(flat.ok());
  EXPECT_EQ(flat->path, (Path{{0, 0}, {1, 0}, {2, 0}, {3, 1}}));
}

TEST(Dtw, SmallCasesByHand) {
  Eigen::MatrixXd a(1, 2);
  a << 1.0, 2.0;
  Eigen::MatrixXd b(3, 2);
  b << 1.0, 2.0, 2.0, 2.0, 1.0, 5.0;
  StatusOr<DtwResult> r = dtw(a, b);
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r->cost, 0.0 + 1.0 + 9.0);
  EXPECT_EQ(r->path, (Path{{0, 0}, {0, 1}, {0, 2}}));

  StatusOr<DtwResult> weighted = dtw(a, b, {.horizontal_weight = 2.0});
  ASSERT_TRUE(weighted.ok());
  EXPECT_DOUBLE_EQ(weighted->cost, 0.0 + 2.0 * (1.0 + 9.0));

  // Identical sequences align on the diagonal at zero cost.
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(6, 3);
  StatusOr<DtwResult> same = dtw(x, x, {.band = 0.1});
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same->cost, 0.0);
  ASSERT_EQ(same->path.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(same->path[i], std::make_pair(i, i));
}

TEST(Dtw, AcceptsViewsWithOuterStride) {
  std::mt19937 rng(3);
  const Eigen::MatrixXd big = random_walk(30, 6, rng);
  const Eigen::MatrixXd a = big.topRows(20).leftCols(4);
  const Eigen::MatrixXd b = big.bottomRows(25).leftCols(4);
  StatusOr<DtwResult> copied = dtw(a, b);
  StatusOr<DtwResult> viewed = dtw(big.topRows(20).leftCols(4), big.bottomRows(25).leftCols(4));
  ASSERT_TRUE(copied.ok());
  ASSERT_TRUE(viewed.ok());
  EXPECT_EQ(copied->cost, viewed->cost);
  EXPECT_EQ(copied->path, viewed->path);
}

TEST(SakoeChibaWindow, MatchesTheCellRuleAndAlwaysLetsAPathThrough) {
  for (const auto& [n, m] : std::vector<std::pair<int, int>>{
           {1, 1}, {1, 9}, {9, 1}, {10, 100}, {100, 10}, {57, 61}, {3, 50}, {50, 3}}) {
    for (double band : {0.0, 0.001, 0.02, 0.1, 0.5, 1.0}) {
      StatusOr<Window> window = sakoe_chiba_window(n, m, band);
      ASSERT_TRUE(window.ok()) << window.status().message();
      EXPECT_TRUE(check_window(*window, n, m).ok())
          << n << " x " << m << " band " << band << ": " << check_window(*window, n, m).message();
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < m; ++j) {
          const bool inside = j >= window->first[i] && j <= window->last[i];
          ASSERT_EQ(inside, in_window(i, j, n, m, band))
              << n << " x " << m << " band " << band << " cell " << i << ", " << j;
        }
      }
    }
  }
  // A band of 0.1 on 100 x 100 keeps 10 columns either side of the diagonal.
  StatusOr<Window> w = sakoe_chiba_window(100, 100, 0.1);
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(w->first[50], 40);
  EXPECT_EQ(w->last[50], 60);
  EXPECT_EQ(w->first[3], 0);
  EXPECT_EQ(w->last[95], 99);
}

TEST(Dtw, ExplicitWindowConstrainsThePath) {
  std::mt19937 rng(11);
  const Eigen::MatrixXd a = random_walk(6, 2, rng);
  const Eigen::MatrixXd b = random_walk(6, 2, rng);
  // Only the diagonal: the path is forced onto it.
  Window diagonal{{0, 1, 2, 3, 4, 5}, {0, 1, 2, 3, 4, 5}};
  StatusOr<DtwResult> r = dtw(a, b, diagonal);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->path, (Path{{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}}));
  double expected = 0.0;
  for (int i = 0; i < 6; ++i) expected += (a.row(i) - b.row(i)).squaredNorm();
  EXPECT_NEAR(r->cost, expected, 1e-12 * expected);

  StatusOr<DtwResult> both = dtw(a, b, diagonal, {.band = 0.1});
  ASSERT_FALSE(both.ok());
  EXPECT_EQ(
      both.status().message(),
      "dtw: band 0.1 given together with a window; the window replaces the band, set it to 0");
}

TEST(Dtw, RejectsBadWindows) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Ones(3, 1);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Ones(4, 1);
  auto message = [&](Window w) { return dtw(a, b, w).status().message(); };
  EXPECT_EQ(message({{0, 0}, {3, 3}}),
            "dtw: window has 2 first and 2 last entries, 3 (one per frame of 'a') expected");
  EXPECT_EQ(message({{1, 1, 2}, {1, 2, 3}}),
            "dtw: window row 0 starts at column 1, 0 expected (a path starts at (0, 0))");
  EXPECT_EQ(message({{0, 1, 2}, {1, 2, 2}}),
            "dtw: window row 2 ends at column 2, 3 expected (a path ends at (n-1, m-1))");
  EXPECT_EQ(message({{0, 3, 2}, {1, 2, 3}}),
            "dtw: window row 1 holds columns 3..2, a non-empty range inside 0..3 expected");
  EXPECT_EQ(message({{0, 2, 1}, {1, 2, 3}}),
            "dtw: window row 2 (1..3) starts or ends before row 1 (2..2), non-decreasing bounds "
            "expected");
  EXPECT_EQ(message({{0, 0, 3}, {0, 1, 3}}),
            "dtw: window row 2 starts at column 3 but row 1 ends at 1, no path can pass; rows "
            "must overlap or touch");
}

TEST(Dtw, RejectsBadInputWithClearMessages) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Ones(5, 3);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Ones(4, 3);

  StatusOr<DtwResult> empty = dtw(Eigen::MatrixXd(0, 3), b);
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.status().code(), ErrorCode::kInvalidInput);
  EXPECT_EQ(
      empty.status().message(),
      "dtw: sequence 'a' is empty (0 x 3), at least one frame of at least one value expected");
  EXPECT_EQ(
      dtw(a, Eigen::MatrixXd(4, 0)).status().message(),
      "dtw: sequence 'b' is empty (4 x 0), at least one frame of at least one value expected");

  EXPECT_EQ(dtw(a, Eigen::MatrixXd::Ones(4, 2)).status().message(),
            "dtw: sequences 'a' (5 x 3) and 'b' (4 x 2) have different frame dimensions, equal "
            "column counts expected");

  Eigen::MatrixXd bad = b;
  bad(2, 1) = std::nan("");
  bad(3, 0) = kInf;
  StatusOr<DtwResult> nan = dtw(a, bad);
  ASSERT_FALSE(nan.ok());
  EXPECT_EQ(nan.status().code(), ErrorCode::kNumerical);
  EXPECT_EQ(nan.status().message(),
            "dtw: sequence 'b' row 2 column 1 is nan, finite values expected");
  Eigen::MatrixXd bad_a = a;
  bad_a(4, 2) = -kInf;
  EXPECT_EQ(dtw(bad_a, b).status().message(),
            "dtw: sequence 'a' row 4 column 2 is -inf, finite values expected");

  EXPECT_EQ(dtw(a, b, {.band = -0.5}).status().message(),
            "dtw: band expected a fraction in [0, 1] (0 = no band), got -0.5");
  EXPECT_EQ(dtw(a, b, {.band = 1.5}).status().message(),
            "dtw: band expected a fraction in [0, 1] (0 = no band), got 1.5");
  EXPECT_EQ(dtw(a, b, {.band = std::nan("")}).status().message(),
            "dtw: band expected a fraction in [0, 1] (0 = no band), got nan");
  EXPECT_EQ(dtw(a, b, {.diagonal_weight = 0.0}).status().message(),
            "dtw: diagonal_weight expected positive and finite, got 0");
  EXPECT_EQ(dtw(a, b, {.vertical_weight = -2.0}).status().message(),
            "dtw: vertical_weight expected positive and finite, got -2");
  EXPECT_EQ(dtw(a, b, {.horizontal_weight = kInf}).status().message(),
            "dtw: horizontal_weight expected positive and finite, got inf");

  // Finite values whose squares overflow.
  StatusOr<DtwResult> overflow =
      dtw(Eigen::MatrixXd::Constant(2, 1, 1e200), Eigen::MatrixXd::Constant(2, 1, -1e200));
  ASSERT_FALSE(overflow.ok());
  EXPECT_EQ(overflow.status().message(),
            "dtw: the accumulated cost of the 2 x 2 alignment overflows a double; scale the "
            "sequences down");
}

TEST(CheckPath, NamesTheFirstBadEntry) {
  EXPECT_TRUE(check_path({{0, 0}, {1, 0}, {1, 1}, {2, 2}}, 3, 3).ok());
  EXPECT_EQ(check_path({}, 3, 3).message(), "dtw: path is empty, (0, 0) .. (n-1, m-1) expected");
  EXPECT_EQ(check_path({{0, 1}, {1, 2}}, 2, 3).message(),
            "dtw: path starts at (0, 1), (0, 0) expected");
  EXPECT_EQ(check_path({{0, 0}, {1, 1}, {1, 1}, {2, 2}}, 3, 3).message(),
            "dtw: path entry 2 (1, 1) does not follow (1, 1) by a step (1, 1), (1, 0) or (0, 1)");
  EXPECT_EQ(check_path({{0, 0}, {2, 1}}, 3, 2).message(),
            "dtw: path entry 1 (2, 1) does not follow (0, 0) by a step (1, 1), (1, 0) or (0, 1)");
  EXPECT_EQ(check_path({{0, 0}, {1, 1}}, 3, 2).message(),
            "dtw: path ends at (1, 1), (2, 1) expected");
}

TEST(WarpToReference, AveragesTheQueryFramesMatchedToEachReferenceFrame) {
  // Reference of 3 frames, query of 4: frame 0 <- query 0, 1; frame 1 <- query 2;
  // frame 2 <- query 2, 3.
  const Path path = {{0, 0}, {0, 1}, {1, 2}, {2, 2}, {2, 3}};
  ASSERT_TRUE(check_path(path, 3, 4).ok());
  Eigen::MatrixXd query(4, 2);
  query << 1, 2, 3, 4, 5, 6, 7, 8;
  Eigen::MatrixXd expected(3, 2);
  expected << 2, 3,  // (1 + 3) / 2, (2 + 4) / 2
      5, 6,          // query 2
      6, 7;          // (5 + 7) / 2, (6 + 8) / 2
  EXPECT_EQ(warp_to_reference(path, query, 3), expected);

  // Face frames: floats, row-major, T x 3n.
  Frames frames(4, 6);
  for (int t = 0; t < 4; ++t) {
    for (int c = 0; c < 6; ++c) frames(t, c) = static_cast<float>(10 * t + c);
  }
  const Frames warped = warp_to_reference(path, frames, 3);
  ASSERT_EQ(warped.rows(), 3);
  ASSERT_EQ(warped.cols(), 6);
  for (int c = 0; c < 6; ++c) {
    EXPECT_FLOAT_EQ(warped(0, c), 5.0f + c);   // (0 + 10) / 2
    EXPECT_FLOAT_EQ(warped(1, c), 20.0f + c);  // frame 2
    EXPECT_FLOAT_EQ(warped(2, c), 25.0f + c);  // (20 + 30) / 2
  }
  // A view of some rows of a bigger take is read in place.
  const Frames take = Frames::Random(10, 6);
  const Frames part = take.middleRows(3, 4);
  EXPECT_EQ(warp_to_reference(path, take.middleRows(3, 4), 3), warp_to_reference(path, part, 3));
}

TEST(WarpToReference, ResamplesADtwAlignmentOntoTheReferenceTimeLine) {
  // The query is the reference with every frame shown twice: warping it back gives the
  // reference exactly.
  std::mt19937 rng(5);
  const Eigen::MatrixXd reference = random_walk(25, 3, rng);
  Eigen::MatrixXd query(50, 3);
  for (int t = 0; t < 50; ++t) query.row(t) = reference.row(t / 2);
  StatusOr<DtwResult> r = dtw(reference, query);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->cost, 0.0);
  EXPECT_EQ(warp_to_reference(r->path, query, 25), reference);
}

TEST(ExpandAlongPath, GivesEqualLengthFrameMatchedPairs) {
  const Path path = {{0, 0}, {0, 1}, {1, 2}, {2, 2}};
  Eigen::MatrixXd a(3, 2);
  a << 1, 1, 2, 2, 3, 3;
  Eigen::MatrixXd b(3, 2);
  b << 10, 10, 20, 20, 30, 30;
  const AlignedPair pair = expand_along_path(path, a, b);
  Eigen::MatrixXd expected_a(4, 2);
  expected_a << 1, 1, 1, 1, 2, 2, 3, 3;
  Eigen::MatrixXd expected_b(4, 2);
  expected_b << 10, 10, 20, 20, 30, 30, 30, 30;
  EXPECT_EQ(pair.a, expected_a);
  EXPECT_EQ(pair.b, expected_b);

  const AlignedFrames frames =
      expand_along_path(path, Frames(a.cast<float>()), Frames(b.cast<float>()));
  EXPECT_EQ(frames.a, expected_a.cast<float>());
  EXPECT_EQ(frames.b, expected_b.cast<float>());
}

}  // namespace
}  // namespace exvis::dtw
