// Energy signatures, weights and the paper's eq. 8.
#include "models/expression/signature.h"

#include <cmath>
#include <string>

namespace exvis::expression {
namespace {

Status check_sources(const Eigen::Ref<const Eigen::MatrixXd>& s) {
  if (s.rows() == 0 || s.cols() == 0) {
    return invalid_input("empty sources (" + std::to_string(s.rows()) + " frames x " +
                         std::to_string(s.cols()) + " components)");
  }
  for (Eigen::Index t = 0; t < s.rows(); ++t) {
    for (Eigen::Index j = 0; j < s.cols(); ++j) {
      if (!std::isfinite(s(t, j))) {
        return numerical_error("non-finite source value at frame " + std::to_string(t) +
                               ", component " + std::to_string(j));
      }
    }
  }
  return ok_status();
}

}  // namespace

StatusOr<Signature> signature(const Eigen::Ref<const Eigen::MatrixXd>& sources) {
  if (Status s = check_sources(sources); !s.ok()) return s;
  Signature sig;
  sig.frames = sources.rows();
  sig.energy = sources.cwiseAbs().colwise().mean().transpose();
  sig.amplitude = sources.colwise().mean().transpose();
  return sig;
}

StatusOr<Signature> pooled_signature(const std::vector<Eigen::MatrixXd>& sources) {
  if (sources.empty()) return invalid_input("no utterances to pool a signature over");
  const Eigen::Index k = sources.front().cols();
  Eigen::VectorXd energy = Eigen::VectorXd::Zero(k);
  Eigen::VectorXd amplitude = Eigen::VectorXd::Zero(k);
  long frames = 0;
  for (size_t i = 0; i < sources.size(); ++i) {
    if (sources[i].cols() != k) {
      return invalid_input("utterance " + std::to_string(i) + " has " +
                           std::to_string(sources[i].cols()) + " components, expected " +
                           std::to_string(k));
    }
    if (Status s = check_sources(sources[i]); !s.ok()) {
      return s.with_context("utterance " + std::to_string(i));
    }
    energy += sources[i].cwiseAbs().colwise().sum().transpose();
    amplitude += sources[i].colwise().sum().transpose();
    frames += sources[i].rows();
  }
  Signature sig;
  sig.frames = frames;
  sig.energy = energy / static_cast<double>(frames);
  sig.amplitude = amplitude / static_cast<double>(frames);
  return sig;
}

StatusOr<Eigen::VectorXd> energy_weights(const Signature& neutral, const Signature& expressive,
                                         double relative_floor) {
  const Eigen::Index k = neutral.energy.size();
  if (expressive.energy.size() != k) {
    return invalid_input("neutral signature has " + std::to_string(k) +
                         " components, expressive has " +
                         std::to_string(expressive.energy.size()));
  }
  const double floor = relative_floor * (k > 0 ? neutral.energy.maxCoeff() : 0.0);
  Eigen::VectorXd w(k);
  for (Eigen::Index j = 0; j < k; ++j) {
    const double en = neutral.energy(j);
    if (!(en > floor) || en <= 0.0) {
      return numerical_error("component " + std::to_string(j) +
                             " has zero neutral energy (mean |s| = " + std::to_string(en) +
                             " over " + std::to_string(neutral.frames) +
                             " frames): the energy weight e_e/e_n is undefined");
    }
    w(j) = expressive.energy(j) / en;
  }
  return w;
}

std::vector<bool> sign_flips(const Signature& neutral, const Signature& expressive) {
  std::vector<bool> flips(static_cast<size_t>(neutral.amplitude.size()));
  for (Eigen::Index j = 0; j < neutral.amplitude.size(); ++j) {
    const bool neutral_positive = neutral.amplitude(j) >= 0.0;
    const bool expressive_positive = expressive.amplitude(j) >= 0.0;
    flips[static_cast<size_t>(j)] = neutral_positive != expressive_positive;
  }
  return flips;
}

Eigen::MatrixXd paper_transform(const Eigen::Ref<const Eigen::MatrixXd>& sources,
                                const Eigen::Ref<const Eigen::VectorXd>& weights,
                                const std::vector<bool>& flips) {
  Eigen::MatrixXd u(sources.rows(), sources.cols());
  for (Eigen::Index j = 0; j < sources.cols(); ++j) {
    if (flips[static_cast<size_t>(j)]) {
      const double mu = sources.col(j).mean();
      u.col(j) = (-weights(j) * (sources.col(j).array() - mu) + mu).matrix();
    } else {
      u.col(j) = weights(j) * sources.col(j);
    }
  }
  return u;
}

}  // namespace exvis::expression
