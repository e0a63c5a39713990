#pragma once
// Plane geometry of the sifters: convex hulls, clipping of convex polygons, and the angular
// order of disks about a pair. Internal to the sampling library.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "sift_common.hpp"

namespace stipple::sift_detail {

// The cell of a point in a grid of columns_ x rows_ square cells of side 1 / inv_side_ from the
// origin, clamped to the grid: the grid sifter's cells and the block sifter's blocks.
struct CellIndex {
  std::size_t columns_ = 0, rows_ = 0;
  double inv_side_ = 1;

  std::size_t column_of(double x) const {
    return std::min(columns_ - 1, static_cast<std::size_t>(std::max(0.0, x * inv_side_)));
  }
  std::size_t row_of(double y) const {
    return std::min(rows_ - 1, static_cast<std::size_t>(std::max(0.0, y * inv_side_)));
  }
  std::size_t cell_of(double x, double y) const { return row_of(y) * columns_ + column_of(x); }
};

inline double cross(const Vec& o, const Vec& a, const Vec& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Convex hull of `points` into `hull` (monotone chain; `scratch` is reused storage). Covering
// the hull of a void's corners covers them all.
inline void convex_hull(const std::vector<Vec>& points, std::vector<Vec>& hull,
                        std::vector<Vec>& scratch) {
  hull.assign(points.begin(), points.end());
  std::sort(hull.begin(), hull.end(),
            [](const Vec& a, const Vec& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  const std::size_t n = hull.size();
  if (n < 3) return;
  scratch.resize(2 * n);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (k >= 2 && cross(scratch[k - 2], scratch[k - 1], hull[i]) <= 0) --k;
    scratch[k++] = hull[i];
  }
  for (std::size_t i = n - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(scratch[k - 2], scratch[k - 1], hull[i - 1]) <= 0) --k;
    scratch[k++] = hull[i - 1];
  }
  scratch.resize(k > 1 ? k - 1 : k);
  hull.swap(scratch);
}

// The squared radius of the smallest circle holding every point of `points` (Welzl's
// incremental construction: a point outside the circle so far lies on the new one), -1 for
// none. Exact up to rounding, which can only enlarge it by a few units in the last place: the
// circle found holds every point, tested with the same arithmetic. For the few corners of a
// void's hull; O(n^3) at worst, O(n) expected.
inline double enclosing_radius2(const std::vector<Vec>& points) {
  const std::size_t n = points.size();
  if (n == 0) return -1;
  Vec c = points[0];
  double r2 = 0;
  auto outside = [&](const Vec& a) {
    const double dx = a.x - c.x, dy = a.y - c.y;
    return dx * dx + dy * dy > r2;
  };
  // The circle with a and b as a diameter.
  auto diameter = [&](const Vec& a, const Vec& b) {
    c = {0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    const double dx = a.x - c.x, dy = a.y - c.y, ex = b.x - c.x, ey = b.y - c.y;
    r2 = std::max(dx * dx + dy * dy, ex * ex + ey * ey);
  };
  // The circle through a, b and d (d outside the one on the diameter a b); for (nearly)
  // collinear points, the one on the farthest pair.
  auto through = [&](const Vec& a, const Vec& b, const Vec& d) {
    const double bx = b.x - a.x, by = b.y - a.y, dx = d.x - a.x, dy = d.y - a.y;
    const double det = 2 * (bx * dy - by * dx), b2 = bx * bx + by * by, d2 = dx * dx + dy * dy;
    const double ux = (dy * b2 - by * d2) / det, uy = (bx * d2 - dx * b2) / det;
    if (!std::isfinite(ux) || !std::isfinite(uy)) {
      diameter(a, b);
      if (outside(d)) diameter(a, d);
      if (outside(b)) diameter(b, d);
      return;
    }
    c = {a.x + ux, a.y + uy};
    r2 = 0;
    for (const Vec* v : {&a, &b, &d}) {
      const double ex = v->x - c.x, ey = v->y - c.y;
      r2 = std::max(r2, ex * ex + ey * ey);
    }
  };
  for (std::size_t i = 1; i < n; ++i) {
    if (!outside(points[i])) continue;
    c = points[i];
    r2 = 0;
    for (std::size_t j = 0; j < i; ++j) {
      if (!outside(points[j])) continue;
      diameter(points[i], points[j]);
      for (std::size_t k = 0; k < j; ++k) {
        if (outside(points[k])) through(points[i], points[j], points[k]);
      }
    }
  }
  return r2;
}

// Clips the convex polygon `poly` to {x : a.x * x.x + a.y * x.y <= b} (`side` and `scratch`
// are reused storage); fewer than 3 vertices left make it empty.
inline void clip_convex(std::vector<Vec>& poly, double ax, double ay, double b,
                        std::vector<double>& side, std::vector<Vec>& scratch) {
  const std::size_t m = poly.size();
  side.resize(m);
  bool any_out = false;
  for (std::size_t i = 0; i < m; ++i) {
    side[i] = ax * poly[i].x + ay * poly[i].y - b;
    any_out |= side[i] > 0;
  }
  if (!any_out) return;
  scratch.clear();
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = i + 1 == m ? 0 : i + 1;
    const double si = side[i], sj = side[j];
    if (si <= 0) scratch.push_back(poly[i]);
    if ((si <= 0) != (sj <= 0)) {
      const double t = si / (si - sj);
      scratch.push_back(
          {poly[i].x + t * (poly[j].x - poly[i].x), poly[i].y + t * (poly[j].y - poly[i].y)});
    }
  }
  poly.swap(scratch);
  if (poly.size() < 3) poly.clear();
}

// Pseudo-angle of (x, y) in [0, 4), monotone in the true angle.
// Without branches on the quadrant (the angles are random: a branch mispredicts half the time),
// and exactly the values of the quadrant formulas y / (x + y), 1 - x / (-x + y),
// 2 - y / (-x - y), 3 + x / (x - y): the denominator is |x| + |y| in all four, and negating a
// numerator or a quotient is exact.
inline double diamond_angle(double x, double y) {
  if (x == 0 && y == 0) return 0;
  const bool upper = y >= 0, right = x >= 0;
  const double d = std::abs(x) + std::abs(y);
  // The numerator is y in the first and third quadrants, x in the others (selected with masks:
  // the compiler branches on a selection of doubles).
  const std::uint64_t pick_y = std::uint64_t(0) - std::uint64_t(upper == right);
  const double num = std::bit_cast<double>((std::bit_cast<std::uint64_t>(y) & pick_y) |
                                           (std::bit_cast<std::uint64_t>(x) & ~pick_y));
  const double t =
      std::bit_cast<double>(std::bit_cast<std::uint64_t>(num / d) ^ (std::uint64_t(!right) << 63));
  return double(2 * int(!upper) + int(upper != right)) + t;
}

// The pairs of angular neighbours (i, i + 1 mod n) of `near`, sorted by pseudo-angle around
// the pair's midpoint (axis through p and q at angles 0 and 2), into `ring` as (distance of
// the pair's middle angle from the axis, i), nearest first: the void's far ends first. Two
// disks make one pair.
template <class Disks>
void ring_by_axis(const Disks& near, std::vector<std::pair<double, std::uint32_t>>& ring) {
  const std::size_t n = near.size();
  ring.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = i + 1 == n ? 0 : i + 1;
    double mid = 0.5 * (double(near[i].angle) + double(near[j].angle) + (j == 0 ? 4 : 0));
    if (mid >= 4) mid -= 4;
    const double axis = std::min({mid, std::abs(mid - 2), 4 - mid});
    ring.push_back({axis, static_cast<std::uint32_t>(i)});
    if (n == 2) break;
  }
  std::sort(ring.begin(), ring.end());
}

// The crossings of the circles about a (radius ra, ra2 = ra^2) and b into x[0] (left of the
// line from a to b) and x[1]; false when the circles do not cross (apart, nested, or concentric).
inline bool circle_crossings(const Vec& a, double ra, double ra2, const Vec& b, double rb,
                             double rb2, Vec (&x)[2]) {
  const double ex = b.x - a.x, ey = b.y - a.y;
  const double d2 = ex * ex + ey * ey;
  if (d2 >= (ra + rb) * (ra + rb) || d2 <= (ra - rb) * (ra - rb) || d2 == 0) return false;
  const double d = std::sqrt(d2);
  const double along = (d2 + ra2 - rb2) / (2 * d);
  const double h = std::sqrt(std::max(0.0, ra2 - along * along));
  const double ux = ex / d, uy = ey / d;
  const double bx = a.x + along * ux, by = a.y + along * uy;
  for (int k = 0; k < 2; ++k) {
    const double sign = k == 0 ? 1.0 : -1.0;
    x[k] = {bx - sign * h * uy, by + sign * h * ux};
  }
  return true;
}

// The ring of angular neighbours of `near` (sorted by angle), visited as ring_by_axis orders
// it, but for the (up to two) pairs of indices in `done`, tried already; visit(a, b, i) for
// the pair (near[i], near[i + 1 mod n]) returns false to stop, and so does this.
template <class Disks, class Visit>
bool visit_ring(const Disks& near, std::vector<std::pair<double, std::uint32_t>>& ring,
                const std::uint32_t (&done)[2][2], Visit&& visit) {
  const std::size_t n = near.size();
  if (n < 2) return true;
  ring_by_axis(near, ring);
  for (const auto& [axis, i] : ring) {
    const auto& a = near[i];
    const auto& b = near[i + 1 == n ? 0 : i + 1];
    if ((a.index == done[0][0] && b.index == done[0][1]) ||
        (a.index == done[1][0] && b.index == done[1][1])) {
      continue;
    }
    if (!visit(a, b, i)) return false;
  }
  return true;
}

}  // namespace stipple::sift_detail
