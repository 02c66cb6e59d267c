// PCA shape model: scikit-learn oracle, generated data with a known subspace and spectrum,
// variance-fraction selection, projection round trips, determinism and error messages.
#include "models/shape/shape_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/QR>

#include "tests/support/test_data.h"

namespace exvis::shape {
namespace {

using ::testing::HasSubstr;
using Solver = PcaOptions::Solver;
using Precision = PcaOptions::Precision;

Eigen::MatrixXd gaussian(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = normal(rng);
  }
  return m;
}

Eigen::MatrixXd orthonormal_columns(const Eigen::MatrixXd& m) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(m);
  return qr.householderQ() * Eigen::MatrixXd::Identity(m.rows(), m.cols());
}

// Frames whose covariance is exactly basis^T diag(variances) basis (plus iid noise of the given
// standard deviation): coefficients are orthogonal, centred and scaled to the variances.
struct KnownPca {
  Frames frames;
  RowMatrixXd basis;        // r x d, orthonormal rows
  Eigen::VectorXd variances;
  Eigen::VectorXd mean;
};

KnownPca make_known(Eigen::Index frames, Eigen::Index dims, const Eigen::VectorXd& variances,
                    double noise, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Eigen::Index r = variances.size();
  KnownPca k;
  k.variances = variances;
  k.basis = orthonormal_columns(gaussian(dims, r, rng)).transpose();
  Eigen::MatrixXd coef = gaussian(frames, r, rng);
  coef.rowwise() -= coef.colwise().mean();
  coef = orthonormal_columns(coef);
  coef *= (variances * static_cast<double>(frames - 1)).cwiseSqrt().asDiagonal();
  k.mean = 20.0 * gaussian(dims, 1, rng);
  RowMatrixXd x = coef * k.basis;
  x.rowwise() += k.mean.transpose();
  if (noise > 0.0) x += noise * gaussian(frames, dims, rng);
  k.frames = x.cast<float>();
  return k;
}

double abs_cos(const Eigen::RowVectorXf& a, const Eigen::RowVectorXd& b) {
  return std::abs(a.cast<double>().dot(b)) / (a.cast<double>().norm() * b.norm());
}

// Largest principal angle (as 1 - cos) between the rows of `components` and the span of `basis`.
double subspace_gap(const RowMatrixXf& components, const RowMatrixXd& basis) {
  double worst = 0.0;
  for (Eigen::Index j = 0; j < components.rows(); ++j) {
    const Eigen::RowVectorXd v = components.row(j).cast<double>();
    worst = std::max(worst, 1.0 - (basis * v.transpose()).norm() / v.norm());
  }
  return worst;
}

struct Oracle {
  Frames frames;
  Eigen::MatrixXd components;
  Eigen::VectorXd explained_variance;
  Eigen::VectorXd mean;
};

std::optional<Oracle> load_oracle() {
  const std::optional<std::filesystem::path> dir = exvis::testing::shared_data_dir();
  if (!dir) return std::nullopt;
  const std::filesystem::path o = *dir / "oracles";
  StatusOr<RowMatrixXf> frames = npy::read_matrix_f(o / "pca_frames.npy");
  StatusOr<Eigen::MatrixXd> components = npy::read_matrix(o / "pca_sklearn_components.npy");
  StatusOr<Eigen::MatrixXd> ev = npy::read_matrix(o / "pca_sklearn_explained_variance.npy");
  StatusOr<Eigen::MatrixXd> mean = npy::read_matrix(o / "pca_sklearn_mean.npy");
  EXPECT_TRUE(frames.ok() && components.ok() && ev.ok() && mean.ok());
  if (!frames.ok() || !components.ok() || !ev.ok() || !mean.ok()) return std::nullopt;
  return Oracle{*frames, *components, ev->col(0), mean->col(0)};
}

class OracleTest : public ::testing::TestWithParam<Solver> {};

// scikit-learn 1.2 PCA(n_components=10, svd_solver='full') on 300 x 1500 frames (6 modes +
// noise: components 7-10 are noise directions 1e-7 of the variance of the first, with
// eigenvalues 0.2 % apart). The frames are read as float, which moves the eigenvalues by
// about 5e-7 relative.
TEST_P(OracleTest, MatchesScikitLearnFullSvd) {
  const std::optional<Oracle> oracle = load_oracle();
  if (!oracle) GTEST_SKIP() << exvis::testing::missing_data_message();
  PcaOptions options;
  options.components = 10;
  options.solver = GetParam();
  PcaFitInfo info;
  StatusOr<ShapeModel> model = fit_shape_model(oracle->frames, options, &info);
  ASSERT_TRUE(model.ok()) << model.status().message();
  EXPECT_EQ(info.solver, GetParam());
  ASSERT_EQ(model->size(), 10);
  ASSERT_EQ(model->dims(), 1500);
  for (int j = 0; j < 10; ++j) {
    EXPECT_GT(abs_cos(model->components.row(j), oracle->components.row(j)), 1.0 - 1e-6)
        << "component " << j;
    EXPECT_NEAR(model->explained_variance(j) / oracle->explained_variance(j), 1.0, 3e-6)
        << "component " << j;
  }
  for (Eigen::Index i = 0; i < oracle->mean.size(); ++i) {
    ASSERT_NEAR(model->mean(i), oracle->mean(i), 2e-6 * (1.0 + std::abs(oracle->mean(i))));
  }
  // Total variance: the trace of the covariance (numpy: X.var(0, ddof=1).sum()).
  const Eigen::MatrixXd x = oracle->frames.cast<double>();
  const double total = (x.rowwise() - x.colwise().mean()).squaredNorm() / (x.rows() - 1);
  EXPECT_NEAR(model->total_variance / total, 1.0, 1e-12);
  EXPECT_NEAR(model->explained_fraction(), model->explained_variance.sum() / total, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(BothSolvers, OracleTest,
                         ::testing::Values(Solver::kExact, Solver::kRandomized),
                         [](const auto& p) {
                           return p.param == Solver::kExact ? std::string("Exact")
                                                            : std::string("Randomized");
                         });

// In float the randomized solver still resolves the six signal modes of the oracle (the sixth
// has 1/456 of the first one's variance: float rounding leaves it a relative residual of
// about 1e-5, so the tolerance is 1e-4).
TEST(ShapeModel, RandomizedFloatMatchesOracleSignalModes) {
  const std::optional<Oracle> oracle = load_oracle();
  if (!oracle) GTEST_SKIP() << exvis::testing::missing_data_message();
  PcaOptions options;
  options.components = 6;
  options.solver = Solver::kRandomized;
  options.precision = Precision::kFloat;
  options.tolerance = 1e-4;
  PcaFitInfo info;
  StatusOr<ShapeModel> model = fit_shape_model(oracle->frames, options, &info);
  ASSERT_TRUE(model.ok()) << model.status().message();
  EXPECT_TRUE(info.single_precision);
  EXPECT_LE(info.max_relative_residual, 1e-4);
  for (int j = 0; j < 6; ++j) {
    EXPECT_GT(abs_cos(model->components.row(j), oracle->components.row(j)), 1.0 - 1e-8);
    EXPECT_NEAR(model->explained_variance(j) / oracle->explained_variance(j), 1.0, 3e-6);
  }
}

// The noise components are 1e-7 of the largest variance: float rounding cannot resolve them,
// which forced float arithmetic reports instead of returning a wrong answer.
TEST(ShapeModel, ForcedFloatReportsWhatItCannotResolve) {
  const std::optional<Oracle> oracle = load_oracle();
  if (!oracle) GTEST_SKIP() << exvis::testing::missing_data_message();
  PcaOptions options;
  options.components = 10;
  options.solver = Solver::kRandomized;
  options.precision = Precision::kFloat;
  StatusOr<ShapeModel> model = fit_shape_model(oracle->frames, options);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().code(), ErrorCode::kNotConverged);
  EXPECT_THAT(model.status().message(), HasSubstr("too weak for float arithmetic"));
}

struct Shape {
  Eigen::Index frames;
  Eigen::Index dims;
  Solver solver;
};

class KnownSubspaceTest : public ::testing::TestWithParam<Shape> {};

// Exactly low rank (up to float rounding of the frames), fewer frames than values (Gram side)
// and more (scatter side).
TEST_P(KnownSubspaceTest, RecoversSubspaceAndSpectrum) {
  const Shape shape = GetParam();
  Eigen::VectorXd variances(5);
  variances << 9.0, 4.0, 2.0, 1.0, 0.5;
  const KnownPca known = make_known(shape.frames, shape.dims, variances, 0.0, 11);
  PcaOptions options;
  options.components = 5;
  options.solver = shape.solver;
  StatusOr<ShapeModel> model = fit_shape_model(known.frames, options);
  ASSERT_TRUE(model.ok()) << model.status().message();
  for (int j = 0; j < 5; ++j) {
    EXPECT_GT(abs_cos(model->components.row(j), known.basis.row(j)), 1.0 - 1e-6);
    EXPECT_NEAR(model->explained_variance(j), variances(j), 2e-6 * variances(j));
    EXPECT_NEAR(model->components.row(j).norm(), 1.0, 1e-6);
    for (int i = 0; i < j; ++i) {
      EXPECT_NEAR(model->components.row(i).dot(model->components.row(j)), 0.0, 1e-6);
    }
  }
  EXPECT_LT(subspace_gap(model->components, known.basis), 1e-6);
  EXPECT_NEAR(model->explained_fraction(), 1.0, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    Layouts, KnownSubspaceTest,
    ::testing::Values(Shape{60, 500, Solver::kExact}, Shape{60, 500, Solver::kRandomized},
                      Shape{400, 90, Solver::kExact}, Shape{400, 90, Solver::kRandomized}),
    [](const auto& p) {
      return std::to_string(p.param.frames) + "x" + std::to_string(p.param.dims) +
             (p.param.solver == Solver::kExact ? "Exact" : "Randomized");
    });

// Large enough for kAuto to run the randomized solver in float: it must agree with the exact
// solver in double on a decaying spectrum like a face's (0.64 ratio between modes, noise).
TEST(ShapeModel, AutoFloatAgreesWithExact) {
  Eigen::VectorXd variances(16);
  for (int j = 0; j < 16; ++j) variances(j) = 80.0 * std::pow(0.64, j);
  const KnownPca known = make_known(kExactMaxDimension + 100, 8600, variances, 0.05, 5);
  PcaOptions options;
  options.components = 8;
  PcaFitInfo auto_info;
  StatusOr<ShapeModel> fast = fit_shape_model(known.frames, options, &auto_info);
  ASSERT_TRUE(fast.ok()) << fast.status().message();
  EXPECT_EQ(auto_info.solver, Solver::kRandomized);
  EXPECT_TRUE(auto_info.single_precision);
  EXPECT_LE(auto_info.max_relative_residual, options.tolerance);
  options.solver = Solver::kExact;
  StatusOr<ShapeModel> exact = fit_shape_model(known.frames, options);
  ASSERT_TRUE(exact.ok()) << exact.status().message();
  for (int j = 0; j < 8; ++j) {
    EXPECT_GT(abs_cos(fast->components.row(j), exact->components.row(j).cast<double>()),
              1.0 - 1e-9);
    EXPECT_NEAR(fast->explained_variance(j) / exact->explained_variance(j), 1.0, 1e-6);
  }
}

TEST(ShapeModel, VarianceFractionPicksSmallestCountThatReachesIt) {
  Eigen::VectorXd variances(4);
  variances << 8.0, 4.0, 2.0, 1.0;  // cumulative 8/15, 12/15, 14/15, 1
  const KnownPca known = make_known(50, 40, variances, 0.0, 3);
  for (Solver solver : {Solver::kExact, Solver::kRandomized}) {
    PcaOptions options;
    options.solver = solver;
    for (auto [fraction, expected] : std::vector<std::pair<double, int>>{
             {0.5, 1}, {0.79, 2}, {0.81, 3}, {0.94, 4}, {1.0, 4}}) {
      options.variance_fraction = fraction;
      StatusOr<ShapeModel> model = fit_shape_model(known.frames, options);
      ASSERT_TRUE(model.ok()) << model.status().message();
      EXPECT_EQ(model->size(), expected) << "fraction " << fraction;
      EXPECT_GE(model->explained_fraction(), fraction - 1e-6);
    }
  }
}

// Randomized selection by fraction when the fraction needs more components than the first
// block holds: the block grows.
TEST(ShapeModel, RandomizedFractionGrowsTheBlock) {
  Eigen::VectorXd variances(40);
  for (int j = 0; j < 40; ++j) variances(j) = 1.0 / (1.0 + j);
  const KnownPca known = make_known(200, 300, variances, 0.0, 8);
  PcaOptions options;
  options.variance_fraction = 0.95;
  options.oversampling = 4;
  options.solver = Solver::kExact;
  StatusOr<ShapeModel> exact = fit_shape_model(known.frames, options);
  ASSERT_TRUE(exact.ok()) << exact.status().message();
  options.solver = Solver::kRandomized;
  PcaFitInfo info;
  StatusOr<ShapeModel> randomized = fit_shape_model(known.frames, options, &info);
  ASSERT_TRUE(randomized.ok()) << randomized.status().message();
  // harmonic sums: the first 33 of 40 reach 95 %
  EXPECT_EQ(exact->size(), 33);
  EXPECT_EQ(randomized->size(), 33);
  EXPECT_GT(info.block_size, 14);
  for (int j = 0; j < 33; ++j) {
    EXPECT_NEAR(randomized->explained_variance(j), variances(j), 2e-6 * variances(j));
  }
}

TEST(ShapeModel, ProjectReconstructRoundTripIsExactAtFullRank) {
  Eigen::VectorXd variances(3);
  variances << 5.0, 2.0, 0.5;
  const KnownPca known = make_known(90, 210, variances, 0.0, 21);
  PcaOptions options;
  options.components = 3;
  StatusOr<ShapeModel> model = fit_shape_model(known.frames, options);
  ASSERT_TRUE(model.ok()) << model.status().message();
  const Eigen::MatrixXd b = model->project(known.frames);
  ASSERT_EQ(b.rows(), 90);
  ASSERT_EQ(b.cols(), 3);
  // Coefficients are centred, uncorrelated, with the component variances.
  EXPECT_LT(b.colwise().mean().cwiseAbs().maxCoeff(), 1e-4);
  const Eigen::MatrixXd cov = b.transpose() * b / 89.0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(cov(i, i), variances(i), 1e-5 * variances(i));
    for (int j = 0; j < i; ++j) EXPECT_NEAR(cov(i, j), 0.0, 1e-5);
  }
  const Frames back = model->reconstruct(b);
  const double scale = known.frames.cwiseAbs().maxCoeff();
  EXPECT_LT((back - known.frames).cwiseAbs().maxCoeff(), 4e-6 * scale);
  // Into a caller's buffer, reused: the same values.
  Frames buffer = Frames::Constant(90, 210, -1.0f);
  model->reconstruct(b, buffer);
  EXPECT_EQ(buffer, back);
}

// Eq. 4 with x - mean: a frame at mean + 2 v_1 has coefficients (2, 0, ...).
TEST(ShapeModel, ProjectMeasuresFromTheMean) {
  Eigen::VectorXd variances(3);
  variances << 3.0, 2.0, 1.0;
  const KnownPca known = make_known(40, 30, variances, 0.0, 4);
  PcaOptions options;
  options.components = 3;
  StatusOr<ShapeModel> model = fit_shape_model(known.frames, options);
  ASSERT_TRUE(model.ok()) << model.status().message();
  Frames x(2, 30);
  x.row(0) = model->mean.transpose();
  x.row(1) = model->mean.transpose() + 2.0f * model->components.row(0);
  const Eigen::MatrixXd b = model->project(x);
  EXPECT_LT(b.row(0).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_NEAR(b(1, 0), 2.0, 1e-5);
  EXPECT_NEAR(b(1, 1), 0.0, 1e-5);
  EXPECT_NEAR(b(1, 2), 0.0, 1e-5);
}

// The reconstruction kernel against plain Eigen for component counts around its group size (12),
// odd frame counts and dimensions that are not a multiple of the SIMD width or the tile.
TEST(ShapeModel, ReconstructMatchesMeanPlusCoefficientsTimesComponents) {
  std::mt19937_64 rng(9);
  for (int k : {1, 5, 12, 13, 25}) {
    for (int frames : {1, 3, 33, 70}) {
      for (int dims : {7, 70, 1100}) {
        ShapeModel model;
        model.mean = gaussian(dims, 1, rng).cast<float>();
        model.components = gaussian(k, dims, rng).cast<float>();
        const Eigen::MatrixXd b = gaussian(frames, k, rng);
        const Frames got = model.reconstruct(b);
        const Eigen::MatrixXd want =
            (b * model.components.cast<double>()).rowwise() +
            model.mean.cast<double>().transpose();
        EXPECT_LT((got.cast<double>() - want).cwiseAbs().maxCoeff(), 1e-5 * (1 + k))
            << "k " << k << " frames " << frames << " dims " << dims;
      }
    }
  }
}

// Outputs beyond the caches are written with non-temporal stores: the same values.
TEST(ShapeModel, ReconstructsLargeOutputsExactly) {
  std::mt19937_64 rng(12);
  const Eigen::Index frames = 241;  // odd, and 241 x 70,110 floats = 68 MB
  const Eigen::Index dims = 70110;
  ShapeModel model;
  model.mean = gaussian(dims, 1, rng).cast<float>();
  model.components = gaussian(10, dims, rng).cast<float>();
  const Eigen::MatrixXd b = gaussian(frames, 10, rng);
  Frames got(frames, dims);
  model.reconstruct(b, got);
  for (Eigen::Index f : {Eigen::Index{0}, Eigen::Index{1}, Eigen::Index{120}, frames - 1}) {
    const Eigen::RowVectorXd want =
        b.row(f) * model.components.cast<double>() + model.mean.cast<double>().transpose();
    EXPECT_LT((got.row(f).cast<double>() - want).cwiseAbs().maxCoeff(), 1e-4) << "frame " << f;
  }
}

TEST(ShapeModel, ComponentsAreSignedByTheirLargestEntry) {
  Eigen::VectorXd variances(4);
  variances << 4.0, 3.0, 2.0, 1.0;
  const KnownPca known = make_known(80, 60, variances, 0.01, 2);
  for (Solver solver : {Solver::kExact, Solver::kRandomized}) {
    PcaOptions options;
    options.components = 4;
    options.solver = solver;
    StatusOr<ShapeModel> model = fit_shape_model(known.frames, options);
    ASSERT_TRUE(model.ok()) << model.status().message();
    for (int j = 0; j < 4; ++j) {
      Eigen::Index at = 0;
      model->components.row(j).cwiseAbs().maxCoeff(&at);
      EXPECT_GT(model->components(j, at), 0.0f) << "component " << j;
    }
  }
}

// Same frames and options: bit-identical models, whatever the number of threads.
TEST(ShapeModel, FitIsDeterministic) {
  Eigen::VectorXd variances(12);
  for (int j = 0; j < 12; ++j) variances(j) = 10.0 * std::pow(0.7, j);
  const KnownPca known = make_known(200, 6000, variances, 0.05, 6);
  for (auto [solver, precision] : std::vector<std::pair<Solver, Precision>>{
           {Solver::kExact, Precision::kAuto},
           {Solver::kRandomized, Precision::kFloat},
           {Solver::kRandomized, Precision::kDouble}}) {
    PcaOptions options;
    options.components = 6;
    options.solver = solver;
    options.precision = precision;
    options.seed = 42;
    StatusOr<ShapeModel> first = fit_shape_model(known.frames, options);
    StatusOr<ShapeModel> second = fit_shape_model(known.frames, options);
    std::optional<StatusOr<ShapeModel>> single;
    {
      tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
      single = fit_shape_model(known.frames, options);
    }
    ASSERT_TRUE(first.ok() && second.ok() && single->ok());
    EXPECT_EQ(first->components, second->components);
    EXPECT_EQ(first->explained_variance, second->explained_variance);
    EXPECT_EQ(first->mean, second->mean);
    EXPECT_EQ(first->components, (*single)->components);
    EXPECT_EQ(first->explained_variance, (*single)->explained_variance);
    EXPECT_EQ(first->project(known.frames), (*single)->project(known.frames));
    // A different seed starts elsewhere but converges to the same components.
    options.seed = 43;
    StatusOr<ShapeModel> other = fit_shape_model(known.frames, options);
    ASSERT_TRUE(other.ok());
    for (int j = 0; j < 6; ++j) {
      EXPECT_GT(abs_cos(other->components.row(j), first->components.row(j).cast<double>()),
                1.0 - 1e-9);
    }
  }
}

TEST(ShapeModelErrors, TooFewFrames) {
  StatusOr<ShapeModel> model = fit_shape_model(Frames::Ones(1, 9));
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().code(), ErrorCode::kInvalidInput);
  EXPECT_EQ(model.status().message(), "a shape model needs at least 2 frames, got 1");
}

TEST(ShapeModelErrors, NonFiniteValueIsNamed) {
  std::mt19937_64 rng(1);
  Frames x = gaussian(6, 9, rng).cast<float>();
  x(4, 7) = std::numeric_limits<float>::quiet_NaN();
  x(5, 1) = std::numeric_limits<float>::infinity();
  StatusOr<ShapeModel> model = fit_shape_model(x);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().code(), ErrorCode::kInvalidInput);
  EXPECT_EQ(model.status().message(), "frame 4, value 7 (vertex 2, y) is nan: frames must be finite");
  x(4, 7) = 0.0f;
  model = fit_shape_model(x);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().message(), "frame 5, value 1 (vertex 0, y) is inf: frames must be finite");
  x(5, 1) = -std::numeric_limits<float>::infinity();
  x(0, 1) = 1.0f;  // the first frame is the origin of the sums: still found
  x(0, 0) = std::numeric_limits<float>::infinity();
  model = fit_shape_model(x);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().message(), "frame 0, value 0 (vertex 0, x) is inf: frames must be finite");
}

// The randomized solver computes the statistics in its first pass: the same messages.
TEST(ShapeModelErrors, RandomizedReportsNonFiniteAndConstantFrames) {
  std::mt19937_64 rng(1);
  Frames x = gaussian(40, 30, rng).cast<float>();
  x(17, 29) = -std::numeric_limits<float>::infinity();
  PcaOptions options;
  options.components = 2;
  options.solver = Solver::kRandomized;
  StatusOr<ShapeModel> model = fit_shape_model(x, options);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().message(),
            "frame 17, value 29 (vertex 9, z) is inf: frames must be finite");
  Frames wide = gaussian(6, 300, rng).cast<float>();  // frames fewer than values
  wide(2, 100) = std::numeric_limits<float>::quiet_NaN();
  model = fit_shape_model(wide, options);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().message(),
            "frame 2, value 100 (vertex 33, y) is nan: frames must be finite");
  model = fit_shape_model(Frames::Constant(40, 30, -2.0f), options);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().code(), ErrorCode::kNumerical);
  EXPECT_THAT(model.status().message(), HasSubstr("the 40 frames are all the same"));
}

TEST(ShapeModelErrors, TooManyComponents) {
  std::mt19937_64 rng(1);
  const Frames x = gaussian(8, 1500, rng).cast<float>();
  PcaOptions options;
  options.components = 8;
  StatusOr<ShapeModel> model = fit_shape_model(x, options);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().code(), ErrorCode::kInvalidInput);
  EXPECT_EQ(model.status().message(),
            "8 components requested, but 8 frames of 1500 values allow at most 7 "
            "(min(T - 1, 3n))");
  options.components = -1;
  model = fit_shape_model(x, options);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().message(),
            "components must be >= 0 (0 = choose by variance_fraction), got -1");
}

TEST(ShapeModelErrors, VarianceFractionOutOfRange) {
  std::mt19937_64 rng(1);
  const Frames x = gaussian(8, 12, rng).cast<float>();
  PcaOptions options;
  for (double bad : {0.0, -0.5, 1.5, std::nan("")}) {
    options.variance_fraction = bad;
    StatusOr<ShapeModel> model = fit_shape_model(x, options);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.status().code(), ErrorCode::kInvalidInput);
    EXPECT_THAT(model.status().message(), HasSubstr("variance_fraction must be in (0, 1], got "));
  }
  options.variance_fraction = 1.5;
  EXPECT_EQ(fit_shape_model(x, options).status().message(),
            "variance_fraction must be in (0, 1], got 1.500000");
}

TEST(ShapeModelErrors, ZeroTotalVariance) {
  const Frames x = Frames::Constant(12, 6, 3.5f);
  StatusOr<ShapeModel> model = fit_shape_model(x);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().code(), ErrorCode::kNumerical);
  EXPECT_EQ(model.status().message(),
            "the 12 frames are all the same (total variance 0): a shape model needs frames that "
            "differ");
}

TEST(ShapeModelErrors, ComponentsBeyondTheRank) {
  Eigen::VectorXd variances(2);
  variances << 2.0, 1.0;
  const KnownPca known = make_known(30, 20, variances, 0.0, 5);
  for (Solver solver : {Solver::kExact, Solver::kRandomized}) {
    PcaOptions options;
    options.components = 3;
    options.solver = solver;
    StatusOr<ShapeModel> model = fit_shape_model(known.frames, options);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.status().code(), ErrorCode::kNumerical);
    EXPECT_EQ(model.status().message(),
              "component 3 of 3 has no variance: the 30 frames span only 2 dimensions, keep at "
              "most 2 components");
  }
}

TEST(ShapeModelErrors, BadSolverSettings) {
  std::mt19937_64 rng(1);
  const Frames x = gaussian(8, 12, rng).cast<float>();
  PcaOptions options;
  options.components = 2;
  options.tolerance = 0.0;
  EXPECT_EQ(fit_shape_model(x, options).status().message(),
            "tolerance must be in (0, 1), got 0.000000");
  options.tolerance = 1e-6;
  options.max_iterations = 0;
  EXPECT_EQ(fit_shape_model(x, options).status().message(),
            "max_iterations must be >= 1, got 0");
}

TEST(ShapeModel, ChecksDimensionsOfFramesAndCoefficients) {
  ShapeModel model;
  model.mean = Eigen::VectorXf::Zero(6);
  model.components = RowMatrixXf::Zero(2, 6);
  EXPECT_TRUE(model.check_frames(Frames::Zero(3, 6), "take.npy").ok());
  EXPECT_EQ(model.check_frames(Frames::Zero(3, 9), "take.npy").message(),
            "take.npy: 9 values a frame, the shape model expects 6");
  EXPECT_EQ(model.check_coefficients(Eigen::MatrixXd::Zero(3, 4), "b").message(),
            "b: 4 coefficients a frame, the shape model has 2 components");
}

}  // namespace
}  // namespace exvis::shape
