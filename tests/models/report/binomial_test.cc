// Exact binomial tests: the paper's forced-choice result, and the tails against direct sums.
#include "models/report/binomial.h"

#include <cmath>

#include <gtest/gtest.h>

namespace exvis::report {
namespace {

// P(X >= k) for X ~ Binomial(n, 1/2) by exact integer arithmetic on the counts (n <= 60).
double upper_tail_half(int k, int n) {
  long double total = 0, choose = 1;  // C(n, 0)
  for (int i = 0; i <= n; ++i) {
    if (i >= k) total += choose;
    choose = choose * (n - i) / (i + 1);
  }
  return static_cast<double>(total / std::pow(2.0L, n));
}

TEST(Binomial, PaperForcedChoiceOneAndTwoSided) {
  // 14 viewers x 8 pairs, 43 real takes picked out of 112 (paper sec. 6).
  StatusOr<BinomialTest> t = binomial_test(43, 112);
  ASSERT_TRUE(t.ok()) << t.status().message();
  EXPECT_NEAR(t->p_greater, 0.9948, 5e-5);    // the paper's "p > 0.3"
  EXPECT_NEAR(t->p_two_sided, 0.0178, 5e-5);  // significantly fewer real picks than chance
  // Symmetric null: the two-sided p is twice the smaller tail.
  EXPECT_NEAR(t->p_two_sided, 2 * t->p_less, 1e-12);
  EXPECT_NEAR(t->p_greater + t->p_less - binomial_pmf(43, 112, 0.5), 1.0, 1e-12);
}

TEST(Binomial, TailsMatchExactSums) {
  for (int n : {1, 5, 8, 17, 40, 60}) {
    for (int k = 0; k <= n; ++k) {
      StatusOr<BinomialTest> t = binomial_test(k, n);
      ASSERT_TRUE(t.ok());
      EXPECT_NEAR(t->p_greater, upper_tail_half(k, n), 1e-12) << k << " of " << n;
      EXPECT_NEAR(t->p_less, upper_tail_half(n - k, n), 1e-12) << k << " of " << n;
      const double smaller = std::min(t->p_greater, t->p_less);
      EXPECT_NEAR(t->p_two_sided, std::min(1.0, 2 * smaller), 1e-12) << k << " of " << n;
    }
  }
}

TEST(Binomial, AsymmetricChanceSumsOutcomesNoMoreLikely) {
  // n = 10, p = 0.3, k = 6: P(X=6) = 0.036757; outcomes no more likely: 0 and 6..10.
  StatusOr<BinomialTest> t = binomial_test(6, 10, 0.3);
  ASSERT_TRUE(t.ok());
  double expected = 0.0;
  for (int i = 0; i <= 10; ++i) {
    if (binomial_pmf(i, 10, 0.3) <= binomial_pmf(6, 10, 0.3)) expected += binomial_pmf(i, 10, 0.3);
  }
  EXPECT_NEAR(t->p_two_sided, expected, 1e-15);
  EXPECT_NEAR(binomial_pmf(0, 10, 0.3), std::pow(0.7, 10), 1e-15);
  EXPECT_LT(binomial_pmf(0, 10, 0.3), binomial_pmf(6, 10, 0.3));  // so 0 is counted
  EXPECT_NEAR(t->p_two_sided, binomial_pmf(0, 10, 0.3) + t->p_greater, 1e-15);
}

TEST(Binomial, RefusesImpossibleCounts) {
  EXPECT_FALSE(binomial_test(5, 4).ok());
  EXPECT_FALSE(binomial_test(-1, 4).ok());
  EXPECT_FALSE(binomial_test(0, 0).ok());
  StatusOr<BinomialTest> t = binomial_test(1, 2, 1.0);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("chance must be in (0, 1)"), std::string::npos);
}

}  // namespace
}  // namespace exvis::report
