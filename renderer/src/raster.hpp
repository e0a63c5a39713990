#pragma once
// Exact-area antialiasing of the raster writer's dots: the coverage of a pixel by a disk or an
// axis-aligned square is the area of their intersection (pixel (i, j) is [i, i + 1] x
// [j, j + 1]), computed in closed form, not sampled. Internal to stipple::renderer.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

namespace stipple::renderer::raster {

namespace detail {

// v as an index in [lo, hi] (v finite or infinite, never NaN).
inline int index(double v, int lo, int hi) {
  return int(std::clamp(v, double(lo), double(hi)));
}

// P(x) = integral from 0 to x of sqrt(r^2 - t^2) dt, for |x| <= r: half the area under the
// upper half circle. P(-x) = -P(x), P(r) = pi r^2 / 4.
inline double half_chord_integral(double x, double r, double r2) {
  const double s = std::sqrt(std::max(0.0, r2 - x * x));
  return 0.5 * (x * s + r2 * std::asin(std::clamp(x / r, -1.0, 1.0)));
}

// Area of {x <= u, y <= v} inside the disk of radius r at the origin, for u, v in [-r, r];
// pu = P(u), a = sqrt(r^2 - v^2), pa = P(a), quarter = P(r). Below y = v the vertical chord at
// x is clamp(v + s(x), 0, 2 s(x)) with s(x) = sqrt(r^2 - x^2); it changes form at |x| = a.
inline double corner_area(double u, double pu, double v, double a, double pa, double quarter) {
  double area = 0;
  if (v >= 0) {  // where |x| >= a the whole chord lies below v
    area += 2 * ((u < -a ? pu : -pa) + quarter);
    if (u > a) area += 2 * (pu - pa);
  }
  if (u > -a) {  // where |x| < a the chord is cut at v: v + s(x)
    const bool inside = u < a;
    area += v * ((inside ? u : a) + a) + (inside ? pu : pa) + pa;
  }
  return area;
}

}  // namespace detail

/// Calls `pixel(x, y, coverage)` for every pixel of rows [row_begin, row_end) of a raster
/// `width` pixels wide that the disk of center (cx, cy) and radius r overlaps, coverage in
/// (0, 1] being the exact area of their intersection (up to rounding); each pixel at most once,
/// row by row, left to right. A row's coverages do not depend on the row range (a raster drawn
/// in bands gets the bytes of one drawn whole). Nothing for a disk that is not finite or has
/// r <= 0. O(pixels covered).
template <class Pixel>
void disk_coverage(double cx, double cy, double r, int width, int row_begin, int row_end,
                   Pixel&& pixel) {
  if (!(std::isfinite(cx) && std::isfinite(cy) && std::isfinite(r) && r > 0)) return;
  const double r2 = r * r;
  const double quarter = 0.25 * std::numbers::pi * r2;
  const int y_begin = detail::index(std::floor(cy - r), row_begin, row_end);
  const int y_end = detail::index(std::ceil(cy + r), row_begin, row_end);
  const int x_begin = detail::index(std::floor(cx - r), 0, width);
  const int x_end = detail::index(std::ceil(cx + r), 0, width);
  if (x_begin >= x_end || y_begin >= y_end) return;
  // P at every column boundary x_begin + k (clamped to the disk): each row reuses them.
  constexpr int kTable = 1024;
  double table[kTable];
  const bool tabulated = x_end - x_begin < kTable;
  if (tabulated) {
    for (int k = 0; k <= x_end - x_begin; ++k) {
      table[k] = detail::half_chord_integral(std::clamp(x_begin + k - cx, -r, r), r, r2);
    }
  }
  const auto p_at = [&](int x, double u) {
    return tabulated ? table[x - x_begin] : detail::half_chord_integral(u, r, r2);
  };
  // The row boundary y = j - cy, clamped to the disk: v, a = sqrt(r^2 - v^2) and P(a).
  struct Boundary {
    double v, a, pa;
  };
  const auto boundary = [&](int j) {
    const double v = std::clamp(j - cy, -r, r);
    const double a = std::sqrt(std::max(0.0, r2 - v * v));
    return Boundary{v, a, detail::half_chord_integral(a, r, r2)};
  };
  Boundary top = boundary(y_begin);
  for (int j = y_begin; j < y_end; ++j) {
    const Boundary bottom = boundary(j + 1);
    const double v0 = j - cy, v1 = j + 1 - cy;  // the row, relative to the center
    const Boundary b0 = top, b1 = bottom;
    top = bottom;
    if (!(b0.v < b1.v)) continue;
    // Half width of the disk inside the row, and of the part that covers the row's full
    // height (none when the row sticks out of the disk).
    const double w = (b0.v <= 0 && b1.v >= 0) ? r : std::max(b0.a, b1.a);
    const bool has_full = v0 >= -r && v1 <= r;
    const double b = std::min(b0.a, b1.a);
    const int left = detail::index(std::floor(cx - w), x_begin, x_end);
    const int right = detail::index(std::ceil(cx + w), left, x_end);
    int full_begin = right, full_end = right;  // [full_begin, full_end): coverage 1
    if (has_full && b > 0) {
      full_begin = detail::index(std::ceil(cx - b), left, right);
      full_end = detail::index(std::floor(cx + b), full_begin, right);
      if (full_begin == full_end) full_begin = full_end = right;
    }
    // Area of the row's part of the disk left of column boundary x.
    const auto row_area = [&](int x) {
      const double u = std::clamp(x - cx, -r, r);
      const double pu = p_at(x, u);
      return detail::corner_area(u, pu, b1.v, b1.a, b1.pa, quarter) -
             detail::corner_area(u, pu, b0.v, b0.a, b0.pa, quarter);
    };
    const auto partial = [&](int from, int to) {
      if (from >= to) return;
      double before = row_area(from);
      for (int i = from; i < to; ++i) {
        const double after = row_area(i + 1);
        const double c = std::min(1.0, after - before);
        if (c > 0) pixel(i, j, c);
        before = after;
      }
    };
    partial(left, full_begin);
    for (int i = full_begin; i < full_end; ++i) pixel(i, j, 1.0);
    partial(full_end, right);
  }
}

/// The same on the whole width x height raster.
template <class Pixel>
void disk_coverage(double cx, double cy, double r, int width, int height, Pixel&& pixel) {
  disk_coverage(cx, cy, r, width, 0, height, pixel);
}

/// Like disk_coverage, for the axis-aligned square [cx - h, cx + h] x [cy - h, cy + h].
template <class Pixel>
void square_coverage(double cx, double cy, double h, int width, int row_begin, int row_end,
                     Pixel&& pixel) {
  if (!(std::isfinite(cx) && std::isfinite(cy) && std::isfinite(h) && h > 0)) return;
  const double x0 = cx - h, x1 = cx + h, y0 = cy - h, y1 = cy + h;
  const int i_begin = detail::index(std::floor(x0), 0, width);
  const int i_end = detail::index(std::ceil(x1), 0, width);
  const int j_begin = detail::index(std::floor(y0), row_begin, row_end);
  const int j_end = detail::index(std::ceil(y1), row_begin, row_end);
  const auto overlap = [](double lo, double hi, int k) {
    return std::max(0.0, std::min(hi, k + 1.0) - std::max(lo, double(k)));
  };
  for (int j = j_begin; j < j_end; ++j) {
    const double cy_ = overlap(y0, y1, j);
    if (!(cy_ > 0)) continue;
    for (int i = i_begin; i < i_end; ++i) {
      const double c = cy_ * overlap(x0, x1, i);
      if (c > 0) pixel(i, j, std::min(1.0, c));
    }
  }
}

/// The same on the whole width x height raster.
template <class Pixel>
void square_coverage(double cx, double cy, double h, int width, int height, Pixel&& pixel) {
  square_coverage(cx, cy, h, width, 0, height, pixel);
}

/// Coverage in (0, 1] as the 8-bit alpha that Cairo's compositing would use (0 means skip).
inline unsigned coverage_byte(double coverage) {
  return unsigned(coverage * 255 + 0.5);
}

/// dst OVER-blended towards src with alpha a / 255, per byte, rounded: what Cairo computes
/// for an opaque source drawn with coverage a on 8-bit channels.
inline std::uint8_t blend_byte(unsigned dst, unsigned src, unsigned a) {
  const unsigned t = dst * (255 - a) + src * a + 128;
  return std::uint8_t((t + (t >> 8)) >> 8);
}

}  // namespace stipple::renderer::raster
