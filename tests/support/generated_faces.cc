// Generated faces with a known expression offset and time warp.
#include "tests/support/generated_faces.h"

#include <cmath>
#include <random>

namespace exvis::testing {

GeneratedFaces::GeneratedFaces() {
  std::mt19937 rng(11);
  std::normal_distribution<float> normal;
  mean = Eigen::RowVectorXf::NullaryExpr(kDims, [&] { return 10.0f * normal(rng); });
  speech_basis = Eigen::MatrixXf::NullaryExpr(3, kDims, [&] { return normal(rng); });
  expression_offset = Eigen::RowVectorXf::NullaryExpr(kDims, [&] { return 1.5f * normal(rng); });
}

Frames GeneratedFaces::take(int sentence, bool expressive, int frames) const {
  std::mt19937 rng(100 + 2 * sentence + expressive);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  const double tempo = expressive ? 0.8 : 1.0;  // expressive is slower: phase advances less
  Frames x(frames, kDims);
  for (int t = 0; t < frames; ++t) {
    const double u = tempo * t / 30.0;
    Eigen::Vector3f s(static_cast<float>(std::sin(2.1 * u + sentence)),
                      static_cast<float>(std::sin(3.7 * u + 0.5 * sentence) * std::cos(0.9 * u)),
                      static_cast<float>(std::cos(5.3 * u + 1.3 * sentence)));
    if (expressive) s(0) *= 1.6f;
    x.row(t) = mean + s.transpose() * speech_basis;
    if (expressive) x.row(t) += expression_offset;
    for (int d = 0; d < kDims; ++d) x(t, d) += noise(rng);
  }
  return x;
}

GeneratedCorpus::GeneratedCorpus(int sentences) {
  for (int i = 0; i < sentences; ++i) {
    neutral.push_back(faces.take(i, false, 120 + 10 * i));
    expressive.push_back(faces.take(i, true, 150 + 12 * i));
    names.push_back("sentence" + std::to_string(i));
  }
}

}  // namespace exvis::testing
