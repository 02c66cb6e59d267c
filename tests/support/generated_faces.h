// Generated "faces" with a known expression for model tests: speech = 3 smooth sources through a
// fixed basis; the expression adds a fixed offset and a 1.6x gain on the first speech source;
// the expressive take is slower (a known time warp). Different sentences = different phases.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "base/npy.h"

namespace exvis::testing {

struct GeneratedFaces {
  static constexpr int kPoints = 20;
  static constexpr int kDims = 3 * kPoints;
  Eigen::RowVectorXf mean;
  Eigen::MatrixXf speech_basis;          // 3 x kDims
  Eigen::RowVectorXf expression_offset;  // kDims

  GeneratedFaces();  // fixed seed: always the same faces
  Frames take(int sentence, bool expressive, int frames) const;
};

// Takes of `sentences` sentences: neutral 120 + 10 i frames, expressive 150 + 12 i frames.
struct GeneratedCorpus {
  GeneratedFaces faces;
  std::vector<Frames> neutral, expressive;
  std::vector<std::string> names;
  explicit GeneratedCorpus(int sentences);
};

}  // namespace exvis::testing
