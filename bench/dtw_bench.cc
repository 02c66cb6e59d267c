// DTW speed: full path on n x n 5-dim random walks, with and without a band, and on .npy inputs
// shared with the peer timings of bench/peers/dtw.sh.
//
// BM_DtwFromFiles reads $EXVIS_BENCH_DTW_DIR/$EXVIS_BENCH_DTW_CASE_a.npy and _b.npy (rows =
// frames) and uses step weights from $EXVIS_BENCH_DTW_DIAGONAL_WEIGHT (default 1); it reports
// an error and does nothing when the variables are not set.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <random>
#include <string>

#include "base/npy.h"
#include "models/dtw/dtw.h"

namespace {

Eigen::MatrixXd random_walk(int n, int d, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd x(n, d);
  for (int k = 0; k < d; ++k) {
    double value = 0.0;
    for (int i = 0; i < n; ++i) x(i, k) = value += normal(rng);
  }
  return x;
}

void run_dtw(benchmark::State& state, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
             const exvis::dtw::DtwOptions& options) {
  double cost = 0.0;
  size_t path_length = 0;
  for (auto _ : state) {
    exvis::StatusOr<exvis::dtw::DtwResult> result = exvis::dtw::dtw(a, b, options);
    if (!result.ok()) {
      state.SkipWithError(result.status().message().c_str());
      return;
    }
    cost = result->cost;
    path_length = result->path.size();
    benchmark::DoNotOptimize(result->path.data());
  }
  state.counters["cost"] = cost;
  state.counters["path"] = static_cast<double>(path_length);
  state.counters["cells/s"] = benchmark::Counter(static_cast<double>(a.rows()) * b.rows(),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}

void BM_DtwFull(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Eigen::MatrixXd a = random_walk(n, 5, 1);
  const Eigen::MatrixXd b = random_walk(n, 5, 2);
  run_dtw(state, a, b, {});
}
BENCHMARK(BM_DtwFull)->Arg(300)->Arg(1000)->Arg(2000)->Arg(5000)->Unit(benchmark::kMillisecond);

void BM_DtwBand10(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Eigen::MatrixXd a = random_walk(n, 5, 1);
  const Eigen::MatrixXd b = random_walk(n, 5, 2);
  run_dtw(state, a, b, {.band = 0.1});
}
BENCHMARK(BM_DtwBand10)->Arg(5000)->Unit(benchmark::kMillisecond);

void BM_WarpFramesToReference(benchmark::State& state) {
  // A 600-frame expressive take of 68 landmarks (204 floats a frame) onto a 500-frame neutral.
  const Eigen::MatrixXd neutral = random_walk(500, 5, 3);
  const Eigen::MatrixXd expressive = random_walk(600, 5, 4);
  exvis::StatusOr<exvis::dtw::DtwResult> r = exvis::dtw::dtw(neutral, expressive, {.band = 0.2});
  if (!r.ok()) {
    state.SkipWithError(r.status().message().c_str());
    return;
  }
  const exvis::Frames take = exvis::Frames::Random(600, 204);
  for (auto _ : state) {
    exvis::Frames warped = exvis::dtw::warp_to_reference(r->path, take, 500);
    benchmark::DoNotOptimize(warped.data());
  }
}
BENCHMARK(BM_WarpFramesToReference)->Unit(benchmark::kMicrosecond);

void BM_DtwFromFiles(benchmark::State& state) {
  const char* dir = std::getenv("EXVIS_BENCH_DTW_DIR");
  const char* name = std::getenv("EXVIS_BENCH_DTW_CASE");
  if (dir == nullptr || name == nullptr) {
    state.SkipWithError(
        "set EXVIS_BENCH_DTW_DIR and EXVIS_BENCH_DTW_CASE (see bench/peers/dtw.sh)");
    return;
  }
  const std::string prefix = std::string(dir) + "/" + name;
  exvis::StatusOr<Eigen::MatrixXd> a = exvis::npy::read_matrix(prefix + "_a.npy");
  exvis::StatusOr<Eigen::MatrixXd> b = exvis::npy::read_matrix(prefix + "_b.npy");
  if (!a.ok() || !b.ok()) {
    state.SkipWithError((a.ok() ? b.status() : a.status()).message().c_str());
    return;
  }
  exvis::dtw::DtwOptions options;
  if (const char* w = std::getenv("EXVIS_BENCH_DTW_DIAGONAL_WEIGHT")) {
    options.diagonal_weight = std::strtod(w, nullptr);
  }
  run_dtw(state, *a, *b, options);
}
BENCHMARK(BM_DtwFromFiles)->Unit(benchmark::kMillisecond);

}  // namespace
