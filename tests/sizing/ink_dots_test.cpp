// Ink per cell (sizing/ink_dots.hpp), the slope-limited field and the strokes' coverage: the
// ink is conserved, flat patches print their darkness (the overlap table re-measured), white
// has no dot, and the limited field keeps the sample conflict-free and maximal.

#include "stipple/sizing/ink_dots.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "stipple/sampling/checks.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sampling/sift.hpp"
#include "stipple/sizing/edges.hpp"
#include "stipple/sizing/stippling_sizing.hpp"

namespace stipple::sizing {
namespace {

GrayImage flat_gray(int width, int height, float g) {
  return GrayImage{width, height, std::vector<float>(std::size_t(width) * height, g)};
}

DarknessMap flat_darkness(int width, int height, float d) {
  return DarknessMap{width, height, std::vector<float>(std::size_t(width) * height, d)};
}

std::vector<Sample> sifted_sample(const SizingField& field, std::uint64_t seed) {
  MpsOptions mps;
  mps.seed = seed;
  const std::vector<Sample> points = maximal_poisson_disk_sample(field, mps);
  SiftOptions options;
  options.seed = seed;
  return sift(points, field, options);
}

// The share of [x0, x1] x [y0, y1] that the union of the dots covers, by 16 x 16 point samples
// per unit square (an independent measurement: no rasterizer of the project's).
double union_coverage(const std::vector<InkDot>& dots, double x0, double y0, double x1, double y1) {
  constexpr int kPerUnit = 16;
  const int columns = int((x1 - x0) * kPerUnit), rows = int((y1 - y0) * kPerUnit);
  std::vector<unsigned char> hit(std::size_t(columns) * rows, 0);
  for (const InkDot& d : dots) {
    const int j0 = std::max(0, int(std::floor((d.y - d.radius - y0) * kPerUnit)));
    const int j1 = std::min(rows - 1, int(std::ceil((d.y + d.radius - y0) * kPerUnit)));
    const int i0 = std::max(0, int(std::floor((d.x - d.radius - x0) * kPerUnit)));
    const int i1 = std::min(columns - 1, int(std::ceil((d.x + d.radius - x0) * kPerUnit)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const double px = x0 + (i + 0.5) / kPerUnit - d.x, py = y0 + (j + 0.5) / kPerUnit - d.y;
        if (px * px + py * py < d.radius * d.radius) hit[std::size_t(j) * columns + i] = 1;
      }
    }
  }
  return double(std::count(hit.begin(), hit.end(), 1)) / double(hit.size());
}

TEST(LimitSlope, TheResultIsLipschitzAndBelowTheInput) {
  std::mt19937 random(7);
  std::uniform_real_distribution<float> radius(1.0f, 14.0f);
  const int columns = 40, rows = 30;
  std::vector<float> radii(columns * rows);
  for (float& r : radii) r = radius(random);
  std::vector<float> limited = radii;
  const double slope = 0.5;
  limit_slope(limited, columns, rows, 1.0, 1.0, slope);
  for (std::size_t i = 0; i < radii.size(); ++i) EXPECT_LE(limited[i], radii[i]);
  double worst = 0;  // the largest (r(a) - r(b)) / |a - b| over all pairs
  for (int a = 0; a < columns * rows; ++a) {
    for (int b = 0; b < columns * rows; ++b) {
      if (a == b) continue;
      const double distance = std::hypot(a % columns - b % columns, a / columns - b / columns);
      worst = std::max(worst, (limited[a] - limited[b]) / distance);
    }
  }
  EXPECT_LE(worst, slope * 1.03 + 1e-6);  // the chamfer's 3% above Euclidean
  EXPECT_GT(worst, slope * 0.9);          // and it is the limit that binds
  std::vector<float> smooth(columns * rows, 2.0f);
  const std::vector<float> before = smooth;
  limit_slope(smooth, columns, rows, 1.0, 1.0, slope);
  EXPECT_EQ(smooth, before);
  EXPECT_THROW(limit_slope(smooth, columns, rows, 1.0, 1.0, -1.0), InvalidArgument);
}

// limit_slope skips the bounds checks inside the grid: it must give the floats of the plain
// two passes (every cell relaxed over its eight half-neighbours in order, the bounds checked),
// bit for bit, on every grid shape, thin ones included.
TEST(LimitSlope, IsThePlainTwoPassChamferBitForBit) {
  const auto plain = [](std::vector<float>& r, int columns, int rows, double w, double h,
                        double slope) {
    const int steps[8][2] = {{-1, 0}, {-2, -1}, {-1, -1}, {0, -1},
                             {1, -1}, {2, -1},  {-1, -2}, {1, -2}};
    float cost[8];
    for (int k = 0; k < 8; ++k)
      cost[k] = float(slope * std::hypot(steps[k][0] * w, steps[k][1] * h));
    for (int pass = 0; pass < 2; ++pass) {
      const int sign = pass == 0 ? 1 : -1;
      for (int jj = 0; jj < rows; ++jj) {
        for (int ii = 0; ii < columns; ++ii) {
          const int i = pass == 0 ? ii : columns - 1 - ii, j = pass == 0 ? jj : rows - 1 - jj;
          for (int k = 0; k < 8; ++k) {
            const int ni = i + sign * steps[k][0], nj = j + sign * steps[k][1];
            if (ni < 0 || nj < 0 || ni >= columns || nj >= rows) continue;
            float& v = r[std::size_t(j) * columns + i];
            v = std::min(v, r[std::size_t(nj) * columns + ni] + cost[k]);
          }
        }
      }
    }
  };
  std::mt19937 random(11);
  std::uniform_real_distribution<float> radius(0.5f, 30.0f);
  for (const auto& [columns, rows] : {std::pair{1, 1},
                                      {1, 9},
                                      {9, 1},
                                      {2, 7},
                                      {4, 4},
                                      {5, 3},
                                      {5, 5},
                                      {6, 2},
                                      {37, 23},
                                      {120, 90}}) {
    for (const double slope : {0.5, 0.05, 3.0}) {
      std::vector<float> radii(std::size_t(columns) * rows);
      for (float& r : radii) r = radius(random);
      std::vector<float> fast = radii, reference = radii;
      limit_slope(fast, columns, rows, 1.3, 0.7, slope);
      plain(reference, columns, rows, 1.3, 0.7, slope);
      EXPECT_EQ(fast, reference) << columns << " x " << rows << ", slope " << slope;
    }
  }
}

// A white disc on black: the limited field keeps dots up to the disc, and sampling and sifting
// stay conflict-free and maximal (the exact check) for the field they used.
TEST(LimitSlope, ALimitedFieldKeepsTheSampleMaximalAndTheDarkSideDense) {
  const int size = 96;
  GrayImage image = flat_gray(size, size, 0.0f);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      if (std::hypot(x + 0.5 - 48, y + 0.5 - 48) < 20) image.values[y * size + x] = 1.0f;
  for (const double slope : {0.0, 0.5}) {
    const GridSizing field = stippling_sizing_field(image, std::numbers::sqrt2, 9.0, slope);
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const std::vector<Sample> points = sifted_sample(field, seed);
      EXPECT_TRUE(find_conflicts(points).empty());
      EXPECT_EQ(uncovered_power_vertices(points, field.domain()).uncovered, 0u);
      // Samples in the black ring 1..4 px outside the disc: a halo has none.
      std::size_t ring = 0;
      for (const Sample& p : points) {
        const double d = std::hypot(p.x - 48, p.y - 48);
        ring += d > 21 && d < 24;
      }
      if (slope > 0) {
        EXPECT_GT(ring, 40u) << "seed " << seed;
      } else {
        EXPECT_LT(ring, 40u) << "seed " << seed;  // the halo the limit removes
      }
    }
  }
}

TEST(InkDots, ConserveTheInkAndLeaveWhiteEmpty) {
  const int width = 60, height = 40;
  const GridSizing field = stippling_sizing_field(flat_gray(width, height, 0.3f), 1.5, 2.0);
  const std::vector<Sample> points = sifted_sample(field, 5);
  DarknessMap darkness = flat_darkness(width, height, 0.0f);
  EXPECT_TRUE(ink_dots(points, darkness).empty());
  // A ramp of darkness, without the overlap correction: the dots' areas add up to the ink.
  double ink = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      darkness.values[y * width + x] = float(x) / width * 0.6f;
      ink += darkness.values[y * width + x];
    }
  }
  InkOptions options;
  options.correct_overlap = false;
  const std::vector<InkDot> dots = ink_dots(points, darkness, options);
  double area = 0;
  for (const InkDot& d : dots) {
    area += std::numbers::pi * d.radius * d.radius;
    EXPECT_LT(std::hypot(d.x - points[d.sample].x, d.y - points[d.sample].y),
              points[d.sample].r);  // the centroid lies in the cell, inside the disk
  }
  EXPECT_NEAR(area, ink, 0.005 * ink);
  // Deterministic.
  const std::vector<InkDot> again = ink_dots(points, darkness, options);
  ASSERT_EQ(again.size(), dots.size());
  for (std::size_t i = 0; i < dots.size(); ++i) EXPECT_EQ(again[i].radius, dots[i].radius);
  darkness.values[0] = 1.5f;
  EXPECT_THROW(ink_dots(points, darkness), InvalidArgument);
}

// Re-measures overlap_corrected_area's table: with the correction, the union of the dots of
// a flat patch covers its darkness.
TEST(InkDots, FlatPatchesPrintTheirDarkness) {
  const int size = 120;
  for (const float d : {0.1f, 0.25f, 0.5f, 0.75f, 0.9f, 1.0f}) {
    const GridSizing field =
        stippling_sizing_field(flat_gray(size, size, 1.0f - d), std::numbers::sqrt2, 2.0, 0.5);
    const std::vector<Sample> points = sifted_sample(field, 11);
    const std::vector<InkDot> dots = ink_dots(points, flat_darkness(size, size, d));
    // Away from the border, whose cells are cut by the picture's edge.
    EXPECT_NEAR(union_coverage(dots, 10, 10, size - 10, size - 10), d, 0.01) << "darkness " << d;
  }
  EXPECT_EQ(overlap_corrected_area(0), 0);
  EXPECT_NEAR(overlap_corrected_area(0.3), 0.3, 1e-9);
  double previous = 0;
  for (int k = 1; k <= 100; ++k) {
    const double f = overlap_corrected_area(k / 100.0);
    EXPECT_GT(f, previous);
    EXPECT_GE(f, k / 100.0 - 1e-12);
    previous = f;
  }
}

TEST(StrokeCoverage, AStrokeCoversItsWidthAndDotsGiveWay) {
  const std::vector<Polyline> strokes = {{{5.0, 10.0}, {35.0, 10.0}}};
  const std::vector<float> coverage = stroke_coverage(strokes, 2.0, 40, 20);
  double column = 0;  // across the stroke, at x = 20
  for (int y = 0; y < 20; ++y) column += coverage[y * 40 + 20];
  EXPECT_NEAR(column, 2.0, 0.3);
  EXPECT_EQ(coverage[2 * 40 + 20], 0.0f);
  DarknessMap darkness = flat_darkness(40, 20, 0.5f);
  give_way_to_strokes(darkness, strokes, 2.0);
  EXPECT_EQ(darkness.at(20, 10), 0.0f);  // the stroke prints more than the photo has here
  EXPECT_EQ(darkness.at(20, 2), 0.5f);
  // The coverage computed once gives every map the same (the colour path's several inks).
  DarknessMap again = flat_darkness(40, 20, 0.5f);
  give_way_to_strokes(again, coverage);
  EXPECT_EQ(again.values, darkness.values);
  EXPECT_THROW(give_way_to_strokes(again, std::span(coverage).first(10)), InvalidArgument);
}

// Sub-pixel, smoothed strokes: the edge of a disc of radius 100 px is traced within 0.5 px of
// the circle, and no vertex turns by more than 30 degrees.
TEST(Edges, SmoothedStrokesFollowACircle) {
  const int size = 260;
  const double cx = 130.3, cy = 129.6, radius = 100;
  GrayImage image = flat_gray(size, size, 1.0f);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      // The pixel's share inside the disc, 4 x 4 samples: an antialiased photo of a disc.
      int inside = 0;
      for (int k = 0; k < 16; ++k)
        inside += std::hypot(x + (k % 4 + 0.5) / 4 - cx, y + (k / 4 + 0.5) / 4 - cy) < radius;
      image.values[y * size + x] = 1.0f - inside / 16.0f;
    }
  }
  EdgeOptions options;
  options.smoothing = 2;
  options.simplify = 0.2;
  const std::vector<Polyline> strokes = detect_edges(image, options);
  ASSERT_FALSE(strokes.empty());
  std::size_t vertices = 0;
  for (const Polyline& stroke : strokes) {
    for (std::size_t i = 0; i < stroke.size(); ++i) {
      ++vertices;
      EXPECT_NEAR(std::hypot(stroke[i].x - cx, stroke[i].y - cy), radius, 0.5);
      if (i == 0 || i + 1 == stroke.size()) continue;
      const double a = std::atan2(stroke[i].y - stroke[i - 1].y, stroke[i].x - stroke[i - 1].x);
      const double b = std::atan2(stroke[i + 1].y - stroke[i].y, stroke[i + 1].x - stroke[i].x);
      double turn = std::abs(b - a);
      turn = std::min(turn, 2 * std::numbers::pi - turn);
      EXPECT_LE(turn, 30.0 * std::numbers::pi / 180) << "vertex " << i;
    }
  }
  EXPECT_GT(vertices, 20u);
  // Without smoothing the strokes are the pixel staircase, farther from the circle.
  double worst = 0;
  for (const Polyline& stroke : detect_edges(image))
    for (const Point2& p : stroke)
      worst = std::max(worst, std::abs(std::hypot(p.x - cx, p.y - cy) - radius));
  EXPECT_GT(worst, 0.5);
}

}  // namespace
}  // namespace stipple::sizing
