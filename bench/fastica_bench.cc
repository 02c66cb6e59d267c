// FastICA speed: fits of N x 20 mixtures (N = 10^4, 10^5) with scikit-learn's defaults
// (tol 1e-4, max_iter 200, whiten='unit-variance'), on the inputs bench/peers/fastica.sh shares
// with the peers.
//
// With EXVIS_BENCH_ICA_DIR set, the benchmarks read $EXVIS_BENCH_ICA_DIR/ica_X_<N>.npy
// (N x 20, rows = samples) and BM_FastIca writes its fitted unmixing W (20 x 20,
// s = W (x - mean)) to exvis_W_<N>.npy there, for the peer script's agreement check. Without
// it they fit a mixture generated here (same kinds of sources, other draws).
#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <random>
#include <string>

#include "base/npy.h"
#include "models/ica/fastica.h"

namespace {

using exvis::ica::FastIcaOptions;
using exvis::ica::IcaAlgorithm;
using exvis::ica::IcaContrast;

constexpr int kDimensions = 20;

std::optional<std::filesystem::path> shared_input_dir() {
  const char* dir = std::getenv("EXVIS_BENCH_ICA_DIR");
  if (dir == nullptr || *dir == '\0') return std::nullopt;
  return std::filesystem::path(dir);
}

// N x 20 mixture of 20 unit-variance sources (7 Laplace, 7 uniform, 6 centred exponential) by
// a N(0, 1) matrix, plus an offset: the kinds of sources bench/peers/fastica_peers.py draws.
Eigen::MatrixXd generated_mixture(int n) {
  std::mt19937 rng(2024);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::exponential_distribution<double> exponential(1.0);
  Eigen::MatrixXd s(n, kDimensions);
  for (int t = 0; t < n; ++t) {
    for (int j = 0; j < 7; ++j) {
      const double magnitude = exponential(rng);
      s(t, j) = uniform(rng) < 0 ? -magnitude : magnitude;
      s(t, 7 + j) = uniform(rng);
    }
    for (int j = 14; j < kDimensions; ++j) s(t, j) = exponential(rng) - 1.0;
  }
  s = s.rowwise() - s.colwise().mean();
  s = s.array().rowwise() / s.array().square().colwise().mean().sqrt();
  Eigen::MatrixXd a(kDimensions, kDimensions);
  for (int i = 0; i < a.size(); ++i) a.data()[i] = normal(rng);
  return (s * a.transpose()).rowwise() + Eigen::RowVectorXd::LinSpaced(kDimensions, -5.0, 5.0);
}

// The input for N samples: the shared file when EXVIS_BENCH_ICA_DIR is set (empty if it is
// missing), else the generated mixture.
Eigen::MatrixXd mixture(int n) {
  const auto dir = shared_input_dir();
  if (!dir) return generated_mixture(n);
  exvis::StatusOr<Eigen::MatrixXd> loaded =
      exvis::npy::read_matrix(*dir / ("ica_X_" + std::to_string(n) + ".npy"));
  return loaded.ok() ? *std::move(loaded) : Eigen::MatrixXd();
}

void run_fit(benchmark::State& state, const FastIcaOptions& options, bool single_thread,
             bool write_result) {
  const int n = static_cast<int>(state.range(0));
  const Eigen::MatrixXd x = mixture(n);
  if (x.rows() != n || x.cols() != kDimensions) {
    state.SkipWithError(
        ("no " + std::to_string(n) + " x 20 input in $EXVIS_BENCH_ICA_DIR").c_str());
    return;
  }
  tbb::task_arena arena(single_thread ? 1 : tbb::task_arena::automatic);
  exvis::StatusOr<exvis::ica::FastIcaResult> fit = exvis::invalid_input("not run");
  for (auto _ : state) {
    fit = arena.execute([&] { return exvis::ica::fast_ica(x, options); });
    if (!fit.ok()) {
      state.SkipWithError(fit.status().message().c_str());
      return;
    }
    benchmark::DoNotOptimize(fit->unmixing.data());
  }
  state.counters["ica_iterations"] = fit->iterations;
  state.counters["converged"] = fit->converged ? 1 : 0;
  if (write_result) {
    if (const auto dir = shared_input_dir()) {
      const exvis::RowMatrixXd w = fit->unmixing;
      const exvis::Status written =
          exvis::npy::write_matrix(*dir / ("exvis_W_" + std::to_string(n) + ".npy"), w);
      if (!written.ok()) state.SkipWithError(written.message().c_str());
    }
  }
}

// Parallel (symmetric) FastICA, logcosh, as scikit-learn's FastICA defaults.
void BM_FastIca(benchmark::State& state) { run_fit(state, {}, false, true); }
BENCHMARK(BM_FastIca)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FastIcaOneThread(benchmark::State& state) { run_fit(state, {}, true, false); }
BENCHMARK(BM_FastIcaOneThread)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_FastIcaExp(benchmark::State& state) {
  run_fit(state, {.contrast = IcaContrast::kExp}, false, false);
}
BENCHMARK(BM_FastIcaExp)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FastIcaCube(benchmark::State& state) {
  run_fit(state, {.contrast = IcaContrast::kCube}, false, false);
}
BENCHMARK(BM_FastIcaCube)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FastIcaDeflation(benchmark::State& state) {
  run_fit(state, {.algorithm = IcaAlgorithm::kDeflation}, false, false);
}
BENCHMARK(BM_FastIcaDeflation)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
