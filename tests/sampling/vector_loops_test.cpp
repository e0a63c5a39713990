// The grid sifter's vector loops (sampling/src/sift_vector_loops.hpp) against their scalar
// references, on the same data: random points, many of them at the loops' thresholds, where a
// difference in the last bit would change an answer. Crossings must agree to the bit.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "../../sampling/src/sift_vector_loops.hpp"
#include "stipple/sampling/random.hpp"

namespace stipple::sift_detail {
namespace {

// Points in [-4, 4]^2, a third of them exactly 2 (in floats: sqrt(apart)) from a centre.
float coordinate(Rng& rng) {
  return static_cast<float>(8 * rng.uniform() - 4);
}

TEST(VectorLoops, CrossingsAgreeToTheBit) {
  Rng rng(7);
  std::vector<double> X(64), Y(64);
  std::size_t tested = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    for (std::size_t i = 0; i < X.size(); ++i) {
      X[i] = 6 * rng.uniform() - 3;
      Y[i] = 6 * rng.uniform() - 3;
    }
    const double r2 = trial % 2 ? 1.0 : 0.3 + rng.uniform();
    const std::size_t a0 = rng.below(64), b0 = rng.below(64), a1 = rng.below(64),
                      b1 = rng.below(64);
    const Crossings v = crossings_of(X.data(), Y.data(), a0, b0, a1, b1, r2);
    const Crossings s = crossings_scalar(X.data(), Y.data(), a0, b0, a1, b1, r2);
    // NaN where a pair is one point: compare the bits, not the values.
    EXPECT_EQ(std::memcmp(&v, &s, sizeof v), 0) << "trial " << trial;
    ++tested;
  }
  EXPECT_EQ(tested, 20000u);
}

TEST(VectorLoops, FarAndApartAgreeAtTheThreshold) {
  constexpr int kSlots = 12;
  Rng rng(11);
  std::size_t far_answers = 0, apart_answers = 0;
  for (int trial = 0; trial < 50000; ++trial) {
    alignas(16) float ux[kSlots] = {}, uy[kSlots] = {}, vx[kSlots] = {}, vy[kSlots] = {};
    const float apart = 4 * (1 + 1e-5f);
    const float dx = coordinate(rng), dy = coordinate(rng);
    const std::size_t u_count = rng.below(kSlots + 1), v_count = rng.below(kSlots + 1);
    for (int i = 0; i < kSlots; ++i) {
      ux[i] = coordinate(rng);
      uy[i] = coordinate(rng);
      vx[i] = coordinate(rng);
      vy[i] = coordinate(rng);
      if (rng.below(3) == 0) {
        // On the threshold circle about (dx, dy), up to the floats' rounding.
        const double angle = 6.283185307179586 * rng.uniform();
        const double radius = std::sqrt(double(apart));
        ux[i] = static_cast<float>(dx + radius * std::cos(angle));
        uy[i] = static_cast<float>(dy + radius * std::sin(angle));
      }
    }
    const bool far = any_far<kSlots>(ux, uy, u_count, dx, dy, apart);
    EXPECT_EQ(far, any_far_scalar(ux, uy, u_count, dx, dy, apart)) << "trial " << trial;
    const bool apart_v = any_apart<kSlots>(ux, uy, u_count, vx, vy, v_count, dx, dy, apart);
    EXPECT_EQ(apart_v, any_apart_scalar(ux, uy, u_count, vx, vy, v_count, dx, dy, apart))
        << "trial " << trial;
    far_answers += far;
    apart_answers += apart_v;
  }
  // Both answers occur often: the data test the threshold, not one side of it.
  EXPECT_GT(far_answers, 10000u);
  EXPECT_LT(far_answers, 49000u);
  EXPECT_GT(apart_answers, 10000u);
  EXPECT_LT(apart_answers, 49000u);
}

TEST(VectorLoops, PairsApartAgree) {
  Rng rng(13);
  std::size_t yes = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const std::size_t count = rng.below(20);
    // count corners, p's and q's centres, and one entry of padding (a copy of p's).
    std::vector<double> cx(count + 3), cy(count + 3);
    const double spread = 0.5 + 1.5 * rng.uniform();
    for (std::size_t i = 0; i < count + 2; ++i) {
      cx[i] = spread * (2 * rng.uniform() - 1);
      cy[i] = spread * (2 * rng.uniform() - 1);
    }
    cx[count + 2] = cx[count];
    cy[count + 2] = cy[count];
    const double reach2 = 4 * (1 - 1e-9);
    const bool v = pairs_apart(cx.data(), cy.data(), count, reach2);
    EXPECT_EQ(v, pairs_apart_scalar(cx.data(), cy.data(), count, reach2)) << "trial " << trial;
    yes += v;
  }
  EXPECT_GT(yes, 2000u);
  EXPECT_LT(yes, 18000u);
}

TEST(VectorLoops, ForEachStepVisitsAFixedCountOrAll) {
  std::vector<std::size_t> seen;
  for_each_step<2, 8>(3, [&](std::size_t i) { seen.push_back(i); });
  EXPECT_EQ(seen, (std::vector<std::size_t>{0, 2, 4, 6}));
  seen.clear();
  for_each_step<4, 8>(13, [&](std::size_t i) { seen.push_back(i); });
  EXPECT_EQ(seen, (std::vector<std::size_t>{0, 4, 8, 12}));
}

}  // namespace
}  // namespace stipple::sift_detail
