// The block path's strips (sift_blocks.cpp, choose_seams / sweep_strips): an input of a few
// thousand samples and more is cut into horizontal strips, the even ones swept side by side,
// then the odd ones, each reaching into half of its neighbours. The cut comes from the input
// alone, so 1, 2 and 3 threads give the same bytes; the samples near the seams, the guard
// rows' edges (where large disks are deferred) and the image border still pass the exact
// checks. A strip that reached beyond its guard rows would throw.

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "sampling_fixtures.hpp"
#include "stipple/sampling/checks.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sampling/sift.hpp"

namespace stipple {
namespace {

// A photo's field shape, r = sqrt(2) (1 + 9 g^2): smooth shading with a few sharp edges.
double photo_gray(double x, double y) {
  const double shade = 0.3 + 0.3 * std::sin(x / 37) * std::cos(y / 29);
  const bool disc = (x - 90) * (x - 90) + (y - 70) * (y - 70) < 40 * 40;
  return std::clamp(disc ? 0.9 - shade : shade, 0.0, 1.0);
}

// Bright (the largest disks) along every side of the image and in bands across it, so that
// large disks sit at seams, at the guard rows' edges and on the border.
double border_gray(double x, double y, double width, double height) {
  const double edge = std::min({x, y, width - x, height - y});
  if (edge < 16 || std::fmod(y, 45.0) < 8) return 1.0;
  return 0.25 + 0.2 * std::sin(x / 11);
}

struct Run {
  std::vector<Sample> out;
  SiftStats stats;
};

// In an arena of `threads` threads (TBB may still run it on fewer).
Run sift_with(int threads, const std::vector<Sample>& in, const SizingField& field,
              const SiftOptions& options) {
  tbb::task_arena arena(threads);
  Run run;
  arena.execute([&] { run.out = sift(in, field, options, &run.stats); });
  return run;
}

// Sifts at 1, 2 and 3 threads: the same bytes, split into at least `strips` strips, valid.
void expect_split_and_identical(const SizingField& field, std::size_t strips) {
  for (std::uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE(seed);
    MpsOptions mps;
    mps.seed = seed;
    const std::vector<Sample> in = maximal_poisson_disk_sample(field, mps);
    SiftOptions options;
    options.seed = seed;
    options.validate_triangulation = true;
    const Run one = sift_with(1, in, field, options);
    EXPECT_EQ(one.stats.method, SiftMethod::blocks);
    EXPECT_GE(one.stats.regions, strips) << in.size() << " samples";
    EXPECT_TRUE(one.stats.triangulation_valid);
    EXPECT_EQ(in.size() - one.out.size(),
              one.stats.pairs_replaced + 2 * one.stats.pairs_removed + one.stats.hidden_dropped);
    EXPECT_LE(double(one.out.size()), 0.85 * double(in.size()));
    EXPECT_TRUE(find_conflicts(one.out).empty());
    EXPECT_TRUE(uncovered_power_vertices(one.out, field.domain()).covered());
    for (const Sample& s : one.out) EXPECT_TRUE(field.domain().contains(s.x, s.y));
    for (int n : {2, 3}) {
      const Run many = sift_with(n, in, field, options);
      EXPECT_EQ(many.stats.regions, one.stats.regions) << n << " threads";
      EXPECT_EQ(many.stats.pairs_tried, one.stats.pairs_tried) << n << " threads";
      ASSERT_EQ(many.out.size(), one.out.size()) << n << " threads";
      EXPECT_EQ(std::memcmp(many.out.data(), one.out.data(), one.out.size() * sizeof(Sample)), 0)
          << n << " threads";
    }
  }
}

// About 16k samples (a third of camera.png's): once too few to split, now three strips.
TEST(SiftStrips, SmallPhotoFieldIsSplitAndThreadCountDoesNotMatter) {
  const double rmin = std::sqrt(2.0);
  const auto field = test::grid_field(400, 300, 1.0, [&](double x, double y, int, int) {
    const double g = photo_gray(x, y);
    return rmin * (1 + 9 * g * g);
  });
  expect_split_and_identical(*field, 3);
}

// About 45k samples (as many as camera.png): eight strips, four a phase.
TEST(SiftStrips, PhotoFieldInEightStrips) {
  const double rmin = std::sqrt(2.0);
  const auto field = test::grid_field(440, 760, 1.0, [&](double x, double y, int, int) {
    const double g = photo_gray(x, y);
    return rmin * (1 + 9 * g * g);
  });
  expect_split_and_identical(*field, 8);
}

// The largest disks along the border and across every strip.
TEST(SiftStrips, LargeDisksAtTheBorderAndAcrossTheStrips) {
  const double rmin = std::sqrt(2.0);
  const int width = 440, height = 560;
  const auto field = test::grid_field(width, height, 1.0, [&](double x, double y, int, int) {
    const double g = border_gray(x, y, width, height);
    return rmin * (1 + 9 * g * g);
  });
  expect_split_and_identical(*field, 3);
}

// Progress goes up to 1 through both phases of every pass, from one thread at a time.
TEST(SiftStrips, ProgressRisesToOne) {
  const double rmin = std::sqrt(2.0);
  const auto field = test::grid_field(400, 300, 1.0, [&](double x, double y, int, int) {
    const double g = photo_gray(x, y);
    return rmin * (1 + 9 * g * g);
  });
  const std::vector<Sample> in = maximal_poisson_disk_sample(*field, {});
  std::vector<double> seen;
  SiftOptions options;
  options.progress = [&](double f) { seen.push_back(f); };
  tbb::task_arena arena(2);
  SiftStats stats;
  arena.execute([&] { sift(in, *field, options, &stats); });
  EXPECT_GE(stats.regions, 3u);
  ASSERT_GE(seen.size(), 3u);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_GT(seen[seen.size() / 2], 0.0);
  EXPECT_EQ(seen.back(), 1.0);
}

}  // namespace
}  // namespace stipple
