// The smallest enclosing circle of a void's corners (sampling/src/sift_geometry.hpp), which
// the block sifter compares with the field's radius to reject a pair before its search: too
// large, it would reject a pair that could be replaced; too small, it would hold fewer points
// than it claims. Against the smallest circle on two or three of the points that holds them
// all (by brute force), on random sets with repeated, collinear and nearly collinear points.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "../../sampling/src/sift_geometry.hpp"
#include "stipple/sampling/random.hpp"

namespace stipple::sift_detail {
namespace {

bool holds(const std::vector<Vec>& points, const Vec& c, double r2) {
  for (const Vec& p : points) {
    const double dx = p.x - c.x, dy = p.y - c.y;
    if (dx * dx + dy * dy > r2 * (1 + 1e-12) + 1e-300) return false;
  }
  return true;
}

// The smallest of the circles on two points as a diameter or through three that holds all.
double brute_force_radius2(const std::vector<Vec>& points) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = points.size();
  if (n == 1) return 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec c{0.5 * (points[i].x + points[j].x), 0.5 * (points[i].y + points[j].y)};
      const double dx = points[i].x - c.x, dy = points[i].y - c.y;
      if (holds(points, c, dx * dx + dy * dy)) best = std::min(best, dx * dx + dy * dy);
      for (std::size_t k = j + 1; k < n; ++k) {
        const Vec& a = points[i];
        const double bx = points[j].x - a.x, by = points[j].y - a.y;
        const double cx = points[k].x - a.x, cy = points[k].y - a.y;
        const double det = 2 * (bx * cy - by * cx);
        if (det == 0) continue;
        const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
        const double ux = (cy * b2 - by * c2) / det, uy = (bx * c2 - cx * b2) / det;
        const double r2 = ux * ux + uy * uy;
        if (holds(points, {a.x + ux, a.y + uy}, r2)) best = std::min(best, r2);
      }
    }
  }
  return best;
}

TEST(EnclosingCircle, IsTheSmallestCircleHoldingEveryPoint) {
  Rng rng(11);
  int collinear_sets = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const std::size_t n = 1 + rng.below(9);
    std::vector<Vec> points(n);
    const int kind = int(rng.below(4));
    for (std::size_t i = 0; i < n; ++i) {
      const double t = 2 * rng.uniform() - 1;
      switch (kind) {
        case 0:  // anywhere
          points[i] = {4 * rng.uniform() - 2, 4 * rng.uniform() - 2};
          break;
        case 1:  // on a line
          points[i] = {1 + 3 * t, -2 + 1.5 * t};
          break;
        case 2:  // nearly on a line
          points[i] = {3 * t, 0.5 * t + 1e-9 * (rng.uniform() - 0.5)};
          break;
        default:  // a few distinct points, repeated
          points[i] = i < 2 ? Vec{2 * t, t * t} : points[rng.below(i)];
          break;
      }
    }
    collinear_sets += kind == 1 || kind == 2;
    const double r2 = enclosing_radius2(points);
    ASSERT_GE(r2, 0.0);
    // The smallest circle on two or three of the points that holds them all is the smallest
    // of all circles holding them: the same, up to rounding.
    const double best = brute_force_radius2(points);
    EXPECT_LE(r2, best * (1 + 1e-9) + 1e-300) << "trial " << trial << ", " << n << " points";
    EXPECT_GE(r2, best * (1 - 1e-9)) << "trial " << trial << ", " << n << " points";
  }
  EXPECT_GT(collinear_sets, 5000);
}

TEST(EnclosingCircle, EmptyAndSinglePoint) {
  EXPECT_LT(enclosing_radius2({}), 0.0);
  EXPECT_EQ(enclosing_radius2({{3, 4}}), 0.0);
  // Two points: their distance is the diameter.
  EXPECT_DOUBLE_EQ(enclosing_radius2({{0, 0}, {2, 0}}), 1.0);
  // An equilateral triangle of side 1: radius 1 / sqrt(3).
  EXPECT_NEAR(enclosing_radius2({{0, 0}, {1, 0}, {0.5, std::sqrt(0.75)}}), 1.0 / 3, 1e-15);
  // An obtuse triangle: the longest side's circle.
  EXPECT_DOUBLE_EQ(enclosing_radius2({{0, 0}, {4, 0}, {2, 0.5}}), 4.0);
}

}  // namespace
}  // namespace stipple::sift_detail
