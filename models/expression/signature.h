// Energy signatures and the paper's per-component transform: paper eq. 5-8.
//
// Sources are T x k (row = frame, column = independent component j). Energies and amplitudes are
// per-frame means, e_j = (1/T) sum_t |s_j(t)| and a_j = (1/T) sum_t s_j(t): the paper's sums
// (eq. 5, 6) divided by the frame count, so that utterances of different length count by their
// frames and a pooled signature over several utterances is sum over all frames / all frames.
// The weights w_j = e_e,j / e_n,j (eq. 7) are the same either way when the pairs are DTW-aligned
// to equal length.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "base/status.h"

namespace exvis::expression {

struct Signature {
  Eigen::VectorXd energy;     // k, per-frame mean of |s_j|   (paper eq. 5 / T)
  Eigen::VectorXd amplitude;  // k, per-frame mean of s_j     (paper eq. 6 / T)
  long frames = 0;            // frames the means are taken over
};

// Signature of one utterance's sources (T x k). Error on an empty or non-finite input.
StatusOr<Signature> signature(const Eigen::Ref<const Eigen::MatrixXd>& sources);

// Pooled signature of several utterances: every frame counts once.
StatusOr<Signature> pooled_signature(const std::vector<Eigen::MatrixXd>& sources);

// w_j = e_e,j / e_n,j (eq. 7). A component whose neutral energy is zero or below
// relative_floor * max_j e_n,j is an error naming the component.
StatusOr<Eigen::VectorXd> energy_weights(const Signature& neutral, const Signature& expressive,
                                         double relative_floor = 1e-9);

// True where sgn(a_e,j) != sgn(a_n,j): eq. 8's second branch. sgn(0) counts as +1.
std::vector<bool> sign_flips(const Signature& neutral, const Signature& expressive);

// Paper eq. 8 on a novel utterance's sources s (T x k):
//   u_j(t) = w_j s_j(t)                          if sgn(a_e,j) = sgn(a_n,j)
//   u_j(t) = -w_j (s_j(t) - mu_j) + mu_j         otherwise, mu_j = mean of s_j over the utterance.
Eigen::MatrixXd paper_transform(const Eigen::Ref<const Eigen::MatrixXd>& sources,
                                const Eigen::Ref<const Eigen::VectorXd>& weights,
                                const std::vector<bool>& flips);

}  // namespace exvis::expression
