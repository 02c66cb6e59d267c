// PCA shape model speed: fitting 5,000 x 70,110 float frames (23,370 vertices) to 10
// components, with the peak memory the fit adds, and reconstruction x = mean + P b in frames/s
// beside the write bandwidth of the same reused buffers.
//
// Frames: $EXVIS_BENCH_PCA_INPUT (a float32 .npy, T x 3n, as bench/peers/pca.sh writes it for
// both exvis and scikit-learn), else generated here the same way: a mean face N(0, 10^2), 24
// modes with amplitudes 9 * 0.8^j (the first 5 carry 89 % of the variance, like the paper's
// meshes), N(0, 1) coefficients and N(0, 0.05^2) noise. With $EXVIS_BENCH_PCA_OUTPUT (a folder)
// the fit writes components.npy, explained_variance.npy and mean.npy there for the peer script
// to compare with scikit-learn's.
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include <tbb/parallel_for.h>

#include "base/npy.h"
#include "models/shape/shape_model.h"

namespace {

using exvis::Frames;
using exvis::shape::PcaOptions;

constexpr Eigen::Index kFrames = 5000;
constexpr Eigen::Index kDims = 70110;
constexpr int kComponents = 10;

// Peak resident memory of the process in bytes since the last reset_peak().
int64_t peak_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stoll(line.substr(6)) * 1024;
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return int64_t{usage.ru_maxrss} * 1024;
}

// Resets the peak to the current resident size (Linux: "5" to clear_refs); false if refused.
bool reset_peak() {
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
  clear.flush();
  return static_cast<bool>(clear);
}

// Reads a float32 C-order 2-D .npy straight into the frames (no second copy, so the peak
// memory of the process stays that of the data).
bool read_frames(const std::string& path, Frames& frames, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0) {
    error = path + ": not a .npy file";
    return false;
  }
  uint32_t header_size = 0;
  unsigned char size_bytes[4] = {0, 0, 0, 0};
  in.read(reinterpret_cast<char*>(size_bytes), magic[6] == 1 ? 2 : 4);
  header_size = size_bytes[0] | size_bytes[1] << 8 | size_bytes[2] << 16 | size_bytes[3] << 24;
  std::string header(header_size, '\0');
  in.read(header.data(), header_size);
  std::smatch shape;
  if (header.find("'<f4'") == std::string::npos ||
      header.find("'fortran_order': False") == std::string::npos ||
      !std::regex_search(header, shape, std::regex(R"(\(\s*(\d+)\s*,\s*(\d+)\s*\))"))) {
    error = path + ": expected a 2-D float32 C-order array, header " + header;
    return false;
  }
  frames.resize(std::stoll(shape[1]), std::stoll(shape[2]));
  if (!in.read(reinterpret_cast<char*>(frames.data()),
               static_cast<std::streamsize>(frames.size() * sizeof(float)))) {
    error = path + ": file ends before " + std::string(shape[0]) + " floats";
    return false;
  }
  return true;
}

// The benchmark frames (see the file comment), made once per process.
const Frames& bench_frames() {
  static const std::unique_ptr<Frames> frames = [] {
    auto x = std::make_unique<Frames>();
    if (const char* path = std::getenv("EXVIS_BENCH_PCA_INPUT")) {
      std::string error;
      if (!read_frames(path, *x, error)) {
        std::fprintf(stderr, "shape_bench: %s\n", error.c_str());
        std::exit(1);
      }
      return x;
    }
    constexpr int kModes = 24;
    std::mt19937_64 rng(2024);
    std::normal_distribution<float> normal;
    Eigen::RowVectorXf mean(kDims);
    for (float& v : mean) v = 10.0f * normal(rng);
    exvis::RowMatrixXf modes(kModes, kDims);
    for (int j = 0; j < kModes; ++j) {
      const float amplitude = 9.0f * std::pow(0.8f, static_cast<float>(j));
      for (Eigen::Index i = 0; i < kDims; ++i) modes(j, i) = amplitude * normal(rng);
    }
    x->resize(kFrames, kDims);
    tbb::parallel_for(Eigen::Index{0}, kFrames, [&](Eigen::Index t) {
      std::mt19937_64 frame_rng(static_cast<uint64_t>(t) + 1);
      std::normal_distribution<float> frame_normal;
      Eigen::RowVectorXf coefficients(kModes);
      for (float& c : coefficients) c = frame_normal(frame_rng);
      auto row = x->row(t);
      row.noalias() = coefficients * modes;
      row += mean;
      for (Eigen::Index i = 0; i < kDims; ++i) row(i) += 0.05f * frame_normal(frame_rng);
    });
    return x;
  }();
  return *frames;
}

void BM_PcaFit(benchmark::State& state) {
  const Frames& x = bench_frames();
  PcaOptions options;
  options.components = kComponents;
  exvis::shape::PcaFitInfo info;
  int64_t extra = 0;
  const bool peak_resets = reset_peak();
  for (auto _ : state) {
    state.PauseTiming();
    reset_peak();
    const int64_t before = peak_bytes();
    state.ResumeTiming();
    exvis::StatusOr<exvis::shape::ShapeModel> model = exvis::shape::fit_shape_model(x, options, &info);
    if (!model.ok()) {
      state.SkipWithError(model.status().message().c_str());
      return;
    }
    state.PauseTiming();
    extra = std::max(extra, peak_bytes() - before);
    if (const char* dir = std::getenv("EXVIS_BENCH_PCA_OUTPUT")) {
      const std::string d(dir);
      (void)exvis::npy::write_matrix(d + "/components.npy", model->components);
      (void)exvis::npy::write_matrix(
          d + "/explained_variance.npy",
          exvis::RowMatrixXd(model->explained_variance.transpose()));
      (void)exvis::npy::write_matrix(d + "/mean.npy", exvis::RowMatrixXf(model->mean.transpose()));
    }
    state.ResumeTiming();
  }
  const double data_bytes = static_cast<double>(x.size()) * sizeof(float);
  state.counters["frames"] = static_cast<double>(x.rows());
  state.counters["dims"] = static_cast<double>(x.cols());
  state.counters["passes"] = info.passes;
  state.counters["block"] = info.block_size;
  state.counters["residual"] = info.max_relative_residual;
  state.counters["float"] = info.single_precision ? 1 : 0;
  state.counters["extra_MB"] = static_cast<double>(extra) / (1 << 20);
  state.counters["peak_x_data"] = peak_resets ? (data_bytes + extra) / data_bytes : 0.0;
}
// One fit per repetition, best of three like the peers (bench/peers/pca_peers.py): the first
// fit after the frames are read also pays the first touch of their pages by the process, which
// on virtual machines costs more than the fit (measured: 2.2 s against 0.67 s).
BENCHMARK(BM_PcaFit)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ComputeStatistics("min", [](const std::vector<double>& v) {
      return *std::min_element(v.begin(), v.end());
    })
    ->UseRealTime();

// A model of the benchmark's size for the reconstruction timings: random unit components
// (the kernel does not care what they are).
const exvis::shape::ShapeModel& bench_model() {
  static const exvis::shape::ShapeModel model = [] {
    exvis::shape::ShapeModel m;
    std::mt19937_64 rng(7);
    std::normal_distribution<float> normal;
    m.mean.resize(kDims);
    for (float& v : m.mean) v = normal(rng);
    m.components.resize(kComponents, kDims);
    for (Eigen::Index i = 0; i < m.components.size(); ++i) m.components.data()[i] = normal(rng);
    m.components.rowwise().normalize();
    m.explained_variance = Eigen::VectorXd::Ones(kComponents);
    m.total_variance = kComponents;
    return m;
  }();
  return model;
}

// reconstruct() into a reused buffer of range(0) frames, called until 5,000 frames are done.
void BM_Reconstruct(benchmark::State& state) {
  const exvis::shape::ShapeModel& model = bench_model();
  const Eigen::Index block = state.range(0);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd b(kFrames, kComponents);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = normal(rng);
  Frames out = Frames::Zero(block, kDims);  // touched once, outside the timing
  for (auto _ : state) {
    for (Eigen::Index f0 = 0; f0 + block <= kFrames; f0 += block) {
      model.reconstruct(b.middleRows(f0, block), out);
      benchmark::ClobberMemory();
    }
  }
  const double frames = static_cast<double>(kFrames / block * block);
  state.SetItemsProcessed(static_cast<int64_t>(frames) * state.iterations());
  state.SetBytesProcessed(static_cast<int64_t>(frames * kDims * sizeof(float)) *
                          state.iterations());
  state.counters["frames/s"] =
      benchmark::Counter(frames, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Reconstruct)->Arg(8)->Arg(16)->Arg(kFrames)->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The allocating overload: a fresh T x 3n buffer every call (first-touch page faults).
void BM_ReconstructFreshBuffer(benchmark::State& state) {
  const exvis::shape::ShapeModel& model = bench_model();
  const Eigen::Index frames = state.range(0);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Ones(frames, kComponents);
  for (auto _ : state) {
    Frames out = model.reconstruct(b);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frames),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ReconstructFreshBuffer)->Arg(500)->Unit(benchmark::kMillisecond)->UseRealTime();

// The write bound: memset of the same reused buffers, two threads, in frames/s.
void BM_WriteBandwidth(benchmark::State& state) {
  const Eigen::Index block = state.range(0);
  Frames out = Frames::Zero(block, kDims);
  const Eigen::Index rows_per_call = block;
  for (auto _ : state) {
    for (Eigen::Index f0 = 0; f0 + block <= kFrames; f0 += block) {
      tbb::parallel_for(Eigen::Index{0}, rows_per_call, [&](Eigen::Index r) {
        std::memset(out.row(r).data(), static_cast<int>(f0 & 1), kDims * sizeof(float));
      });
      benchmark::ClobberMemory();
    }
  }
  const double frames = static_cast<double>(kFrames / block * block);
  state.SetBytesProcessed(static_cast<int64_t>(frames * kDims * sizeof(float)) *
                          state.iterations());
  state.counters["frames/s"] =
      benchmark::Counter(frames, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_WriteBandwidth)->Arg(8)->Arg(16)->Arg(kFrames)->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Project(benchmark::State& state) {
  const exvis::shape::ShapeModel& model = bench_model();
  const Frames& x = bench_frames();
  for (auto _ : state) {
    Eigen::MatrixXd b = model.project(x);
    benchmark::DoNotOptimize(b.data());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(x.rows()),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Project)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
