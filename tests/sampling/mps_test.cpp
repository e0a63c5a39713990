// One test per guarantee of maximal_poisson_disk_sample.hpp, over many seeds and fields.

#include "stipple/sampling/maximal_poisson_disk_sample.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "sampling_fixtures.hpp"
#include "stipple/sampling/checks.hpp"

namespace stipple {
namespace {

using test::FieldCase;

constexpr int kSeeds = 50;

std::vector<FieldCase> all_cases() {
  auto cases = test::constant_cases();
  for (auto& c : test::variable_cases()) cases.push_back(c);
  return cases;
}

class MpsProperty : public ::testing::TestWithParam<FieldCase> {};

TEST_P(MpsProperty, ConflictFree) {
  for (int seed = 1; seed <= kSeeds; ++seed) {
    MpsOptions options;
    options.seed = seed;
    const auto samples = maximal_poisson_disk_sample(*GetParam().field, options);
    ASSERT_TRUE(find_conflicts(samples).empty()) << "seed " << seed;
  }
}

TEST_P(MpsProperty, MaximalByTheExactCheck) {
  const Domain d = GetParam().field->domain();
  for (int seed = 1; seed <= kSeeds; ++seed) {
    MpsOptions options;
    options.seed = seed;
    const auto samples = maximal_poisson_disk_sample(*GetParam().field, options);
    const auto report = uncovered_power_vertices(samples, d);
    ASSERT_TRUE(report.covered()) << "seed " << seed << ": " << report.uncovered
                                  << " uncovered, e.g. (" << report.examples[0].x << ", "
                                  << report.examples[0].y << ")";
    ASSERT_GT(report.vertices_checked, 3u);
  }
}

TEST_P(MpsProperty, InsideTheDomainWithTheFieldsRadii) {
  const SizingField& field = *GetParam().field;
  const Domain d = field.domain();
  const RadiusRange range = field.global_range();
  for (int seed = 1; seed <= kSeeds; ++seed) {
    MpsOptions options;
    options.seed = seed;
    for (const Sample& s : maximal_poisson_disk_sample(field, options)) {
      ASSERT_TRUE(d.contains(s.x, s.y)) << s.x << ", " << s.y;
      ASSERT_EQ(s.r, field.radius(s.x, s.y));
      ASSERT_GE(s.r, range.min);
      ASSERT_LE(s.r, range.max);
    }
  }
}

TEST_P(MpsProperty, SameSeedSameOutputOtherSeedOtherOutput) {
  MpsOptions a, b;
  a.seed = b.seed = 42;
  const auto first = maximal_poisson_disk_sample(*GetParam().field, a);
  const auto again = maximal_poisson_disk_sample(*GetParam().field, b);
  ASSERT_EQ(first.size(), again.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    ASSERT_EQ(first[k].x, again[k].x);
    ASSERT_EQ(first[k].y, again[k].y);
  }
  b.seed = 43;
  const auto other = maximal_poisson_disk_sample(*GetParam().field, b);
  bool differs = other.size() != first.size();
  for (std::size_t k = 0; !differs && k < first.size(); ++k) differs = other[k].x != first[k].x;
  EXPECT_TRUE(differs);
}

// The sampler settles each round of darts by spatial groups for speed; the header promises the
// outcome of the plain sequential process for the same draws. Compare the two, bit for bit.
TEST_P(MpsProperty, SpatialSettlingEqualsTheSequentialProcess) {
  for (int seed = 1; seed <= 10; ++seed) {
    MpsOptions grouped, sequential;
    grouped.seed = sequential.seed = seed;
    sequential.settle_in_draw_order = true;
    const auto a = maximal_poisson_disk_sample(*GetParam().field, grouped);
    const auto b = maximal_poisson_disk_sample(*GetParam().field, sequential);
    ASSERT_EQ(a.size(), b.size()) << "seed " << seed;
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(a[k].x, b[k].x) << "seed " << seed << ", point " << k;
      ASSERT_EQ(a[k].y, b[k].y) << "seed " << seed << ", point " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Fields, MpsProperty, ::testing::ValuesIn(all_cases()),
                         [](const auto& param_info) { return param_info.param.name; });

// The sampler's parallel loops split their work by item counts alone and join the results in
// order: the same bytes whatever the thread count. The fields are large enough for several
// chunks per round (a chunk is 2048 darts or squares), constant and variable.
TEST(Mps, SameOutputWhateverTheThreadCount) {
  std::vector<float> radii(240 * 180);
  for (int y = 0; y < 180; ++y) {
    for (int x = 0; x < 240; ++x) {
      const double wave = std::sin(x / 31.0) * std::cos(y / 17.0);
      radii[std::size_t(y) * 240 + x] = float(1 + 4 * wave * wave);
    }
  }
  const GridSizing photo(240, 180, 1, 1, radii);
  const ConstantSizing plain({250, 180}, 1);
  for (const SizingField* field : {static_cast<const SizingField*>(&plain),
                                   static_cast<const SizingField*>(&photo)}) {
    for (int seed = 1; seed <= 3; ++seed) {
      MpsOptions options;
      options.seed = seed;
      std::vector<Sample> one;
      {
        tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
        one = maximal_poisson_disk_sample(*field, options);
      }
      ASSERT_GT(one.size(), 5000u);
      for (std::size_t n : {2, 3, 4}) {
        tbb::global_control threads(tbb::global_control::max_allowed_parallelism, n);
        const auto many = maximal_poisson_disk_sample(*field, options);
        ASSERT_EQ(many.size(), one.size()) << n << " threads, seed " << seed;
        EXPECT_EQ(std::memcmp(many.data(), one.data(), one.size() * sizeof(Sample)), 0)
            << n << " threads, seed " << seed;
      }
    }
  }
}

TEST(Mps, DartsPerSquareChangesSpeedNotValidity) {
  ConstantSizing field({15, 15}, 1);
  for (double darts : {0.05, 0.3, 2.0, 8.0}) {
    MpsOptions options;
    options.darts_per_square = darts;
    const auto samples = maximal_poisson_disk_sample(field, options);
    EXPECT_TRUE(find_conflicts(samples).empty());
    EXPECT_TRUE(uncovered_power_vertices(samples, field.domain()).covered());
  }
}

TEST(Mps, InteriorDensityIsThatOfAnUnbiasedMaximalSample) {
  // The paper's MPS row: N r^2 / area = 0.70 (random sequential adsorption saturates near
  // 0.697). Measured away from the border, where the border's extra points do not count.
  ConstantSizing field({200, 200}, 1);
  double total = 0;
  for (int seed = 1; seed <= 4; ++seed) {
    MpsOptions options;
    options.seed = seed;
    std::size_t inside = 0;
    for (const Sample& s : maximal_poisson_disk_sample(field, options)) {
      inside += s.x >= 10 && s.x < 190 && s.y >= 10 && s.y < 190;
    }
    total += double(inside) / (180.0 * 180.0);
  }
  EXPECT_NEAR(total / 4, 0.70, 0.01);
}

TEST(Mps, RefusesRequestsAboveTheLimit) {
  ConstantSizing field({1000, 1000}, 0.01);
  MpsOptions options;
  options.max_points = 1e6;
  EXPECT_NEAR(estimate_sample_count(field), 0.7e10, 1e8);
  EXPECT_THROW(maximal_poisson_disk_sample(field, options), InvalidArgument);
}

TEST(Mps, RejectsBadOptions) {
  ConstantSizing field({10, 10}, 1);
  MpsOptions options;
  options.darts_per_square = 0;
  EXPECT_THROW(maximal_poisson_disk_sample(field, options), InvalidArgument);
  options.darts_per_square = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(maximal_poisson_disk_sample(field, options), InvalidArgument);
}

TEST(Mps, ReportsProgressUpToOne) {
  ConstantSizing field({100, 100}, 1);
  MpsOptions options;
  double last = -1;
  bool monotone = true;
  options.progress = [&](double f) {
    monotone = monotone && f >= last - 0.2;
    last = f;
  };
  maximal_poisson_disk_sample(field, options);
  EXPECT_EQ(last, 1.0);
}

}  // namespace
}  // namespace stipple
