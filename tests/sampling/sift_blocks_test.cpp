// Which implementation sift() picks, and the block-list path for variable radii: every
// variable fixture takes it (no triangulation), it sifts as much as the paper asks, and an
// input whose radius range is too wide for one block size falls back to the triangulation.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "sampling_fixtures.hpp"
#include "stipple/sampling/checks.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sampling/sift.hpp"

namespace stipple {
namespace {

void expect_valid(const std::vector<Sample>& in, const std::vector<Sample>& out,
                  const Domain& domain, const SiftStats& stats) {
  EXPECT_TRUE(stats.triangulation_valid);
  EXPECT_LE(out.size(), in.size());
  EXPECT_EQ(in.size() - out.size(),
            stats.pairs_replaced + 2 * stats.pairs_removed + stats.hidden_dropped);
  EXPECT_TRUE(find_conflicts(out).empty());
  EXPECT_TRUE(uncovered_power_vertices(out, domain).covered());
  for (const Sample& s : out) EXPECT_TRUE(domain.contains(s.x, s.y));
}

// The sample with its disks `factor` times bigger wherever no bigger one lies within `apart`
// (in sample order), so that the big disks conflict with nothing.
std::vector<Sample> enlarge_apart(const std::vector<Sample>& mps, double factor, double apart) {
  std::vector<Sample> in;
  for (const Sample& m : mps) {
    bool near_big = false;
    for (const Sample& t : in) {
      near_big |=
          t.r > m.r && (t.x - m.x) * (t.x - m.x) + (t.y - m.y) * (t.y - m.y) < apart * apart;
    }
    in.push_back({m.x, m.y, near_big ? m.r : factor * m.r});
  }
  return in;
}

TEST(SiftBlocks, VariableFixturesTakeTheBlockPath) {
  for (const test::FieldCase& c : test::variable_cases()) {
    SCOPED_TRACE(c.name);
    const std::vector<Sample> in = maximal_poisson_disk_sample(*c.field, {});
    SiftOptions options;
    options.validate_triangulation = true;
    SiftStats stats;
    const std::vector<Sample> out = sift(in, *c.field, options, &stats);
    EXPECT_EQ(stats.method, SiftMethod::blocks);
    expect_valid(in, out, c.field->domain(), stats);
    EXPECT_GT(stats.pairs_replaced, 0u);
  }
}

TEST(SiftBlocks, ConstantFixturesTakeTheGridPath) {
  for (const test::FieldCase& c : test::constant_cases()) {
    SCOPED_TRACE(c.name);
    const std::vector<Sample> in = maximal_poisson_disk_sample(*c.field, {});
    SiftStats stats;
    sift(in, *c.field, {}, &stats);
    EXPECT_EQ(stats.method, SiftMethod::grid);
  }
}

// The paper's stippling field shape: at least 15% fewer points (camera.png: about 45%).
TEST(SiftBlocks, PhotoLikeFieldLosesAtLeastFifteenPercent) {
  const auto cases = test::variable_cases();
  for (const test::FieldCase& c : cases) {
    if (c.name != "photo_like") continue;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      MpsOptions mps;
      mps.seed = seed;
      const std::vector<Sample> in = maximal_poisson_disk_sample(*c.field, mps);
      SiftOptions options;
      options.seed = seed;
      const std::vector<Sample> out = sift(in, *c.field, options);
      EXPECT_LE(double(out.size()), 0.85 * double(in.size()));
    }
  }
}

// A tiny disk among huge ones: the radius range is too wide for the blocks, so the
// triangulation sifts; the tiny disk is hidden and dropped.
TEST(SiftBlocks, WideRadiusRangeFallsBackToTheTriangulation) {
  ConstantSizing field(Domain{100, 80}, 40);
  std::vector<Sample> in = maximal_poisson_disk_sample(field, {});
  in.push_back({50.3, 40.7, 0.5});
  ASSERT_TRUE(find_conflicts(in).empty());
  SiftOptions options;
  options.validate_triangulation = true;
  SiftStats stats;
  const std::vector<Sample> out = sift(in, field, options, &stats);
  EXPECT_EQ(stats.method, SiftMethod::triangulation);
  EXPECT_GE(stats.hidden_dropped, 1u);
  expect_valid(in, out, field.domain(), stats);
}

// Foreign radii a little off the field's on the block path: survivors keep theirs, new points
// get the field's, and the exact checks hold.
TEST(SiftBlocks, ForeignRadiiOnTheBlockPath) {
  ConstantSizing field(Domain{40, 30}, 1.5);
  const std::vector<Sample> mps = maximal_poisson_disk_sample(field, {});
  // Bigger disks, none within 1.8 of another big one: still conflict-free and covering.
  const std::vector<Sample> in = enlarge_apart(mps, 1.2, 1.8);
  ASSERT_TRUE(find_conflicts(in).empty());
  SiftOptions options;
  options.validate_triangulation = true;
  SiftStats stats;
  const std::vector<Sample> out = sift(in, field, options, &stats);
  EXPECT_EQ(stats.method, SiftMethod::blocks);
  expect_valid(in, out, field.domain(), stats);
  EXPECT_LT(out.size(), in.size());
}

// A few disks three times the others' size: big disks with small partners near their centres
// (the pair's neighbours reach farther from the big one than from the small one).
TEST(SiftBlocks, BigDisksAmongSmallOnes) {
  ConstantSizing field(Domain{50, 40}, 1.5);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    MpsOptions mps_options;
    mps_options.seed = seed;
    const std::vector<Sample> mps = maximal_poisson_disk_sample(field, mps_options);
    const std::vector<Sample> in = enlarge_apart(mps, 3, 7);
    ASSERT_TRUE(find_conflicts(in).empty());
    for (PairOrder order : {PairOrder::sweep, PairOrder::random}) {
      SiftOptions options;
      options.seed = seed;
      options.order = order;
      options.validate_triangulation = true;
      SiftStats stats;
      const std::vector<Sample> out = sift(in, field, options, &stats);
      EXPECT_EQ(stats.method, SiftMethod::blocks);
      expect_valid(in, out, field.domain(), stats);
    }
  }
}

TEST(SiftBlocks, EmptyAndSinglePointInputs) {
  const auto cases = test::variable_cases();
  const SizingField& field = *cases[0].field;
  SiftStats stats;
  EXPECT_TRUE(sift({}, field, {}, &stats).empty());
  EXPECT_EQ(stats.method, SiftMethod::blocks);
  const std::vector<Sample> one = {{10, 10, field.radius(10, 10)}};
  const std::vector<Sample> out = sift(one, field, {}, &stats);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].x, 10);
  EXPECT_EQ(stats.method, SiftMethod::blocks);
}

TEST(SiftBlocks, SameInputSameOutput) {
  const auto cases = test::variable_cases();
  const std::vector<Sample> in = maximal_poisson_disk_sample(*cases[0].field, {});
  SiftOptions options;
  options.seed = 5;
  const std::vector<Sample> a = sift(in, *cases[0].field, options);
  const std::vector<Sample> b = sift(in, *cases[0].field, options);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].y, b[i].y);
    EXPECT_EQ(a[i].r, b[i].r);
  }
}

// A large input is swept as regions side by side (sift_blocks.cpp): the seams come from the
// input alone, so every thread count gives the same bytes, and the samples on both sides of
// a seam still pass the exact checks. A region that reached beyond its rows would throw.
TEST(SiftBlocks, RegionsGiveTheSameOutputWhateverTheThreadCount) {
  const int width = 640, height = 480;
  std::vector<float> radii(std::size_t(width) * height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double wave = std::sin(x / 41.0) * std::cos(y / 23.0);
      radii[std::size_t(y) * width + x] = float(1.2 + 2.5 * wave * wave);
    }
  }
  const GridSizing field(width, height, 1, 1, radii);
  for (std::uint64_t seed : {1u, 2u}) {
    MpsOptions mps;
    mps.seed = seed;
    const std::vector<Sample> in = maximal_poisson_disk_sample(field, mps);
    SiftOptions options;
    options.seed = seed;
    options.validate_triangulation = true;
    SiftStats stats;
    std::vector<Sample> one;
    {
      tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
      one = sift(in, field, options, &stats);
    }
    EXPECT_EQ(stats.method, SiftMethod::blocks);
    EXPECT_GE(stats.regions, 2u) << in.size() << " samples";
    expect_valid(in, one, field.domain(), stats);
    for (std::size_t n : {2, 3}) {
      tbb::global_control threads(tbb::global_control::max_allowed_parallelism, n);
      const std::vector<Sample> many = sift(in, field, options);
      ASSERT_EQ(many.size(), one.size()) << n << " threads, seed " << seed;
      EXPECT_EQ(std::memcmp(many.data(), one.data(), one.size() * sizeof(Sample)), 0)
          << n << " threads, seed " << seed;
    }
  }
}

}  // namespace
}  // namespace stipple
