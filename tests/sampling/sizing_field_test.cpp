#include "stipple/sampling/sizing_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <limits>

#include "stipple/sampling/random.hpp"

namespace stipple {
namespace {

TEST(ConstantSizing, IsConstant) {
  ConstantSizing field({10, 5}, 2);
  EXPECT_EQ(field.radius(3, 4), 2);
  EXPECT_EQ(field.radius_range({0, 0, 10, 5}).min, 2);
  EXPECT_EQ(field.global_range().max, 2);
  EXPECT_DOUBLE_EQ(field.inverse_square_integral(), 50.0 / 4);
}

TEST(ConstantSizing, RejectsBadArguments) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ConstantSizing({10, 5}, 0), InvalidArgument);
  EXPECT_THROW(ConstantSizing({10, 5}, -1), InvalidArgument);
  EXPECT_THROW(ConstantSizing({10, 5}, nan), InvalidArgument);
  EXPECT_THROW(ConstantSizing({10, 5}, inf), InvalidArgument);
  EXPECT_THROW(ConstantSizing({0, 5}, 1), InvalidArgument);
  EXPECT_THROW(ConstantSizing({10, -5}, 1), InvalidArgument);
  EXPECT_THROW(ConstantSizing({inf, 5}, 1), InvalidArgument);
}

TEST(GridSizing, RejectsBadArguments) {
  EXPECT_THROW(GridSizing(2, 2, 1, 1, {1, 1, 1}), InvalidArgument);
  EXPECT_THROW(GridSizing(2, 2, 1, 1, {1, 1, 1, 0}), InvalidArgument);
  EXPECT_THROW(GridSizing(2, 2, 1, 1, {1, 1, 1, std::nanf("")}), InvalidArgument);
  EXPECT_THROW(GridSizing(0, 2, 1, 1, {}), InvalidArgument);
  EXPECT_THROW(GridSizing(1, 1, 0, 1, {1}), InvalidArgument);
}

TEST(GridSizing, CellsAreHalfOpenAndTheFarBorderBelongsToTheLastCell) {
  GridSizing field(2, 2, 1.5, 1.0, {1, 2, 3, 4});
  EXPECT_EQ(field.domain().width, 3.0);
  EXPECT_EQ(field.radius(0, 0), 1);
  EXPECT_EQ(field.radius(1.5, 0), 2);       // x = cell border: the right cell
  EXPECT_EQ(field.radius(1.4999, 0.99), 1);
  EXPECT_EQ(field.radius(3.0, 2.0), 4);     // bottom-right corner of the domain
  EXPECT_EQ(field.radius(0, 1.0), 3);
}

// Exactness of the pyramid against brute force over the cells a box meets.
TEST(GridSizing, RangeQueriesAreExact) {
  Rng rng(7);
  const int columns = 37, rows = 23;
  const double cw = 0.7, ch = 1.3;
  std::vector<float> radii(columns * rows);
  for (auto& r : radii) r = static_cast<float>(0.5 + rng.uniform() * 10);
  GridSizing field(columns, rows, cw, ch, radii);
  const Domain d = field.domain();
  for (int trial = 0; trial < 5000; ++trial) {
    double x0 = rng.uniform() * d.width, x1 = rng.uniform() * d.width;
    double y0 = rng.uniform() * d.height, y1 = rng.uniform() * d.height;
    if (trial % 5 == 0) x1 = x0 + rng.uniform() * 0.3;  // small boxes, like the sampler's
    if (trial % 7 == 0) x0 = std::floor(x0 / cw) * cw;  // edges exactly on cell borders
    if (x0 > x1) std::swap(x0, x1);
    if (y0 > y1) std::swap(y0, y1);
    x1 = std::min(x1, d.width);
    // Brute force over the cells radius() itself picks for the box's extreme points
    // (cell of x = floor(x / cw), clamped): every cell between them is met.
    auto cell = [](double v, double size, int n) {
      return std::clamp(static_cast<int>(std::floor(v / size)), 0, n - 1);
    };
    float lo = INFINITY, hi = 0;
    for (int j = cell(y0, ch, rows); j <= cell(y1, ch, rows); ++j) {
      for (int i = cell(x0, cw, columns); i <= cell(x1, cw, columns); ++i) {
        lo = std::min(lo, radii[j * columns + i]);
        hi = std::max(hi, radii[j * columns + i]);
      }
    }
    ASSERT_EQ(field.radius(x0, y0), radii[cell(y0, ch, rows) * columns + cell(x0, cw, columns)]);
    const RadiusRange range = field.radius_range({x0, y0, x1, y1});
    ASSERT_EQ(range.min, lo) << "box " << x0 << " " << y0 << " " << x1 << " " << y1;
    ASSERT_EQ(range.max, hi);
    // And radius() of points in the box lies within the range.
    const double r = field.radius(x0 + (x1 - x0) * 0.5, y0 + (y1 - y0) * 0.5);
    ASSERT_GE(r, range.min);
    ASSERT_LE(r, range.max);
  }
  EXPECT_EQ(field.global_range().min, *std::min_element(radii.begin(), radii.end()));
  EXPECT_EQ(field.global_range().max, *std::max_element(radii.begin(), radii.end()));
}

}  // namespace
}  // namespace stipple
