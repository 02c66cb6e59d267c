// Exact binomial tests for forced-choice experiments (paper sec. 6: 43 of 112 correct).
//
// A viewer who cannot tell the real take from the transformed one picks the real one with
// probability 0.5. With k real picks out of n:
//   p_greater  = P(X >= k): one-sided, "viewers pick the real take more often than chance"
//                (the paper's test: 43 of 112 gives 0.9948, its "p > 0.3");
//   p_less     = P(X <= k): one-sided the other way;
//   p_two_sided = sum of P(X = i) over every i no more likely than k (R's binom.test, SciPy's
//                binomtest): 43 of 112 gives 0.0178, i.e. viewers took the transformed take for
//                the real one significantly often.
#pragma once

#include "base/status.h"

namespace exvis::report {

struct BinomialTest {
  int successes = 0;
  int trials = 0;
  double chance = 0.5;      // success probability under the null hypothesis
  double p_greater = 1.0;   // P(X >= successes)
  double p_less = 1.0;      // P(X <= successes)
  double p_two_sided = 1.0;
};

// P(X = k) for X ~ Binomial(n, p), computed in log space (exact to double rounding for any n).
double binomial_pmf(int k, int n, double p);

// invalid_input unless 0 <= successes <= trials, trials >= 1 and 0 < chance < 1.
StatusOr<BinomialTest> binomial_test(int successes, int trials, double chance = 0.5);

}  // namespace exvis::report
