#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "stipple/sizing/ink_dots.hpp"

namespace stipple::sizing {

namespace {

// The strokes' sub-pixels, a bit each, Bits per pixel (at least k * k bits), then each pixel's
// share of them.
template <class Bits>
std::vector<float> covered_share(const std::vector<Polyline>& strokes, double width, int map_width,
                                 int map_height, int k) {
  // Each sub-pixel's centre is inside the stroke when it lies within width / 2 of a segment
  // (round joins and caps, as Cairo strokes them). A sampled test, not a rasterizer's
  // thick line: those come out up to a sub-pixel wider, which for hairlines is most of them.
  std::vector<Bits> mask(std::size_t(map_width) * map_height, 0);
  const double half = 0.5 * width, half2 = half * half;
  const double step = 1.0 / k;
  const int cols = map_width * k, rows = map_height * k;
  for (const Polyline& stroke : strokes) {
    for (std::size_t s = 0; s + 1 < stroke.size(); ++s) {  // a lone point draws nothing
      const Point2 a = stroke[s], b = stroke[s + 1];
      const double dx = b.x - a.x, dy = b.y - a.y, length2 = dx * dx + dy * dy;
      const int i0 = std::max(0, int(std::floor((std::min(a.x, b.x) - half) * k)));
      const int i1 = std::min(cols - 1, int(std::ceil((std::max(a.x, b.x) + half) * k)));
      const int j0 = std::max(0, int(std::floor((std::min(a.y, b.y) - half) * k)));
      const int j1 = std::min(rows - 1, int(std::ceil((std::max(a.y, b.y) + half) * k)));
      // A slanted segment's sub-pixels lie, on each row, within half of its line: the row's
      // stretch of that strip (a sub-pixel wider each side), where the exact test runs.
      const double length = std::sqrt(length2);
      const bool slanted = std::abs(dy) > 1e-6 * length;
      for (int j = j0; j <= j1; ++j) {
        Bits* row = mask.data() + std::size_t(j / k) * map_width;
        const int bit_row = (j % k) * k;
        const double py = (j + 0.5) * step;
        int from = i0, to = i1;
        if (slanted) {
          const double across = (py - a.y) * dx, reach = half * length;
          const double xa = a.x + (across - reach) / dy, xb = a.x + (across + reach) / dy;
          // In doubles until clamped: a nearly level segment's stretch is far wider than int.
          const double lo = std::floor(std::min(xa, xb) * k - 0.5) - 1;
          const double hi = std::ceil(std::max(xa, xb) * k - 0.5) + 1;
          from = int(std::max(double(i0), lo));
          to = int(std::min(double(i1), hi));
        }
        for (int i = from; i <= to; ++i) {
          const double px = (i + 0.5) * step;
          double t = length2 > 0 ? ((px - a.x) * dx + (py - a.y) * dy) / length2 : 0.0;
          t = std::clamp(t, 0.0, 1.0);
          const double ex = px - (a.x + t * dx), ey = py - (a.y + t * dy);
          if (ex * ex + ey * ey < half2) row[i / k] |= Bits(Bits(1) << (bit_row + i % k));
        }
      }
    }
  }
  // A pixel's share of its k x k sub-pixels, in steps of 1/255 (rounded to the nearest, as
  // the 8-bit area average of a 0/255 mask gives it).
  const double area = double(k) * k;
  std::vector<float> out(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const int count = std::popcount(static_cast<std::uint64_t>(mask[i]));
    out[i] = count == 0 ? 0.0f : float(std::lround(count * 255.0 / area)) / 255.0f;
  }
  return out;
}

}  // namespace

std::vector<float> stroke_coverage(const std::vector<Polyline>& strokes, double width,
                                   int map_width, int map_height) {
  if (map_width <= 0 || map_height <= 0) throw InvalidArgument("strokes: empty map");
  if (!(std::isfinite(width) && width > 0)) throw InvalidArgument("strokes: width must be > 0");
  // Up to 8 x 8 sub-pixels, fewer for large photos (whose strokes are wider in their pixels):
  // k * k sub-pixels a pixel within 16 M in all, each a bit.
  const int k = std::clamp(int(std::sqrt(16e6 / (double(map_width) * double(map_height)))), 1, 8);
  if (k * k <= 8) return covered_share<std::uint8_t>(strokes, width, map_width, map_height, k);
  if (k * k <= 16) return covered_share<std::uint16_t>(strokes, width, map_width, map_height, k);
  if (k * k <= 32) return covered_share<std::uint32_t>(strokes, width, map_width, map_height, k);
  return covered_share<std::uint64_t>(strokes, width, map_width, map_height, k);
}

void give_way_to_strokes(DarknessMap& darkness, const std::vector<Polyline>& strokes,
                         double width) {
  if (strokes.empty()) return;
  give_way_to_strokes(darkness, stroke_coverage(strokes, width, darkness.width, darkness.height));
}

void give_way_to_strokes(DarknessMap& darkness, std::span<const float> coverage) {
  if (coverage.size() != darkness.values.size())
    throw InvalidArgument("strokes: coverage and darkness maps of different sizes");
  for (std::size_t i = 0; i < coverage.size(); ++i) {
    const float s = coverage[i];
    float& d = darkness.values[i];
    d = s >= 1.0f ? 0.0f : std::max(0.0f, (d - s) / (1.0f - s));
  }
}

}  // namespace stipple::sizing
