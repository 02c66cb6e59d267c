// FastICA against scikit-learn's oracles and known true sources, plus determinism, convergence
// reporting, the Amari index and the error messages.
#include "models/ica/fastica.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "base/npy.h"
#include "tests/support/test_data.h"

namespace exvis::ica {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using ::testing::HasSubstr;

// N x 4 samples of four independent, non-Gaussian, unit-variance sources (Laplace,
// uniform, square wave, a skewed exponential) mixed by a fixed, well-conditioned matrix and
// offset. `mixing_out` receives the true A (x = A s + offset).
MatrixXd mixed_samples(Index n, uint32_t seed, MatrixXd* mixing_out = nullptr) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::exponential_distribution<double> exponential(1.0);
  MatrixXd s(n, 4);
  for (Index t = 0; t < n; ++t) {
    const double e = exponential(rng);
    s(t, 0) = (uniform(rng) < 0 ? -1.0 : 1.0) * exponential(rng);
    s(t, 1) = uniform(rng);
    s(t, 2) = std::sin(0.05 * static_cast<double>(t)) > 0 ? 1.0 : -1.0;
    s(t, 3) = e;
  }
  s = s.rowwise() - s.colwise().mean();
  s = s.array().rowwise() / (s.array().square().colwise().mean().sqrt());
  MatrixXd a(4, 4);
  a << 1.0, 0.5, -0.3, 0.2,  //
      -0.4, 1.2, 0.6, 0.1,   //
      0.3, -0.2, 0.9, -0.7,  //
      0.5, 0.4, 0.1, 1.1;
  if (mixing_out != nullptr) *mixing_out = a;
  Eigen::RowVectorXd offset(4);
  offset << 2.0, -1.0, 5.0, 0.25;
  return (s * a.transpose()).rowwise() + offset;
}

// Sample correlation of two columns.
double correlation(const VectorXd& a, const VectorXd& b) {
  const VectorXd ca = a.array() - a.mean();
  const VectorXd cb = b.array() - b.mean();
  return ca.dot(cb) / (ca.norm() * cb.norm());
}

// Population standard deviation (divisor N), as NumPy's std.
double population_std(const VectorXd& v) {
  return std::sqrt((v.array() - v.mean()).square().mean());
}

const char* algorithm_name(IcaAlgorithm algorithm) {
  return algorithm == IcaAlgorithm::kParallel ? "parallel" : "deflation";
}

const char* contrast_name(IcaContrast contrast) {
  switch (contrast) {
    case IcaContrast::kLogcosh:
      return "logcosh";
    case IcaContrast::kExp:
      return "exp";
    case IcaContrast::kCube:
      return "cube";
  }
  return "?";
}

MatrixXd load(const std::filesystem::path& path) {
  StatusOr<MatrixXd> m = npy::read_matrix(path);
  EXPECT_TRUE(m.ok()) << m.status().message();
  return m.ok() ? *m : MatrixXd();
}

// A plain, slow transcription of scikit-learn's FastICA (whiten='unit-variance',
// whiten_solver='eigh') with Eigen and std::tanh/std::exp, as the reference for the optimised
// kernels on sizes that exercise every remainder (odd N, k not a multiple of the tiles).
MatrixXd reference_unmixing(const MatrixXd& x, const FastIcaOptions& options, int* iterations) {
  const Index n = x.rows();
  const Index k = x.cols();
  const MatrixXd xc = x.rowwise() - x.colwise().mean();
  Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(xc.transpose() * xc);
  const VectorXd d = eigen.eigenvalues().reverse();
  MatrixXd u = eigen.eigenvectors().rowwise().reverse();
  for (Index i = 0; i < k; ++i) {
    if (u(0, i) < 0) u.col(i) *= -1.0;
  }
  const MatrixXd whitening = d.cwiseSqrt().cwiseInverse().asDiagonal() * u.transpose();
  const MatrixXd z = whitening * xc.transpose() * std::sqrt(static_cast<double>(n));
  // g(W z) and the row means of g'(W z).
  const auto contrast = [&](const MatrixXd& y, VectorXd* derivative_mean) {
    Eigen::ArrayXXd g(y.rows(), y.cols());
    Eigen::ArrayXXd derivative(y.rows(), y.cols());
    for (Index i = 0; i < y.size(); ++i) {
      const double v = y.data()[i];
      switch (options.contrast) {
        case IcaContrast::kLogcosh:
          g.data()[i] = std::tanh(options.alpha * v);
          derivative.data()[i] = options.alpha * (1.0 - g.data()[i] * g.data()[i]);
          break;
        case IcaContrast::kExp:
          g.data()[i] = v * std::exp(-v * v / 2.0);
          derivative.data()[i] = (1.0 - v * v) * std::exp(-v * v / 2.0);
          break;
        case IcaContrast::kCube:
          g.data()[i] = v * v * v;
          derivative.data()[i] = 3.0 * v * v;
          break;
      }
    }
    *derivative_mean = derivative.rowwise().mean();
    return MatrixXd(g.matrix());
  };
  const auto symmetric = [](const MatrixXd& w) {
    Eigen::SelfAdjointEigenSolver<MatrixXd> e(w * w.transpose());
    return MatrixXd(e.eigenvectors() * e.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal() *
                    e.eigenvectors().transpose() * w);
  };
  const MatrixXd start = default_initial_unmixing(static_cast<int>(k), options.seed);
  MatrixXd w;
  *iterations = 0;
  VectorXd derivative_mean;
  if (options.algorithm == IcaAlgorithm::kParallel) {
    w = symmetric(start);
    for (int it = 1; it <= options.max_iterations; ++it) {
      const MatrixXd g = contrast(w * z, &derivative_mean);
      const MatrixXd w1 = symmetric(g * z.transpose() / static_cast<double>(n) -
                                    derivative_mean.asDiagonal() * w);
      const double change =
          ((w1 * w.transpose()).diagonal().array().abs() - 1.0).abs().maxCoeff();
      w = w1;
      *iterations = it;
      if (change < options.tolerance) break;
    }
  } else {
    w = MatrixXd::Zero(k, k);
    for (Index j = 0; j < k; ++j) {
      VectorXd wj = start.row(j).transpose().normalized();
      int it = 1;
      for (; it <= options.max_iterations; ++it) {
        const MatrixXd g = contrast(wj.transpose() * z, &derivative_mean);
        VectorXd w1 = z * g.transpose() / static_cast<double>(n) - derivative_mean(0) * wj;
        w1 -= w.topRows(j).transpose() * (w.topRows(j) * w1);
        w1.normalize();
        const double change = std::abs(std::abs(w1.dot(wj)) - 1.0);
        wj = w1;
        if (change < options.tolerance) break;
      }
      w.row(j) = wj.transpose();
      *iterations = std::max(*iterations, std::min(it, options.max_iterations));
    }
  }
  MatrixXd unmixing = w * whitening;
  const MatrixXd sources = unmixing * xc.transpose();
  const VectorXd deviation =
      (sources.array().square().rowwise().mean() - sources.array().rowwise().mean().square())
          .sqrt();
  return deviation.cwiseInverse().asDiagonal() * unmixing;
}

TEST(DefaultInitialUnmixing, DrawsWhatNumpyRandomStateDraws) {
  // numpy.random.RandomState(seed).normal(size=(k, k)), printed by NumPy 1.24 with repr().
  MatrixXd seed0(3, 3);
  seed0 << 1.764052345967664, 0.4001572083672233, 0.9787379841057392,  //
      2.240893199201458, 1.8675579901499675, -0.977277879876411,       //
      0.9500884175255894, -0.1513572082976979, -0.10321885179355784;
  EXPECT_TRUE(default_initial_unmixing(3, 0) == seed0);
  MatrixXd seed12345(2, 2);
  seed12345 << -0.20470765948471295, 0.47894333805754824,  //
      -0.5194387150567381, -0.55573030434749;
  EXPECT_TRUE(default_initial_unmixing(2, 12345) == seed12345);
  EXPECT_EQ(default_initial_unmixing(1, 4294967295u)(0, 0), 0.6484086742306527);
  // Far into the stream (draw 2500), where a fused x1 * x1 + x2 * x2 would already differ.
  const MatrixXd large = default_initial_unmixing(50, 123);
  EXPECT_EQ(large(49, 48), -0.63588160972573526);
  EXPECT_EQ(large(49, 49), 1.6670257868439342);
  EXPECT_EQ(default_initial_unmixing(2, uint64_t{1} << 32).size(), 0);
  EXPECT_EQ(default_initial_unmixing(0, 0).size(), 0);
}

TEST(AmariIndex, IsZeroForScaledPermutationsAndMatchesAHandComputedValue) {
  EXPECT_EQ(amari_index(MatrixXd::Identity(4, 4)), 0.0);
  MatrixXd scaled_permutation = MatrixXd::Zero(3, 3);
  scaled_permutation(0, 2) = -2.0;
  scaled_permutation(1, 0) = 0.5;
  scaled_permutation(2, 1) = 7.0;
  EXPECT_EQ(amari_index(scaled_permutation), 0.0);
  // Rows: (1.5 / 1 - 1) twice = 1; columns the same = 1; (1 + 1) / (2 * 2 * 1) = 0.5.
  MatrixXd p(2, 2);
  p << 1.0, 0.5, 0.5, 1.0;
  EXPECT_DOUBLE_EQ(amari_index(p), 0.5);
  // All-equal entries: rows 3 * (3 - 1) = 6, columns 6: 12 / (2 * 3 * 2) = 1.
  EXPECT_DOUBLE_EQ(amari_index(MatrixXd::Ones(3, 3)), 1.0);
  EXPECT_TRUE(std::isnan(amari_index(MatrixXd::Ones(2, 3))));
  MatrixXd zero_row = MatrixXd::Identity(2, 2);
  zero_row.row(1).setZero();
  EXPECT_TRUE(std::isnan(amari_index(zero_row)));
  EXPECT_TRUE(std::isnan(amari_index(MatrixXd())));
}

// The six algorithm x contrast combinations against scikit-learn 1.2.1 (whiten='unit-variance',
// whiten_solver='eigh', tol=1e-8, random_state=0) and the true sources.
struct OracleCase {
  IcaAlgorithm algorithm;
  IcaContrast contrast;
};

class FastIcaOracle : public ::testing::TestWithParam<OracleCase> {};

TEST_P(FastIcaOracle, RecoversTrueSourcesAndMatchesScikitLearn) {
  const std::optional<std::filesystem::path> data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << testing::missing_data_message();
  const std::filesystem::path dir = *data / "oracles";
  const std::string tag =
      std::string(algorithm_name(GetParam().algorithm)) + "_" + contrast_name(GetParam().contrast);
  const MatrixXd x = load(dir / "fastica_X.npy");
  const MatrixXd a_true = load(dir / "fastica_A_true.npy");
  const MatrixXd w_sk = load(dir / ("fastica_sklearn_" + tag + "_W.npy"));
  const MatrixXd a_sk = load(dir / ("fastica_sklearn_" + tag + "_A.npy"));
  const MatrixXd s_sk = load(dir / ("fastica_sklearn_" + tag + "_sources.npy"));
  const MatrixXd mean_sk = load(dir / "fastica_sklearn_mean.npy");
  ASSERT_EQ(x.rows(), 2000);
  ASSERT_EQ(x.cols(), 5);
  ASSERT_EQ(w_sk.rows(), 5);

  FastIcaOptions options;
  options.algorithm = GetParam().algorithm;
  options.contrast = GetParam().contrast;
  options.tolerance = 1e-8;
  options.max_iterations = 2000;
  options.seed = 0;
  StatusOr<FastIcaResult> fit = fast_ica(x, options);
  ASSERT_TRUE(fit.ok()) << fit.status().message();
  EXPECT_TRUE(fit->converged);
  EXPECT_LT(fit->final_change, 1e-8);
  EXPECT_GE(fit->iterations, 2);
  ASSERT_EQ(fit->unmixing.rows(), 5);
  ASSERT_EQ(fit->unmixing.cols(), 5);
  ASSERT_EQ(fit->mixing.rows(), 5);
  EXPECT_LT((fit->mean - mean_sk.col(0)).cwiseAbs().maxCoeff(), 1e-12);

  // The true sources are recovered.
  EXPECT_LT(amari_index(fit->unmixing * a_true), 0.05);

  // Each row of W matches one of scikit-learn's rows in direction and length.
  std::vector<Index> match(5, -1);
  std::vector<double> sign(5, 0.0);
  for (Index i = 0; i < 5; ++i) {
    double best = 0.0;
    for (Index j = 0; j < 5; ++j) {
      const double cosine = fit->unmixing.row(i).dot(w_sk.row(j)) /
                            (fit->unmixing.row(i).norm() * w_sk.row(j).norm());
      if (std::abs(cosine) > std::abs(best)) {
        best = cosine;
        match[i] = j;
      }
    }
    EXPECT_GT(std::abs(best), 1.0 - 1e-12) << "row " << i;
    sign[i] = best > 0 ? 1.0 : -1.0;
    EXPECT_NEAR(fit->unmixing.row(i).norm() / w_sk.row(match[i]).norm(), 1.0, 1e-10) << "row " << i;
  }
  std::vector<Index> sorted = match;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<Index>{0, 1, 2, 3, 4})) << "not a permutation";
  // With the same whitening and the same start (seed 0 = random_state 0) the iteration follows
  // scikit-learn's step for step: same order, same signs, equal to rounding.
  EXPECT_LT((fit->unmixing - w_sk).cwiseAbs().maxCoeff(), 1e-10 * w_sk.cwiseAbs().maxCoeff());

  // Same sources (unit variance, correlating 1 with scikit-learn's) and the same mixing.
  const MatrixXd s = fit->sources(x);
  ASSERT_EQ(s.rows(), 2000);
  ASSERT_EQ(s.cols(), 5);
  for (Index i = 0; i < 5; ++i) {
    EXPECT_NEAR(population_std(s.col(i)), 1.0, 1e-10) << "source " << i;
    EXPECT_GT(sign[i] * correlation(s.col(i), s_sk.col(match[i])), 1.0 - 1e-12) << "source " << i;
    EXPECT_LT((s.col(i) - sign[i] * s_sk.col(match[i])).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((fit->mixing.col(i) - sign[i] * a_sk.col(match[i])).norm(),
              1e-10 * a_sk.col(match[i]).norm())
        << "mixing column " << i;
  }
  // x = A s + mean, and W A = I.
  const MatrixXd rebuilt = (s * fit->mixing.transpose()).rowwise() + fit->mean.transpose();
  EXPECT_LT((rebuilt - x).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_TRUE((fit->unmixing * fit->mixing).isApprox(MatrixXd::Identity(5, 5), 1e-12));
}

INSTANTIATE_TEST_SUITE_P(
    AllContrasts, FastIcaOracle,
    ::testing::Values(OracleCase{IcaAlgorithm::kParallel, IcaContrast::kLogcosh},
                      OracleCase{IcaAlgorithm::kParallel, IcaContrast::kExp},
                      OracleCase{IcaAlgorithm::kParallel, IcaContrast::kCube},
                      OracleCase{IcaAlgorithm::kDeflation, IcaContrast::kLogcosh},
                      OracleCase{IcaAlgorithm::kDeflation, IcaContrast::kExp},
                      OracleCase{IcaAlgorithm::kDeflation, IcaContrast::kCube}),
    [](const ::testing::TestParamInfo<OracleCase>& info) {
      return std::string(algorithm_name(info.param.algorithm)) + "_" +
             contrast_name(info.param.contrast);
    });

TEST(FastIca, SeedZeroTakesScikitLearnsIterationCounts) {
  // Same whitening, same start (random_state=0) and same stopping rule: the iteration counts
  // scikit-learn recorded in versions.json ("fastica_n_iter") are reproduced exactly.
  const std::optional<std::filesystem::path> data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << testing::missing_data_message();
  std::ifstream file(*data / "oracles" / "versions.json");
  ASSERT_TRUE(file) << "versions.json missing";
  std::stringstream text;
  text << file.rdbuf();
  const MatrixXd x = load(*data / "oracles" / "fastica_X.npy");
  for (IcaAlgorithm algorithm : {IcaAlgorithm::kParallel, IcaAlgorithm::kDeflation}) {
    for (IcaContrast contrast : {IcaContrast::kLogcosh, IcaContrast::kExp, IcaContrast::kCube}) {
      const std::string tag =
          std::string(algorithm_name(algorithm)) + "_" + contrast_name(contrast);
      std::smatch found;
      const std::string json = text.str();
      ASSERT_TRUE(std::regex_search(json, found, std::regex("\"" + tag + "\": *([0-9]+)"))) << tag;
      FastIcaOptions options;
      options.algorithm = algorithm;
      options.contrast = contrast;
      options.tolerance = 1e-8;
      options.max_iterations = 2000;
      StatusOr<FastIcaResult> fit = fast_ica(x, options);
      ASSERT_TRUE(fit.ok()) << fit.status().message();
      EXPECT_EQ(fit->iterations, std::stoi(found[1].str())) << tag;
    }
  }
}

TEST(FastIca, SeparatesGeneratedSourcesWithEveryAlgorithmAndContrast) {
  MatrixXd a_true;
  const MatrixXd x = mixed_samples(3000, 11, &a_true);
  for (IcaAlgorithm algorithm : {IcaAlgorithm::kParallel, IcaAlgorithm::kDeflation}) {
    for (IcaContrast contrast : {IcaContrast::kLogcosh, IcaContrast::kExp, IcaContrast::kCube}) {
      FastIcaOptions options;
      options.algorithm = algorithm;
      options.contrast = contrast;
      options.alpha = contrast == IcaContrast::kLogcosh ? 1.5 : 1.0;
      StatusOr<FastIcaResult> fit = fast_ica(x, options);
      ASSERT_TRUE(fit.ok()) << fit.status().message();
      const std::string tag =
          std::string(algorithm_name(algorithm)) + "_" + contrast_name(contrast);
      EXPECT_TRUE(fit->converged) << tag;
      EXPECT_LT(amari_index(fit->unmixing * a_true), 0.05) << tag;
      // The offset is the mean; x = A s + mean holds.
      EXPECT_NEAR(fit->mean(2), x.col(2).mean(), 1e-12);
      const MatrixXd rebuilt =
          (fit->sources(x) * fit->mixing.transpose()).rowwise() + fit->mean.transpose();
      EXPECT_LT((rebuilt - x).cwiseAbs().maxCoeff(), 1e-9) << tag;
    }
  }
}

TEST(FastIca, MatchesAPlainTranscriptionOfScikitLearnOnOddSizes) {
  // 7 dimensions (tiles of 4 and 8 leave remainders) and 1237 samples (a partial last block and
  // a tail shorter than a packet): the optimised kernels must agree with the plain arithmetic.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::exponential_distribution<double> exponential(1.0);
  MatrixXd s(1237, 7);
  for (Index t = 0; t < s.rows(); ++t) {
    for (Index j = 0; j < 7; ++j) {
      s(t, j) = j % 2 == 0 ? uniform(rng) : (uniform(rng) < 0 ? -1.0 : 1.0) * exponential(rng);
    }
  }
  MatrixXd a(7, 7);
  for (Index i = 0; i < a.size(); ++i) a.data()[i] = uniform(rng);
  a += 2.0 * MatrixXd::Identity(7, 7);
  const MatrixXd x = s * a.transpose();
  for (IcaAlgorithm algorithm : {IcaAlgorithm::kParallel, IcaAlgorithm::kDeflation}) {
    for (IcaContrast contrast : {IcaContrast::kLogcosh, IcaContrast::kExp, IcaContrast::kCube}) {
      FastIcaOptions options;
      options.algorithm = algorithm;
      options.contrast = contrast;
      options.alpha = contrast == IcaContrast::kLogcosh ? 1.3 : 1.0;
      options.tolerance = 1e-9;
      options.max_iterations = 400;
      options.seed = 3;
      const std::string tag =
          std::string(algorithm_name(algorithm)) + "_" + contrast_name(contrast);
      int reference_iterations = 0;
      const MatrixXd expected = reference_unmixing(x, options, &reference_iterations);
      StatusOr<FastIcaResult> fit = fast_ica(x, options);
      ASSERT_TRUE(fit.ok()) << fit.status().message();
      EXPECT_EQ(fit->iterations, reference_iterations) << tag;
      EXPECT_LT((fit->unmixing - expected).cwiseAbs().maxCoeff(),
                1e-9 * expected.cwiseAbs().maxCoeff())
          << tag;
    }
  }
}

TEST(FastIca, FewerComponentsThanDimensions) {
  MatrixXd a_true;
  const MatrixXd x = mixed_samples(2500, 5, &a_true);
  FastIcaOptions options;
  options.components = 2;
  StatusOr<FastIcaResult> fit = fast_ica(x, options);
  ASSERT_TRUE(fit.ok()) << fit.status().message();
  EXPECT_EQ(fit->unmixing.rows(), 2);
  EXPECT_EQ(fit->unmixing.cols(), 4);
  EXPECT_EQ(fit->mixing.rows(), 4);
  EXPECT_EQ(fit->mixing.cols(), 2);
  EXPECT_EQ(fit->whitening.rows(), 2);
  EXPECT_TRUE((fit->unmixing * fit->mixing).isApprox(MatrixXd::Identity(2, 2), 1e-12));
  // Unit-variance, uncorrelated sources.
  const MatrixXd s = fit->sources(x);
  const MatrixXd centred = s.rowwise() - s.colwise().mean();
  const MatrixXd covariance = centred.transpose() * centred / static_cast<double>(s.rows());
  EXPECT_TRUE(covariance.isApprox(MatrixXd::Identity(2, 2), 1e-10)) << covariance;
  // The whitening is PCA whitening: its rows span the two leading principal directions.
  const MatrixXd xc = x.rowwise() - x.colwise().mean();
  const MatrixXd z = xc * fit->whitening.transpose();
  EXPECT_TRUE((z.transpose() * z / static_cast<double>(x.rows()))
                  .isApprox(MatrixXd::Identity(2, 2), 1e-10));
}

TEST(FastIca, ReportsNonConvergenceInTheResult) {
  MatrixXd a_true;
  const MatrixXd x = mixed_samples(2000, 3, &a_true);
  for (IcaAlgorithm algorithm : {IcaAlgorithm::kParallel, IcaAlgorithm::kDeflation}) {
    FastIcaOptions options;
    options.algorithm = algorithm;
    options.max_iterations = 1;
    options.tolerance = 1e-8;
    StatusOr<FastIcaResult> fit = fast_ica(x, options);
    ASSERT_TRUE(fit.ok()) << fit.status().message();
    EXPECT_FALSE(fit->converged) << algorithm_name(algorithm);
    EXPECT_EQ(fit->iterations, 1) << algorithm_name(algorithm);
    EXPECT_GE(fit->final_change, 1e-8) << algorithm_name(algorithm);
    // Still a valid, if poor, model: W A = I.
    EXPECT_TRUE((fit->unmixing * fit->mixing).isApprox(MatrixXd::Identity(4, 4), 1e-12));
  }
}

TEST(FastIca, SameInputAndSeedGiveBitIdenticalResultsOnAnyNumberOfThreads) {
  // 5000 samples: five blocks, so the threaded reduction is exercised.
  const MatrixXd x = mixed_samples(5000, 21);
  for (IcaAlgorithm algorithm : {IcaAlgorithm::kParallel, IcaAlgorithm::kDeflation}) {
    FastIcaOptions options;
    options.algorithm = algorithm;
    options.seed = 7;
    StatusOr<FastIcaResult> first = fast_ica(x, options);
    StatusOr<FastIcaResult> second = fast_ica(x, options);
    ASSERT_TRUE(first.ok() && second.ok());
    EXPECT_TRUE(first->unmixing == second->unmixing);
    EXPECT_TRUE(first->mixing == second->mixing);
    EXPECT_EQ(first->iterations, second->iterations);
    EXPECT_EQ(first->final_change, second->final_change);

    tbb::task_arena one_thread(1);
    StatusOr<FastIcaResult> single = one_thread.execute([&] { return fast_ica(x, options); });
    ASSERT_TRUE(single.ok());
    EXPECT_TRUE(single->unmixing == first->unmixing) << algorithm_name(algorithm);
    EXPECT_TRUE(single->mixing == first->mixing) << algorithm_name(algorithm);

    // The seed is the start: an explicit start equal to the seed's draws gives the same fit,
    // and another seed a different one.
    FastIcaOptions explicit_start = options;
    explicit_start.seed = 0;
    explicit_start.initial_unmixing = default_initial_unmixing(4, 7);
    StatusOr<FastIcaResult> given = fast_ica(x, explicit_start);
    ASSERT_TRUE(given.ok());
    EXPECT_TRUE(given->unmixing == first->unmixing);
    options.seed = 8;
    StatusOr<FastIcaResult> other = fast_ica(x, options);
    ASSERT_TRUE(other.ok());
    EXPECT_FALSE(other->unmixing == first->unmixing);
  }
}

TEST(FastIca, SourcesOfAMatrixWithTheWrongWidthAreEmpty) {
  StatusOr<FastIcaResult> fit = fast_ica(mixed_samples(500, 1));
  ASSERT_TRUE(fit.ok());
  EXPECT_EQ(fit->sources(MatrixXd::Zero(3, 4)).rows(), 3);
  EXPECT_EQ(fit->sources(MatrixXd::Zero(3, 5)).size(), 0);
}

std::string fit_error(const MatrixXd& x, const FastIcaOptions& options = {}) {
  StatusOr<FastIcaResult> fit = fast_ica(x, options);
  return fit.ok() ? std::string("(no error)") : fit.status().message();
}

TEST(FastIcaErrors, NonFiniteInputNamesRowAndColumn) {
  MatrixXd x = mixed_samples(300, 2);
  x(17, 3) = std::numeric_limits<double>::quiet_NaN();
  x(200, 1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(fit_error(x),
            "fast_ica: row 17, column 3 is nan: samples must be finite (rows are samples, "
            "columns dimensions, 0-based)");
  StatusOr<FastIcaResult> fit = fast_ica(x);
  EXPECT_EQ(fit.status().code(), ErrorCode::kNumerical);
  x(17, 3) = 0.0;
  EXPECT_THAT(fit_error(x), HasSubstr("row 200, column 1 is inf"));
  x(200, 1) = -std::numeric_limits<double>::infinity();
  EXPECT_THAT(fit_error(x), HasSubstr("row 200, column 1 is -inf"));
  x(200, 1) = 0.0;
  x(3, 0) = std::numeric_limits<double>::max();
  x(4, 0) = std::numeric_limits<double>::max();
  EXPECT_THAT(fit_error(x), HasSubstr("a column sum overflows to inf"));
}

TEST(FastIcaErrors, TooFewSamples) {
  const MatrixXd x = mixed_samples(4, 2);
  EXPECT_EQ(fit_error(x),
            "fast_ica: too few samples: 4 rows for 4 components; at least 5 expected (rows are "
            "samples)");
  FastIcaOptions three;
  three.components = 3;
  EXPECT_EQ(fit_error(x, three), "(no error)");
  EXPECT_THAT(fit_error(MatrixXd(0, 3)), HasSubstr("input is empty (0x3)"));
}

TEST(FastIcaErrors, SingularCovarianceNamesTheEigenvalue) {
  MatrixXd x = mixed_samples(400, 4);
  x.col(3) = 2.0 * x.col(0) - x.col(1);  // a combination of two others
  StatusOr<FastIcaResult> fit = fast_ica(x);
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.status().code(), ErrorCode::kNumerical);
  EXPECT_THAT(fit.status().message(),
              HasSubstr("fast_ica: covariance is singular: eigenvalue 4 of 4 (largest first) is"));
  EXPECT_THAT(fit.status().message(), HasSubstr("fit at most 3 components"));
  // Three components live in the non-degenerate subspace.
  FastIcaOptions three;
  three.components = 3;
  EXPECT_EQ(fit_error(x, three), "(no error)");

  x.col(2).setConstant(4.0);
  EXPECT_THAT(fit_error(x, three), HasSubstr("eigenvalue 3 of 4 (largest first)"));
  EXPECT_EQ(fit_error(MatrixXd::Constant(50, 3, 1.5)),
            "fast_ica: covariance is zero: every column of the 50x3 input is constant");
}

TEST(FastIcaErrors, BadOptions) {
  const MatrixXd x = mixed_samples(300, 2);
  FastIcaOptions o;
  o.components = 5;
  EXPECT_EQ(fit_error(x, o),
            "fast_ica: components = 5 out of range: the input has 4 dimensions (columns); "
            "expected 1..4, or 0 for all");
  o.components = -1;
  EXPECT_THAT(fit_error(x, o), HasSubstr("components = -1 out of range"));
  o = {};
  o.max_iterations = 0;
  EXPECT_EQ(fit_error(x, o), "fast_ica: max_iterations = 0: at least 1 expected");
  o = {};
  o.tolerance = 0.0;
  EXPECT_EQ(fit_error(x, o), "fast_ica: tolerance = 0: a finite positive number expected");
  o.tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(fit_error(x, o), HasSubstr("tolerance = nan"));
  o = {};
  o.alpha = 3.0;
  EXPECT_EQ(fit_error(x, o), "fast_ica: alpha = 3: expected in [1, 2] (logcosh contrast)");
  o = {};
  o.seed = uint64_t{1} << 32;
  EXPECT_EQ(fit_error(x, o),
            "fast_ica: seed = 4294967296 out of range: expected below 2^32 (as "
            "numpy.random.RandomState)");
  o = {};
  o.initial_unmixing = MatrixXd::Identity(3, 3);
  EXPECT_EQ(fit_error(x, o),
            "fast_ica: initial_unmixing is 3x3, expected 4x4 (components x components)");
  o.initial_unmixing = MatrixXd::Identity(4, 4);
  o.initial_unmixing(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(fit_error(x, o), "fast_ica: initial_unmixing has a nan or inf entry");
  o.initial_unmixing = MatrixXd::Identity(4, 4);
  o.initial_unmixing.row(3) = o.initial_unmixing.row(0) + o.initial_unmixing.row(1);
  EXPECT_EQ(fit_error(x, o),
            "fast_ica: initial_unmixing is singular (rank 3 of 4); an invertible start is "
            "expected");
  StatusOr<FastIcaResult> fit = fast_ica(x, o);
  EXPECT_EQ(fit.status().code(), ErrorCode::kInvalidInput);
}

}  // namespace
}  // namespace exvis::ica
