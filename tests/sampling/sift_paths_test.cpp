// Differential test of the three sifting paths (grid, blocks, CGAL triangulation: the oracle):
// each sifts the same inputs, forced through SiftOptions::force_method. Constant fields (all
// three paths) and photo-like fields with radius ratios of 8 and 64 (blocks and triangulation;
// 64 is the widest the blocks take), in every pair order. Every output passes the exact checks
// of checks.hpp, and the paths' densities (points kept, summed over two inputs) agree within
// 0.5% for the random and shortest-first orders, where all paths try pairs in one order.
// The sweep is a different order per path (the grid and the blocks sweep their cells, the
// triangulation sorts its edges in strips): there the block path keeps 0.4% more points than
// the oracle on average (measured over 3 seeds on these fields: +0.43%, +0.44%, +0.38%), so
// the sweep's bound is 1%.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sampling_fixtures.hpp"
#include "stipple/sampling/checks.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sampling/sift.hpp"

namespace stipple {
namespace {

struct PathCase {
  std::string name;
  std::shared_ptr<SizingField> field;
  double ratio;  // r_max / r_min of the field
};

// A smooth synthetic photo, r = r_min (1 + (ratio - 1) g^2) (the paper's stippling field).
std::shared_ptr<SizingField> photo_field(int columns, int rows, double ratio) {
  return test::grid_field(columns, rows, 1.0, [&](double x, double y, int, int) {
    const double g = 0.5 + 0.5 * std::sin(x / 23) * std::cos(y / 17) * std::exp(-x / 900);
    return 0.5 * (1 + (ratio - 1) * g * g);
  });
}

std::vector<PathCase> cases() {
  return {
      {"constant_r1", std::make_shared<ConstantSizing>(Domain{260, 200}, 1.0), 1},
      {"constant_r0.7", std::make_shared<ConstantSizing>(Domain{151.3, 143.9}, 0.7), 1},
      {"photo_ratio8", photo_field(300, 220, 8), 8},
      {"photo_ratio64", photo_field(640, 460, 64), 64},
  };
}

const char* name_of(SiftMethod m) {
  return m == SiftMethod::grid ? "grid" : m == SiftMethod::blocks ? "blocks" : "triangulation";
}

TEST(SiftPaths, EveryPathIsExactAndTheirDensitiesAgree) {
  const PairOrder orders[] = {PairOrder::sweep, PairOrder::random, PairOrder::shortest_first};
  for (const PathCase& c : cases()) {
    SCOPED_TRACE(c.name);
    const Domain domain = c.field->domain();
    std::vector<std::vector<Sample>> inputs;
    for (std::uint64_t seed : {3, 4}) {
      MpsOptions mps;
      mps.seed = seed;
      inputs.push_back(maximal_poisson_disk_sample(*c.field, mps));
      ASSERT_GT(inputs.back().size(), 10000u);
    }
    std::vector<SiftMethod> paths = {SiftMethod::triangulation, SiftMethod::blocks};
    if (c.ratio == 1) paths.push_back(SiftMethod::grid);
    for (PairOrder order : orders) {
      SCOPED_TRACE("order " + std::to_string(int(order)));
      std::size_t oracle = 0;
      for (SiftMethod path : paths) {
        SCOPED_TRACE(name_of(path));
        std::size_t kept = 0;
        for (std::size_t i = 0; i < inputs.size(); ++i) {
          SiftOptions options;
          options.seed = 11 + i;
          options.order = order;
          options.force_method = path;
          SiftStats stats;
          const std::vector<Sample> out = sift(inputs[i], *c.field, options, &stats);
          ASSERT_EQ(stats.method, path);
          EXPECT_LT(out.size(), inputs[i].size());
          EXPECT_TRUE(find_conflicts(out).empty());
          const CoverageReport coverage = uncovered_power_vertices(out, domain);
          EXPECT_TRUE(coverage.covered()) << coverage.uncovered << " uncovered power vertices";
          kept += out.size();
        }
        if (path == SiftMethod::triangulation) {
          oracle = kept;
          continue;
        }
        const double difference = std::abs(double(kept) / double(oracle) - 1);
        const double bound = order == PairOrder::sweep ? 0.01 : 0.005;
        EXPECT_LT(difference, bound) << kept << " points against the oracle's " << oracle;
      }
    }
  }
}

TEST(SiftPaths, AForcedPathThatCannotTakeTheInputThrows) {
  const auto field = photo_field(60, 40, 8);
  const std::vector<Sample> input = maximal_poisson_disk_sample(*field, {});
  SiftOptions options;
  options.force_method = SiftMethod::grid;
  EXPECT_THROW(sift(input, *field, options), InvalidArgument);
  // r from 0.5 to 100: block sides would exceed 16 r_min.
  const auto wide = test::grid_field(
      200, 100, 1.0, [](double x, double, int, int) { return 0.5 * (1 + 199 * x / 200); });
  const std::vector<Sample> wide_input = maximal_poisson_disk_sample(*wide, {});
  options.force_method = SiftMethod::blocks;
  EXPECT_THROW(sift(wide_input, *wide, options), InvalidArgument);
  options.force_method = SiftMethod::triangulation;
  SiftStats stats;
  sift(wide_input, *wide, options, &stats);
  EXPECT_EQ(stats.method, SiftMethod::triangulation);
}

}  // namespace
}  // namespace stipple
