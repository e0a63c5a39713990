// MpsOptions::fixed: the sampler completes a given conflict-free set to a maximal sample. The
// guarantees of maximal_poisson_disk_sample.hpp, checked exactly on the union of the fixed
// samples and the output, for fixed radii above and below the local field radius and fixed
// samples on the border; and the preconditions' errors.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "sampling_fixtures.hpp"
#include "stipple/sampling/checks.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sampling/random.hpp"

namespace stipple {
namespace {

using test::FieldCase;

std::vector<FieldCase> fields() {
  auto cases = test::variable_cases();
  const auto constant = test::constant_cases();
  cases.push_back(constant[0]);  // square_r1
  cases.push_back(constant[1]);  // non_integer
  cases.push_back(constant[6]);  // large_radius
  return cases;
}

/// A conflict-free set for `field`: samples on the domain's corners and sides, then about half
/// of an MPS of another field whose radii (per-cell noise between rmin and 3 rmax of `field`)
/// are larger than the local radius in places and smaller in others, dropping any that
/// conflict with those kept before.
std::vector<Sample> fixed_set(const SizingField& field, std::uint64_t seed) {
  const Domain d = field.domain();
  const RadiusRange range = field.global_range();
  Rng rng(seed);
  std::vector<Sample> candidates = {{0, 0, range.min},
                                    {d.width, 0, range.max},
                                    {0, d.height, range.min},
                                    {d.width, d.height, range.min},
                                    {d.width / 2, 0, range.min},
                                    {0, d.height / 3, range.max},
                                    {d.width, d.height * 0.7, range.min}};
  const int columns = std::max(1, int(d.width / range.min)),
            rows = std::max(1, int(d.height / range.min));
  std::vector<float> radii(std::size_t(columns) * rows);
  for (float& r : radii) r = float(range.min + rng.uniform() * (3 * range.max - range.min));
  const GridSizing other(columns, rows, d.width / columns, d.height / rows, radii);
  MpsOptions options;
  options.seed = seed + 1000;
  for (const Sample& s : maximal_poisson_disk_sample(other, options)) {
    if (rng.uniform() < 0.5) candidates.push_back(s);
  }
  std::vector<Sample> fixed;
  for (const Sample& c : candidates) {
    const Sample r{c.x, c.y, std::max(c.r, range.min)};
    const bool clear = std::none_of(fixed.begin(), fixed.end(), [&](const Sample& f) {
      const double dx = f.x - r.x, dy = f.y - r.y, m = std::min(f.r, r.r);
      return dx * dx + dy * dy < m * m;
    });
    if (clear) fixed.push_back(r);
  }
  return fixed;
}

class MpsFixed : public ::testing::TestWithParam<FieldCase> {};

TEST_P(MpsFixed, UnionIsConflictFreeAndMaximal) {
  const SizingField& field = *GetParam().field;
  const Domain d = field.domain();
  std::size_t larger = 0, smaller = 0;
  for (int seed = 1; seed <= 12; ++seed) {
    const std::vector<Sample> fixed = fixed_set(field, seed);
    ASSERT_TRUE(find_conflicts(fixed).empty());
    for (const Sample& f : fixed) {
      larger += f.r > field.radius(f.x, f.y);
      smaller += f.r < field.radius(f.x, f.y);
    }
    MpsOptions options;
    options.seed = seed;
    options.fixed = fixed;
    const std::vector<Sample> out = maximal_poisson_disk_sample(field, options);
    for (const Sample& s : out) {
      ASSERT_TRUE(d.contains(s.x, s.y)) << s.x << ", " << s.y;
      ASSERT_EQ(s.r, field.radius(s.x, s.y));
    }
    std::vector<Sample> all = fixed;
    all.insert(all.end(), out.begin(), out.end());
    // No new sample conflicts with a fixed one, nor with another new one.
    const auto conflicts = find_conflicts(all);
    ASSERT_TRUE(conflicts.empty())
        << "seed " << seed << ": " << conflicts.size() << " conflicts, e.g. " << conflicts[0].first
        << " and " << conflicts[0].second << " (" << fixed.size() << " fixed)";
    const auto report = uncovered_power_vertices(all, d);
    ASSERT_TRUE(report.covered()) << "seed " << seed << ": " << report.uncovered
                                  << " uncovered, e.g. (" << report.examples[0].x << ", "
                                  << report.examples[0].y << ")";
  }
  if (field.global_range().min < field.global_range().max) {
    EXPECT_GT(larger, 0u);
    EXPECT_GT(smaller, 0u);
  } else {
    EXPECT_GT(larger, 0u);  // a constant field's fixed radii are never below its own
  }
}

// The fixed samples change nothing in the settling's promise (mps_test.cpp has it without).
TEST_P(MpsFixed, SpatialSettlingEqualsTheSequentialProcess) {
  for (int seed = 1; seed <= 4; ++seed) {
    const std::vector<Sample> fixed = fixed_set(*GetParam().field, seed);
    MpsOptions grouped, sequential;
    grouped.seed = sequential.seed = seed;
    grouped.fixed = sequential.fixed = fixed;
    sequential.settle_in_draw_order = true;
    const auto a = maximal_poisson_disk_sample(*GetParam().field, grouped);
    const auto b = maximal_poisson_disk_sample(*GetParam().field, sequential);
    ASSERT_EQ(a.size(), b.size()) << "seed " << seed;
    ASSERT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Sample)), 0) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Fields, MpsFixed, ::testing::ValuesIn(fields()),
                         [](const auto& param_info) { return param_info.param.name; });

// A maximal sample as the fixed set leaves nothing to add; one fixed sample leaves a hole
// around it that no new sample fills.
TEST(MpsFixedSet, CompletesWhatIsMissingOnly) {
  const FieldCase photo = test::variable_cases()[3];
  const SizingField& field = *photo.field;
  MpsOptions options;
  options.seed = 5;
  const std::vector<Sample> full = maximal_poisson_disk_sample(field, options);
  options.fixed = full;
  EXPECT_TRUE(maximal_poisson_disk_sample(field, options).empty());
  const Sample big{40, 30, 12};
  options.fixed = std::span<const Sample>(&big, 1);
  const std::vector<Sample> out = maximal_poisson_disk_sample(field, options);
  ASSERT_FALSE(out.empty());
  for (const Sample& s : out) {
    const double m = std::min(s.r, big.r);
    EXPECT_GE(std::hypot(s.x - big.x, s.y - big.y), m);
  }
}

TEST(MpsFixedSet, RejectsBrokenPreconditions) {
  const FieldCase gradient = test::variable_cases()[0];  // rmin = sqrt 2
  const SizingField& field = *gradient.field;
  const double rmin = field.global_range().min;
  MpsOptions options;
  const auto rejects = [&](std::vector<Sample> fixed, const char* words) {
    options.fixed = fixed;
    try {
      maximal_poisson_disk_sample(field, options);
      ADD_FAILURE() << "accepted: " << words;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  rejects({{10, 10, 3}, {12, 10, 2.5}}, "conflict");
  rejects({{10, 10, rmin * 0.99}}, "below the field's smallest radius");
  rejects({{10, 10, std::nan("")}}, "below the field's smallest radius");
  rejects({{-0.01, 10, rmin}}, "outside the domain");
  rejects({{10, 48.5, rmin}}, "outside the domain");
  rejects({{std::nan(""), 10, rmin}}, "outside the domain");
  // At exactly the smaller radius apart, two fixed samples do not conflict.
  const std::vector<Sample> touching = {{10, 10, 3}, {12.5, 10, 2.5}};
  options.fixed = touching;
  EXPECT_NO_THROW(maximal_poisson_disk_sample(field, options));
}

}  // namespace
}  // namespace stipple
