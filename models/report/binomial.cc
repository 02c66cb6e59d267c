// Exact binomial tests.
#include "models/report/binomial.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace exvis::report {

double binomial_pmf(int k, int n, double p) {
  if (k < 0 || k > n) return 0.0;
  if (p <= 0.0) return k == 0 ? 1.0 : 0.0;
  if (p >= 1.0) return k == n ? 1.0 : 0.0;
  const double log_choose = std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
  return std::exp(log_choose + k * std::log(p) + (n - k) * std::log1p(-p));
}

StatusOr<BinomialTest> binomial_test(int successes, int trials, double chance) {
  if (trials < 1) return invalid_input("binomial test: trials must be at least 1, got " + std::to_string(trials));
  if (successes < 0 || successes > trials) {
    return invalid_input("binomial test: successes must be in [0, " + std::to_string(trials) +
                         "], got " + std::to_string(successes));
  }
  if (!(chance > 0.0 && chance < 1.0)) {
    return invalid_input("binomial test: chance must be in (0, 1), got " + std::to_string(chance));
  }
  BinomialTest t;
  t.successes = successes;
  t.trials = trials;
  t.chance = chance;
  double greater = 0.0, less = 0.0, two = 0.0;
  const double observed = binomial_pmf(successes, trials, chance);
  // Outcomes as likely as the observed one up to rounding count as "no more likely" (R uses the
  // same relative tolerance), so symmetric cases give exactly twice the one-sided tail.
  const double bound = observed * (1.0 + 1e-7);
  for (int i = 0; i <= trials; ++i) {
    const double pi = binomial_pmf(i, trials, chance);
    if (i >= successes) greater += pi;
    if (i <= successes) less += pi;
    if (pi <= bound) two += pi;
  }
  t.p_greater = std::min(1.0, greater);
  t.p_less = std::min(1.0, less);
  t.p_two_sided = std::min(1.0, two);
  return t;
}

}  // namespace exvis::report
