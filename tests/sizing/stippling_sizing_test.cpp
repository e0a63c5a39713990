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
