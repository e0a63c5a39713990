// check.hpp: CHECK* abort with the failed condition and the operands' values; DCHECK* do the
// same without NDEBUG (the debug preset) and evaluate nothing with it (release).

#include "stipple/sampling/check.hpp"

#include <gtest/gtest.h>

namespace stipple {
namespace {

TEST(CheckDeathTest, CheckAbortsWithTheConditionAndValues) {
  const int n = 3;
  EXPECT_DEATH(CHECK(n > 4), "CHECK failed: n > 4");
  EXPECT_DEATH(CHECK_LT(n, 2), "n < 2 \\(3 vs 2\\)");
  EXPECT_DEATH(CHECK_EQ(0.5, 0.25 * n), "0.5 vs 0.75");
  CHECK(n == 3);
  CHECK_GE(n, 3);
}

TEST(CheckDeathTest, CheckEvaluatesEachOperandOnce) {
  int calls = 0;
  auto next = [&] { return ++calls; };
  CHECK_EQ(next(), 1);
  EXPECT_EQ(calls, 1);
}

TEST(CheckDeathTest, DcheckFollowsNdebug) {
  int evaluated = 0;
  auto touch = [&] {
    ++evaluated;
    return true;
  };
  DCHECK(touch());
#ifdef NDEBUG
  EXPECT_EQ(evaluated, 0);
  EXPECT_EQ(STIPPLE_DCHECK_IS_ON, 0);
  DCHECK_LT(2, 1);  // not evaluated: no abort
#else
  EXPECT_EQ(evaluated, 1);
  EXPECT_EQ(STIPPLE_DCHECK_IS_ON, 1);
  EXPECT_DEATH(DCHECK_LT(2, 1), "2 < 1");
#endif
}

}  // namespace
}  // namespace stipple
