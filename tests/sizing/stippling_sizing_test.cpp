#include "stipple/sizing/stippling_sizing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "stipple/sampling/types.hpp"

namespace stipple::sizing {
namespace {

GrayImage ramp(int width, int height) {
  GrayImage image;
  image.width = width;
  image.height = height;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) image.values.push_back(float(x) / float(width - 1));
  return image;
}

TEST(StipplingSizing, PaperFormulaPerPixelAtPixelDiagonal) {
  const GrayImage image = ramp(16, 4);
  const double rmin = std::numbers::sqrt2;
  const stipple::GridSizing field = stippling_sizing_field(image, rmin, 9.0);
  EXPECT_EQ(field.columns(), 16);
  EXPECT_EQ(field.rows(), 4);
  EXPECT_DOUBLE_EQ(field.domain().width, 16);
  EXPECT_DOUBLE_EQ(field.domain().height, 4);
  for (int x = 0; x < 16; ++x) {
    const double g = image.at(x, 0);
    EXPECT_NEAR(field.radius(x + 0.5, 2.5), rmin * (1 + 9 * g * g), 1e-5);
  }
  EXPECT_NEAR(field.global_range().min, rmin, 1e-6);
  EXPECT_NEAR(field.global_range().max, 10 * rmin, 1e-5);
}

TEST(StipplingSizing, LargerRminGivesCoarserCellsOverTheSameDomain) {
  const GrayImage image = ramp(1000, 700);
  const double rmin = 10.0;
  const stipple::GridSizing field = stippling_sizing_field(image, rmin, 9.0);
  EXPECT_DOUBLE_EQ(field.domain().width, 1000);
  EXPECT_DOUBLE_EQ(field.domain().height, 700);
  // The diagonal of a cell is at most rmin, so a cell holds at most one sample.
  EXPECT_LE(std::hypot(field.cell_width(), field.cell_height()), rmin + 1e-9);
  EXPECT_LT(field.columns(), 1000 / 6);
  // Area averages of a ramp: the radius follows the ramp at the cell centers.
  for (double x : {50.0, 500.0, 950.0}) {
    const double g = x / 999.0;
    EXPECT_NEAR(field.radius(x, 350), rmin * (1 + 9 * g * g), 0.12 * rmin) << x;
  }
}

TEST(StipplingSizing, SampleCountDoesNotDependOnThePhotoResolution) {
  // The same picture at two resolutions, with rmin scaled along, has the same 1/r^2 integral
  // relative to rmin: the sampling is a property of the picture, not of its pixel count.
  const double a = stippling_sizing_field(ramp(200, 100), 2.0, 9.0).inverse_square_integral();
  const double b = stippling_sizing_field(ramp(800, 400), 8.0, 9.0).inverse_square_integral();
  EXPECT_NEAR(a / b, 1.0, 0.03);
}

TEST(StipplingSizing, BadArgumentsAreRejected) {
  const GrayImage image = ramp(4, 4);
  EXPECT_THROW(stippling_sizing_field(image, 0, 9), stipple::InvalidArgument);
  EXPECT_THROW(stippling_sizing_field(image, -1, 9), stipple::InvalidArgument);
  EXPECT_THROW(stippling_sizing_field(image, NAN, 9), stipple::InvalidArgument);
  EXPECT_THROW(stippling_sizing_field(image, 1, -1), stipple::InvalidArgument);
  EXPECT_THROW(stippling_sizing_field(GrayImage{}, 1, 9), stipple::InvalidArgument);
  EXPECT_THROW(stippling_sizing_field(image, 1, 9, 0, -1), stipple::InvalidArgument);
  EXPECT_THROW(stippling_sizing_field(image, 1, 9, 0, NAN), stipple::InvalidArgument);
  EXPECT_THROW(stippling_sizing_field(image, 1, 9, 0, 1, 0), stipple::InvalidArgument);
  EXPECT_THROW(stippling_sizing_field(image, 1, 9, 0, 1, 1.5), stipple::InvalidArgument);
  EXPECT_THROW(local_detail({0.5f, 0.5f}, 3, 1), stipple::InvalidArgument);
}

// A gray step (0.2 left of x = 20, 0.8 right of it) on a 40 x 10 grid.
GrayImage step(float left, float right) {
  GrayImage image;
  image.width = 40;
  image.height = 10;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) image.values.push_back(x < 20 ? left : right);
  return image;
}

TEST(StipplingSizing, DetailIsZeroWhereFlatAndFullAtAStrongEdge) {
  const GrayImage flat = step(0.6f, 0.6f);
  for (const float e : local_detail(flat.values, flat.width, flat.height)) EXPECT_EQ(e, 0.0f);
  const GrayImage edge = step(0.2f, 0.8f);
  const std::vector<float> e = local_detail(edge.values, edge.width, edge.height);
  const auto at = [&](int x) { return e[std::size_t(5 * edge.width + x)]; };
  EXPECT_EQ(at(19), 1.0f);  // a change of 0.6 between cells: far above kDetailFullChange
  EXPECT_EQ(at(20), 1.0f);
  EXPECT_LT(at(15), 0.01f);  // beyond the blur, nothing
  EXPECT_LT(at(25), 0.01f);
  // A weak edge (a change of 0.03 across it) gives partial detail, in proportion.
  const GrayImage weak = step(0.5f, 0.53f);
  const std::vector<float> w = local_detail(weak.values, weak.width, weak.height);
  const float w20 = w[std::size_t(5 * weak.width + 20)];
  EXPECT_GT(w20, 0.05f);
  EXPECT_LT(w20, 0.3f);
}

TEST(StipplingSizing, DetailMakesEdgesFinerDownToTheFloor) {
  const double rmin = std::numbers::sqrt2, contrast = 2, gain = 1.5, floor = 0.64;
  const GrayImage edge = step(0.2f, 0.8f);
  const GridSizing plain = stippling_sizing_field(edge, rmin, contrast);
  const GridSizing fine = stippling_sizing_field(edge, rmin, contrast, 0, gain, floor);
  for (int x = 0; x < 40; ++x) {
    const double px = x + 0.5, py = 5.5;
    const double r = plain.radius(px, py), f = fine.radius(px, py);
    EXPECT_LE(f, r + 1e-6) << x;
    EXPECT_GE(f, floor * rmin - 1e-6) << x;
    if (x <= 14 || x >= 26) {
      EXPECT_NEAR(f, r, 0.01 * r) << x;  // flat: as without detail
    }
  }
  // At the edge: the light side's r divided by the full 1 + gain, the dark side's floored.
  EXPECT_NEAR(fine.radius(20.5, 5.5), plain.radius(20.5, 5.5) / (1 + gain), 1e-5);
  EXPECT_NEAR(fine.radius(19.5, 5.5), floor * rmin, 1e-5);
  // With the slope limit after it, the refined field keeps its Lipschitz bound.
  const GridSizing limited = stippling_sizing_field(edge, rmin, contrast, 0.5, gain, floor);
  for (int x = 0; x + 1 < 40; ++x)
    EXPECT_LE(std::abs(limited.radius(x + 1.5, 5.5) - limited.radius(x + 0.5, 5.5)), 0.5 + 1e-5);
}

TEST(StipplingSizing, CoverageMatchingIsMonotonicAndInvertsTheCoverageModel) {
  const double a = 9, rho = 0.51, k = 0.7;
  const double big_k = rho * std::numbers::pi * k * k;
  double previous = -1;
  for (int i = 0; i <= 100; ++i) {
    const double g = i / 100.0;
    const double m = coverage_matched_gray(g, a, rho, k);
    EXPECT_GE(m, previous);
    EXPECT_GE(m, 0.0);
    EXPECT_LE(m, 1.0);
    previous = m;
    const double coverage = std::min(1.0, big_k / std::pow(1 + a * m * m, 2));
    if (m > 0 && m < 1) {
      EXPECT_NEAR(coverage, 1 - g, 1e-9) << g;
    }
  }
  EXPECT_EQ(coverage_matched_gray(0.0, a, rho, k), 0.0);
  EXPECT_EQ(coverage_matched_gray(1.0, a, rho, k), 1.0);
}

}  // namespace
}  // namespace stipple::sizing
