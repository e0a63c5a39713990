// The raster writer's exact-area rasterizer (renderer/src/raster.hpp): total coverage is the
// shape's area, each pixel's coverage agrees with dense sampling, clipping at the page edge.

#include "raster.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace stipple::renderer::raster {
namespace {

struct Coverage {
  int width, height;
  std::vector<double> c;
  int calls = 0;
  bool twice = false;
  Coverage(int w, int h) : width(w), height(h), c(std::size_t(w) * h, 0.0) {}
  auto sink() {
    return [this](int x, int y, double v) {
      ASSERT_GE(x, 0);
      ASSERT_LT(x, width);
      ASSERT_GE(y, 0);
      ASSERT_LT(y, height);
      ASSERT_GT(v, 0.0);
      ASSERT_LE(v, 1.0);
      double& p = c[std::size_t(y) * width + x];
      if (p != 0) twice = true;
      p = v;
      ++calls;
    };
  }
  double total() const {
    double s = 0;
    for (const double v : c) s += v;
    return s;
  }
};

TEST(Raster, DiskCoverageSumsToItsArea) {
  for (const double r : {0.05, 0.3, 0.5, 0.7, 1.0, 1.8, 2.5, 4.5, 7.1, 20.0, 90.0}) {
    for (const double fx : {0.0, 0.13, 0.5, 0.77}) {
      for (const double fy : {0.0, 0.31, 0.5, 0.9}) {
        Coverage cov(256, 256);
        disk_coverage(128 + fx, 128 + fy, r, 256, 256, cov.sink());
        EXPECT_FALSE(cov.twice);
        EXPECT_NEAR(cov.total(), std::numbers::pi * r * r, 1e-9 * r * r + 1e-12)
            << "r " << r << " at +" << fx << ", +" << fy;
      }
    }
  }
}

TEST(Raster, DiskCoverageMatchesDenseSampling) {
  // Differential: every pixel against a 64 x 64 point-sampled estimate (error ~ 1 / 64 on an
  // edge pixel), and pixels wholly inside are exactly 1.
  const double cx = 10.37, cy = 9.81, r = 6.3;
  Coverage cov(24, 24);
  disk_coverage(cx, cy, r, 24, 24, cov.sink());
  constexpr int n = 64;
  for (int y = 0; y < 24; ++y) {
    for (int x = 0; x < 24; ++x) {
      int inside = 0;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          inside += std::hypot(x + (i + 0.5) / n - cx, y + (j + 0.5) / n - cy) < r;
      const double sampled = double(inside) / (n * n);
      const double exact = cov.c[std::size_t(y) * 24 + x];
      EXPECT_NEAR(exact, sampled, 0.02) << x << ", " << y;
      bool corners_inside = true;
      for (const int dx : {0, 1})
        for (const int dy : {0, 1}) corners_inside &= std::hypot(x + dx - cx, y + dy - cy) < r;
      if (corners_inside) {
        EXPECT_EQ(exact, 1.0) << x << ", " << y;
      }
      if (inside == 0 && exact > 0) {
        EXPECT_LT(exact, 0.02) << x << ", " << y;
      }
    }
  }
}

TEST(Raster, DotsOnThePageEdgeAreClipped) {
  Coverage corner(64, 64);
  disk_coverage(0, 0, 10, 64, 64, corner.sink());  // a quarter of it on the page
  EXPECT_NEAR(corner.total(), std::numbers::pi * 100 / 4, 1e-9);
  Coverage side(64, 64);
  disk_coverage(63.5, 30.25, 5, 64, 64, side.sink());  // half a pixel short of the middle
  const double outside_half = 25 * std::acos(0.5 / 5) - 0.5 * std::sqrt(25 - 0.25);  // segment
  EXPECT_NEAR(side.total(), std::numbers::pi * 25 - outside_half, 1e-9);
  Coverage off(64, 64);
  disk_coverage(-30, 20, 5, 64, 64, off.sink());  // wholly outside
  disk_coverage(1e300, 20, 5, 64, 64, off.sink());
  EXPECT_EQ(off.calls, 0);
}

TEST(Raster, DegenerateDotsDrawNothing) {
  Coverage cov(16, 16);
  disk_coverage(8, 8, 0, 16, 16, cov.sink());
  disk_coverage(8, 8, -2, 16, 16, cov.sink());
  disk_coverage(NAN, 8, 2, 16, 16, cov.sink());
  disk_coverage(8, 8, INFINITY, 16, 16, cov.sink());
  square_coverage(8, 8, 0, 16, 16, cov.sink());
  square_coverage(8, NAN, 1, 16, 16, cov.sink());
  EXPECT_EQ(cov.calls, 0);
}

TEST(Raster, HugeDiskCoversThePage) {
  Coverage cov(32, 20);
  disk_coverage(16, 10, 5000, 32, 20, cov.sink());
  EXPECT_EQ(cov.calls, 32 * 20);
  EXPECT_NEAR(cov.total(), 32 * 20, 1e-6);
}

TEST(Raster, SquareCoverageIsItsArea) {
  Coverage cov(32, 32);
  square_coverage(10.3, 12.6, 2.45, 32, 32, cov.sink());
  EXPECT_FALSE(cov.twice);
  EXPECT_NEAR(cov.total(), 4 * 2.45 * 2.45, 1e-12);
  EXPECT_EQ(cov.c[12 * 32 + 10], 1.0);
  // Column 7 holds [7.85, 8): 0.15 of it, in a fully covered row.
  EXPECT_NEAR(cov.c[12 * 32 + 7], 0.15, 1e-12);
  Coverage edge(32, 32);
  square_coverage(0, 31.5, 2, 32, 32, edge.sink());  // 2 x 2.5 of it inside
  EXPECT_NEAR(edge.total(), 2 * 2.5, 1e-12);
}

TEST(Raster, BlendingIsOverWithRounding) {
  EXPECT_EQ(blend_byte(0, 255, 255), 255);
  EXPECT_EQ(blend_byte(200, 10, 0), 200);
  EXPECT_EQ(blend_byte(0, 255, 128), 128);
  EXPECT_EQ(blend_byte(255, 0, 51), 204);
  EXPECT_EQ(coverage_byte(1.0), 255u);
  EXPECT_EQ(coverage_byte(0.001), 0u);
  EXPECT_EQ(coverage_byte(0.5), 128u);
}

}  // namespace
}  // namespace stipple::renderer::raster
