#include "stipple/sampling/checks.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "stipple/sampling/random.hpp"

namespace stipple {
namespace {

std::vector<Sample> random_samples(Rng& rng, std::size_t n, Domain d, double r0, double r1) {
  std::vector<Sample> samples(n);
  for (auto& s : samples) {
    s = {rng.uniform() * d.width, rng.uniform() * d.height, r0 + rng.uniform() * (r1 - r0)};
  }
  return samples;
}

/// A triangular lattice of side a over a domain, plus points on the far border.
std::vector<Sample> triangular_lattice(Domain d, double a, double r) {
  std::vector<Sample> samples;
  const double h = a * std::sqrt(3.0) / 2;
  for (int row = 0; row * h <= d.height + h; ++row) {
    for (int col = -1; col * a <= d.width + a; ++col) {
      const double x = col * a + (row % 2) * a / 2, y = row * h;
      if (d.contains(x, y)) {
        samples.push_back({x, y, r});
      }
    }
  }
  return samples;
}

TEST(FindConflicts, AgreesWithBruteForce) {
  Rng rng(1);
  for (int trial = 0; trial < 40; ++trial) {
    const Domain d{5 + 20 * rng.uniform(), 5 + 20 * rng.uniform()};
    const double r0 = 0.1 + rng.uniform(), r1 = r0 * (1 + 5 * rng.uniform());
    const auto samples = random_samples(rng, 50 + rng.below(300), d, r0, r1);
    const auto fast = find_conflicts(samples);
    const auto slow = find_conflicts_brute_force(samples);
    ASSERT_EQ(fast, slow) << "trial " << trial;
    if (trial == 0) {
      EXPECT_FALSE(slow.empty());  // the comparison is not vacuous
    }
  }
}

TEST(FindConflicts, UsesTheSmallerDisk) {
  // 1.5 apart: inside the larger disk (2) but not the smaller (1): no conflict.
  std::vector<Sample> s{{0, 0, 1}, {1.5, 0, 2}};
  EXPECT_TRUE(find_conflicts(s).empty());
  s[1].x = 0.99;
  EXPECT_EQ(find_conflicts(s).size(), 1u);
  // Exactly r apart is allowed.
  std::vector<Sample> t{{0, 0, 1}, {1, 0, 1}};
  EXPECT_TRUE(find_conflicts(t).empty());
}

TEST(Coverage, EmptySampleLeavesTheCornersUncovered) {
  const auto report = uncovered_power_vertices({}, {3, 2});
  EXPECT_EQ(report.uncovered, 4u);
}

TEST(Coverage, OneDiskCoveringTheDomain) {
  std::vector<Sample> s{{1, 1, 1.5}};
  EXPECT_TRUE(uncovered_power_vertices(s, {2, 2}).covered());
  s[0].r = 1.41;  // the corners are sqrt 2 away
  const auto report = uncovered_power_vertices(s, {2, 2});
  EXPECT_EQ(report.uncovered, 4u);
}

TEST(Coverage, CollinearSamples) {
  // Dimension 1: the power bisectors are full lines crossing the top and bottom sides.
  std::vector<Sample> s{{0.5, 0.5, 0.75}, {1.5, 0.5, 0.75}, {2.5, 0.5, 0.75}};
  EXPECT_TRUE(uncovered_power_vertices(s, {3, 1}).covered());
  s[1].r = 0.6;  // the bisector crossings at y = 0 and y = 1 are now uncovered
  EXPECT_FALSE(uncovered_power_vertices(s, {3, 1}).covered());
  EXPECT_GT(uncovered_probe_points(s, {3, 1}, 300), 0u);
}

TEST(Coverage, TriangularLatticeAtTheLimitSpacing) {
  // Side sqrt(3) r: the circumradius is exactly r, so the lattice is covered only with r a
  // hair larger; the exact check must see both sides of that limit.
  const Domain d{20, 20};
  const double a = 1.0;
  const double circumradius = a / std::sqrt(3.0);
  EXPECT_TRUE(uncovered_power_vertices(triangular_lattice(d, a, circumradius * 1.001), d)
                  .covered());
  EXPECT_FALSE(uncovered_power_vertices(triangular_lattice(d, a, circumradius * 0.999), d)
                   .covered());
}

TEST(Coverage, HiddenPointsAreCounted) {
  // A small disk well inside the union of three large ones has an empty power cell.
  std::vector<Sample> s{{0, 0, 2}, {2, 0, 2}, {1, 2, 2}, {1, 0.6, 0.1}};
  const auto report = uncovered_power_vertices(s, {2, 2});
  EXPECT_EQ(report.hidden, 1u);
  EXPECT_TRUE(report.covered());
}

// Differential: the exact check against a dense probe grid on small random cases. The exact
// check may find holes the probes miss (holes smaller than the probe spacing), never the
// other way round, and on these sizes they agree on "covered or not" nearly always.
TEST(Coverage, AgreesWithDenseProbing) {
  Rng rng(3);
  int agreed = 0, holes = 0, total = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Domain d{2 + 4 * rng.uniform(), 2 + 4 * rng.uniform()};
    const double r0 = 0.4 + 0.4 * rng.uniform();
    const auto samples = random_samples(rng, 20 + rng.below(40), d, r0, r0 * 2);
    const bool exact = uncovered_power_vertices(samples, d).covered();
    const std::size_t probes = uncovered_probe_points(samples, d, 400);
    if (probes > 0) {
      ASSERT_FALSE(exact) << "probes found a hole the exact check missed";
    }
    agreed += (probes == 0) == exact;
    holes += !exact;
    ++total;
  }
  EXPECT_GT(holes, 20);               // both outcomes occur
  EXPECT_LT(holes, total - 20);
  EXPECT_GE(agreed, total * 95 / 100);
}

}  // namespace
}  // namespace stipple
