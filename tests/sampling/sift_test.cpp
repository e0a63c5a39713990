// One test per guarantee of sift.hpp, on every fixture of the sampling property tests, plus
// small cases whose answer is known.

#include "stipple/sampling/sift.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "sampling_fixtures.hpp"
#include "stipple/sampling/checks.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"

namespace stipple {
namespace {

using test::FieldCase;

std::vector<FieldCase> all_cases() {
  std::vector<FieldCase> cases = test::constant_cases();
  for (FieldCase& c : test::variable_cases()) cases.push_back(std::move(c));
  return cases;
}

const PairOrder kOrders[] = {PairOrder::random, PairOrder::shortest_first, PairOrder::sweep};

// Sifts the MPS of every fixture with several seeds, orders and placements and checks every
// property exactly.
TEST(Sift, EveryFixtureStaysConflictFreeMaximalInsideAndValid) {
  for (const FieldCase& c : all_cases()) {
    const Domain domain = c.field->domain();
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      MpsOptions mps;
      mps.seed = seed;
      const std::vector<Sample> input = maximal_poisson_disk_sample(*c.field, mps);
      ASSERT_TRUE(find_conflicts(input).empty()) << c.name;
      ASSERT_TRUE(uncovered_power_vertices(input, domain).covered()) << c.name;

      SiftOptions options;
      options.seed = seed * 7;
      options.order = kOrders[seed % 3];
      options.placement = seed % 2 ? Placement::uniform : Placement::max_slack;
      options.validate_triangulation = true;
      SiftStats stats;
      const std::vector<Sample> out = sift(input, *c.field, options, &stats);
      SCOPED_TRACE(c.name + " seed " + std::to_string(seed));

      EXPECT_TRUE(stats.triangulation_valid);
      EXPECT_LE(out.size(), input.size());
      EXPECT_EQ(stats.points_in, input.size());
      EXPECT_EQ(stats.points_out, out.size());
      EXPECT_EQ(input.size() - out.size(),
                stats.pairs_replaced + 2 * stats.pairs_removed + stats.hidden_dropped);
      EXPECT_LE(stats.pairs_replaced, stats.pairs_tried);
      const auto conflicts = find_conflicts(out);
      EXPECT_TRUE(conflicts.empty()) << conflicts.size() << " conflicts";
      const CoverageReport coverage = uncovered_power_vertices(out, domain);
      EXPECT_TRUE(coverage.covered())
          << coverage.uncovered << " uncovered power vertices, e.g. ("
          << (coverage.examples.empty() ? 0 : coverage.examples[0].x) << ", "
          << (coverage.examples.empty() ? 0 : coverage.examples[0].y) << ")";
      for (const Sample& s : out) {
        ASSERT_TRUE(domain.contains(s.x, s.y)) << s.x << ", " << s.y;
      }
    }
  }
}

TEST(Sift, ReducesUniformMpsByAQuarter) {
  ConstantSizing field(Domain{60, 60}, 1);
  const std::vector<Sample> input = maximal_poisson_disk_sample(field, {});
  SiftStats stats;
  const std::vector<Sample> out = sift(input, field, {}, &stats);
  // The paper reports 27% fewer interior points; a square with its border does a bit worse.
  EXPECT_LT(double(out.size()), 0.8 * double(input.size()));
  EXPECT_GT(stats.pairs_replaced, 0u);
}

// The early rejection of pairs (two void corners 2 r_max apart) must only drop pairs that
// cannot be replaced: rejecting too much shows as a denser result. Interior density of the
// sweep order is about 0.514 (bench_sift density), against 0.70 for the MPS; 0.53 leaves room
// for a small square and one seed, not for a lost fraction of the replacements.
TEST(Sift, SweepReachesThePapersInteriorDensity) {
  const double side = 100, r = 1, margin = 4;
  ConstantSizing field(Domain{side, side}, r);
  const std::vector<Sample> input = maximal_poisson_disk_sample(field, {});
  const std::vector<Sample> out = sift(input, field);
  std::size_t interior = 0;
  for (const Sample& s : out) {
    interior += s.x > margin && s.y > margin && s.x < side - margin && s.y < side - margin;
  }
  const double density = double(interior) * r * r / ((side - 2 * margin) * (side - 2 * margin));
  EXPECT_LT(density, 0.53);
  EXPECT_GT(density, 0.45);  // the limit is 0.385; far below 0.51 would mean a broken count
}

TEST(Sift, NewPointsHaveTheFieldsRadiusAndSurvivorsKeepTheirs) {
  for (const FieldCase& c : test::variable_cases()) {
    const std::vector<Sample> input = maximal_poisson_disk_sample(*c.field, {});
    const std::vector<Sample> out = sift(input, *c.field);
    // Survivors first, unchanged and in input order (a subsequence of the input) ...
    std::size_t j = 0, survivors = 0;
    for (const Sample& s : out) {
      while (j < input.size() && !(input[j].x == s.x && input[j].y == s.y && input[j].r == s.r)) {
        ++j;
      }
      if (j == input.size()) break;
      ++survivors;
      ++j;
    }
    EXPECT_LT(survivors, out.size()) << c.name << ": nothing was replaced";
    // ... then the new points, each with the field's radius at its position.
    for (std::size_t i = survivors; i < out.size(); ++i) {
      EXPECT_EQ(out[i].r, c.field->radius(out[i].x, out[i].y)) << c.name;
    }
  }
}

// The grid path rejects most pairs early, from corners of the samples' voids it caches and
// keeps up to date, computed in its own way (in part in floats, with margins): exact only if
// every such rejection is one the full test makes before it draws a random number. Then the
// output is bit for bit the same with them and without.
TEST(Sift, GridEarlyRejectionsChangeNothing) {
  std::vector<FieldCase> cases = test::constant_cases();
  cases.push_back({"square_60", std::make_shared<ConstantSizing>(Domain{60, 60}, 1.0)});
  cases.push_back({"wide_r0.37", std::make_shared<ConstantSizing>(Domain{31, 12.5}, 0.37)});
  std::size_t replaced = 0;
  for (const FieldCase& c : cases) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      MpsOptions mps;
      mps.seed = seed;
      const std::vector<Sample> input = maximal_poisson_disk_sample(*c.field, mps);
      SiftOptions options;
      options.seed = seed * 11;
      options.placement = seed % 2 ? Placement::uniform : Placement::max_slack;
      SiftStats with, without;
      const std::vector<Sample> a = sift(input, *c.field, options, &with);
      options.early_rejections = false;
      const std::vector<Sample> b = sift(input, *c.field, options, &without);
      SCOPED_TRACE(c.name + " seed " + std::to_string(seed));
      EXPECT_EQ(with.method, SiftMethod::grid);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a[i].x, b[i].x) << i;
        ASSERT_EQ(a[i].y, b[i].y) << i;
      }
      EXPECT_EQ(with.pairs_tried, without.pairs_tried);
      EXPECT_EQ(with.pairs_replaced, without.pairs_replaced);
      EXPECT_EQ(with.passes, without.passes);
      replaced += with.pairs_replaced;
    }
  }
  EXPECT_GT(replaced, 2000u);  // the comparison had something to compare
}

// The grid path's accelerators are measured, not claimed. On a 200 x 200 square (seed 1):
// 40.5% of the private-corner lookups find the corners cached, 64.9% of the neighbour lookups
// find remembered lists (bench_sift speed prints both at 1M points).
TEST(Sift, GridAcceleratorsKeepTheirHitRates) {
  ConstantSizing field(Domain{200, 200}, 1.0);
  const std::vector<Sample> input = maximal_poisson_disk_sample(field, {});
  SiftStats stats;
  sift(input, field, {}, &stats);
  ASSERT_EQ(stats.method, SiftMethod::grid);
  ASSERT_GT(stats.corner_cache_lookups, input.size());
  ASSERT_GT(stats.neighbour_list_lookups, input.size());
  const double corner_rate = double(stats.corner_cache_hits) / double(stats.corner_cache_lookups);
  const double list_rate = double(stats.neighbour_list_hits) / double(stats.neighbour_list_lookups);
  EXPECT_GT(corner_rate, 0.35);
  EXPECT_GT(list_rate, 0.6);
  std::printf("private-corner cache hits %.1f%%, neighbour lists %.1f%%\n", 100 * corner_rate,
              100 * list_rate);
}

TEST(Sift, SameInputAndSeedSameOutputOtherSeedOtherOutput) {
  const auto field = test::variable_cases()[3].field;
  const std::vector<Sample> input = maximal_poisson_disk_sample(*field, {});
  SiftOptions options;
  options.seed = 42;
  const std::vector<Sample> a = sift(input, *field, options);
  const std::vector<Sample> b = sift(input, *field, options);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].y, b[i].y);
    EXPECT_EQ(a[i].r, b[i].r);
  }
  options.seed = 43;
  const std::vector<Sample> c = sift(input, *field, options);
  bool differs = c.size() != a.size();
  for (std::size_t i = 0; !differs && i < a.size(); ++i) differs = a[i].x != c[i].x;
  EXPECT_TRUE(differs);
}

// Two disks of radius 0.8 cover the unit square; one disk near the center covers it alone.
TEST(Sift, TwoOverlappingDisksBecomeOne) {
  ConstantSizing field(Domain{1, 1}, 0.8);
  const std::vector<Sample> input = {{0.1, 0.5, 0.8}, {0.9, 0.5, 0.8}};
  ASSERT_TRUE(find_conflicts(input).empty());
  ASSERT_TRUE(uncovered_power_vertices(input, field.domain()).covered());
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SiftOptions options;
    options.seed = seed;
    SiftStats stats;
    const std::vector<Sample> out = sift(input, field, options, &stats);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(stats.pairs_replaced, 1u);
    // o covers the four corners strictly.
    for (double x : {0.0, 1.0}) {
      for (double y : {0.0, 1.0}) {
        EXPECT_LT(std::hypot(out[0].x - x, out[0].y - y), 0.8);
      }
    }
    EXPECT_TRUE(uncovered_power_vertices(out, field.domain()).covered());
  }
}

// No disk of radius 1 covers a 2 x 1 rectangle (half its diagonal is 1.118), so the two disks
// that do must stay.
TEST(Sift, NoReplacementWhenOneDiskCannotCoverTheVoid) {
  ConstantSizing field(Domain{2, 1}, 1);
  const std::vector<Sample> input = {{0.5, 0.5, 1}, {1.5, 0.5, 1}};
  ASSERT_TRUE(find_conflicts(input).empty());
  ASSERT_TRUE(uncovered_power_vertices(input, field.domain()).covered());
  SiftStats stats;
  const std::vector<Sample> out = sift(input, field, {}, &stats);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(stats.pairs_tried, 1u);
  EXPECT_EQ(stats.pairs_replaced, 0u);
}

// A triangular lattice of side 1.7 r (the sparsest covering is sqrt(3) r = 1.732 r): removing
// two neighbours opens a void no single disk covers.
TEST(Sift, SparseTriangularLatticeHasNoReplaceablePair) {
  const double r = 1, side = 1.7 * r, row = side * std::sqrt(3.0) / 2;
  std::vector<Sample> lattice;
  const int columns = 12, rows = 12;
  const Domain domain{(columns - 1) * side, (rows - 1) * row};
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      const double x = i * side + (j % 2 ? side / 2 : 0);
      if (x <= domain.width) lattice.push_back({x, j * row, r});
    }
  }
  ConstantSizing field(domain, r);
  ASSERT_TRUE(find_conflicts(lattice).empty());
  // Coverage of the interior only: this lattice leaves gaps at the ragged left/right sides,
  // so the test sifts it and checks that no interior pair could go.
  SiftStats stats;
  const std::vector<Sample> out = sift(lattice, field, {}, &stats);
  EXPECT_GT(stats.pairs_tried, 100u);
  // Pairs on the border can go where the rectangle cuts the lattice; interior ones cannot.
  std::size_t interior_in = 0, interior_out = 0;
  auto interior = [&](const Sample& s) {
    return s.x > 3 * side && s.x < domain.width - 3 * side && s.y > 3 * row &&
           s.y < domain.height - 3 * row;
  };
  for (const Sample& s : lattice) interior_in += interior(s);
  for (const Sample& s : out) interior_out += interior(s);
  EXPECT_EQ(interior_in, interior_out);
}

// A small disk whose power cell is empty (inside the union of two big ones) is dropped.
TEST(Sift, HiddenPointsAreDropped) {
  ConstantSizing field(Domain{12, 4}, 10);
  const std::vector<Sample> input = {{0, 2, 10}, {12, 2, 10}, {6, 2, 1}};
  ASSERT_TRUE(find_conflicts(input).empty());
  SiftStats stats;
  const std::vector<Sample> out = sift(input, field, {}, &stats);
  EXPECT_EQ(stats.hidden_dropped, 1u);
  for (const Sample& s : out) EXPECT_NE(s.r, 1.0);
  EXPECT_TRUE(find_conflicts(out).empty());
  EXPECT_TRUE(uncovered_power_vertices(out, field.domain()).covered());
}

// A void at a rectangle corner: the replacement must still cover the corner itself.
TEST(Sift, BorderVoidsKeepTheRectangleCovered) {
  for (const FieldCase& c : test::constant_cases()) {
    for (std::uint64_t seed = 10; seed < 14; ++seed) {
      MpsOptions mps;
      mps.seed = seed;
      const std::vector<Sample> input = maximal_poisson_disk_sample(*c.field, mps);
      SiftOptions options;
      options.seed = seed;
      const std::vector<Sample> out = sift(input, *c.field, options);
      const Domain d = c.field->domain();
      // Probe the border densely on top of the exact check.
      EXPECT_EQ(uncovered_probe_points(out, d, 64), 0u) << c.name;
      EXPECT_TRUE(uncovered_power_vertices(out, d).covered()) << c.name;
    }
  }
}

TEST(Sift, EmptyAndSinglePointInputs) {
  ConstantSizing field(Domain{1, 1}, 2);
  EXPECT_TRUE(sift({}, field).empty());
  const std::vector<Sample> one = {{0.5, 0.5, 2}};
  EXPECT_EQ(sift(one, field).size(), 1u);
}

TEST(Sift, RejectsSamplesOutsideTheDomainOrWithBadRadii) {
  ConstantSizing field(Domain{1, 1}, 1);
  const std::vector<Sample> outside = {{1.5, 0.5, 1}};
  EXPECT_THROW(sift(outside, field), InvalidArgument);
  const std::vector<Sample> bad_radius = {{0.5, 0.5, 0}};
  EXPECT_THROW(sift(bad_radius, field), InvalidArgument);
  const std::vector<Sample> nan = {{NAN, 0.5, 1}};
  EXPECT_THROW(sift(nan, field), InvalidArgument);
}

}  // namespace
}  // namespace stipple
