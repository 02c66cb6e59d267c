// Distribution and speech measures for evaluating expression transforms.
#include "models/expression/metrics.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace exvis::expression {
namespace {

std::vector<double> sorted(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::vector<double> out(v.data(), v.data() + v.size());
  if (v.innerStride() != 1) {
    for (Eigen::Index i = 0; i < v.size(); ++i) out[static_cast<size_t>(i)] = v(i);
  }
  std::sort(out.begin(), out.end());
  return out;
}

double sorted_quantile(const std::vector<double>& s, double q) {
  const double pos = q * static_cast<double>(s.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, s.size() - 1);
  const double frac = pos - static_cast<double>(lo);
  return s[lo] + frac * (s[hi] - s[lo]);
}

}  // namespace

double quantile(const Eigen::Ref<const Eigen::VectorXd>& values, double q) {
  return sorted_quantile(sorted(values), q);
}

double wasserstein_1d(const Eigen::Ref<const Eigen::VectorXd>& a,
                      const Eigen::Ref<const Eigen::VectorXd>& b) {
  const std::vector<double> sa = sorted(a);
  const std::vector<double> sb = sorted(b);
  const double na = static_cast<double>(sa.size());
  const double nb = static_cast<double>(sb.size());
  // Sweep the merged support; between consecutive points both CDFs are constant.
  size_t i = 0, j = 0;
  double x = std::min(sa.front(), sb.front());
  double total = 0.0;
  while (i < sa.size() || j < sb.size()) {
    double next;
    if (j >= sb.size() || (i < sa.size() && sa[i] <= sb[j])) {
      next = sa[i];
    } else {
      next = sb[j];
    }
    total += std::abs(static_cast<double>(i) / na - static_cast<double>(j) / nb) * (next - x);
    x = next;
    while (i < sa.size() && sa[i] == x) ++i;
    while (j < sb.size() && sb[j] == x) ++j;
  }
  return total;
}

double in_range_share(const Eigen::Ref<const Eigen::VectorXd>& values,
                      const Eigen::Ref<const Eigen::VectorXd>& reference, double lo, double hi) {
  const std::vector<double> s = sorted(reference);
  const double low = sorted_quantile(s, lo);
  const double high = sorted_quantile(s, hi);
  long inside = 0;
  for (Eigen::Index t = 0; t < values.size(); ++t) inside += (values(t) >= low && values(t) <= high);
  return static_cast<double>(inside) / static_cast<double>(values.size());
}

double pearson(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b) {
  const Eigen::ArrayXd da = a.array() - a.mean();
  const Eigen::ArrayXd db = b.array() - b.mean();
  const double denom = std::sqrt((da * da).sum() * (db * db).sum());
  return denom > 0.0 ? (da * db).sum() / denom : 0.0;
}

Eigen::VectorXd point_distance(const Eigen::Ref<const Frames>& frames, int p, int q) {
  Eigen::VectorXd d(frames.rows());
  for (Eigen::Index t = 0; t < frames.rows(); ++t) {
    const Eigen::Vector3f delta = frames.row(t).segment<3>(3 * p) - frames.row(t).segment<3>(3 * q);
    d(t) = delta.norm();
  }
  return d;
}

}  // namespace exvis::expression
