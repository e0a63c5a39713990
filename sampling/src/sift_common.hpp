#pragma once
// The parts the three sifters share (sift.cpp: the CGAL triangulation, sift_grid.cpp: constant
// radius, sift_blocks.cpp: variable radii): tolerances, the flat-quadtree search for a
// replacement, convex hulls and clipping, pair orders. Internal to the sampling library.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "stipple/sampling/random.hpp"
#include "stipple/sampling/sift.hpp"

namespace stipple::sift_detail {

constexpr std::uint32_t kNoIndex = std::numeric_limits<std::uint32_t>::max();

// Relative safety margins: the exact checks in tests run in floating point too, so a
// candidate is accepted only with a little room on each side of every inequality.
constexpr double kCoverMargin = 1e-9;      // |c - o|^2 < r_o^2 (1 - margin)
constexpr double kConflictMargin = 1e-9;   // |x_i - o|^2 >= r_i^2 (1 + margin)
constexpr double kInsideTolerance = 1e-9;  // relative, for point-in-polygon of arc points

constexpr int kMaxLevels = 14;  // squares of side bbox / 2^14 are "tiny": give up
constexpr std::size_t kMaxSquares = 4096;
constexpr int kMaxSlackCandidates = 4;
constexpr double kSweepStrip = 32;  // height of a sweep strip, in largest radii

struct Vec {
  double x = 0, y = 0;
};

struct Square {
  double x0, y0;
};

struct PairKey {
  std::uint32_t u, v;
  double key;
};

enum class Outcome { kept, replaced, removed };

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

// Orders one pass's pairs (options.order): shortest first, swept in x within horizontal
// strips of `strip` (one strip after the other: a sweep over the whole height jumps across
// the domain from one pair to the next, a cache miss for every vertex it touches; a strip
// keeps the front, and so the density, the same), or at random.
inline void order_pairs(std::vector<PairKey>& pairs, std::span<const Sample> samples,
                        const SiftOptions& options, double strip, double width, std::size_t pass) {
  auto by_key = [](const PairKey& a, const PairKey& b) {
    if (a.key != b.key) return a.key < b.key;
    if (a.u != b.u) return a.u < b.u;
    return a.v < b.v;
  };
  switch (options.order) {
    case PairOrder::shortest_first:
      for (PairKey& p : pairs) {
        const double dx = samples[p.u].x - samples[p.v].x;
        const double dy = samples[p.u].y - samples[p.v].y;
        p.key = dx * dx + dy * dy;
      }
      std::sort(pairs.begin(), pairs.end(), by_key);
      break;
    case PairOrder::sweep: {
      const double span = 2 * width + 1;
      for (PairKey& p : pairs) {
        const Sample& a = samples[p.u];
        const Sample& b = samples[p.v];
        p.key = std::floor(0.5 * (a.y + b.y) / strip) * span + (a.x + b.x);
      }
      std::sort(pairs.begin(), pairs.end(), by_key);
      break;
    }
    case PairOrder::random: {
      // Sorted first, so that the permutation does not depend on the triangulation's
      // internal order.
      for (PairKey& p : pairs) p.key = 0;
      std::sort(pairs.begin(), pairs.end(), by_key);
      Rng shuffle = Rng::derive(options.seed, 1000 + pass);
      for (std::size_t i = pairs.size(); i > 1; --i) {
        std::swap(pairs[i - 1], pairs[shuffle.below(i)]);
      }
      break;
    }
  }
}

// The corners' box [x0, x1] x [y0, y1] cut to where o can be within `reach` of its extreme
// corners (it must cover them all); false when nothing is left.
inline bool cut_to_reach(double& x0, double& y0, double& x1, double& y1, double reach) {
  const double cx0 = std::max(x0, x1 - reach), cx1 = std::min(x1, x0 + reach);
  const double cy0 = std::max(y0, y1 - reach), cy1 = std::min(y1, y0 + reach);
  x0 = cx0, x1 = cx1, y0 = cy0, y1 = cy1;
  return x0 <= x1 && y0 <= y1;
}

// The flat-quadtree search for a replacement o shared by the sifters: starts from the square
// of `side` at (gx0, gy0) (global coordinates), keeps the squares `survives(x0, y0, side)`
// accepts, throws darts judged by `judge(ox, oy)` (slack > 0 when valid), and halves the
// squares until a valid o is found or the search gives up. Returns whether one was found.
template <class Survives, class Judge>
bool quadtree_search(double gx0, double gy0, double side, Rng& rng, Placement placement,
                     std::vector<Square>& squares, std::vector<Square>& children,
                     Survives&& survives, Judge&& judge, Vec& found) {
  if (!(side > 0)) side = 1e-9 * (1 + std::abs(gx0) + std::abs(gy0));
  squares.clear();
  squares.push_back({gx0, gy0});
  int valid = 0;
  double best_slack = 0;
  for (int level = 0; level <= kMaxLevels; ++level) {
    std::size_t kept = 0;
    for (const Square& s : squares) {
      if (survives(s.x0, s.y0, side)) squares[kept++] = s;
    }
    squares.resize(kept);
    if (kept == 0) return false;
    const std::size_t darts = std::max<std::size_t>(4, 2 * kept);
    for (std::size_t d = 0; d < darts; ++d) {
      const Square& s = squares[rng.below(kept)];
      const double ox = s.x0 + side * rng.uniform();
      const double oy = s.y0 + side * rng.uniform();
      const double slack = judge(ox, oy);
      if (slack <= 0) continue;
      if (placement == Placement::uniform) {
        found = {ox, oy};
        return true;
      }
      if (slack > best_slack) {
        best_slack = slack;
        found = {ox, oy};
      }
      if (++valid == kMaxSlackCandidates) return true;
    }
    if (valid > 0) return true;
    if (kept * 4 > kMaxSquares) return false;
    side *= 0.5;
    children.clear();
    for (const Square& s : squares) {
      children.push_back({s.x0, s.y0});
      children.push_back({s.x0 + side, s.y0});
      children.push_back({s.x0, s.y0 + side});
      children.push_back({s.x0 + side, s.y0 + side});
    }
    squares.swap(children);
  }
  return false;
}

inline void validate(std::span<const Sample> samples, const Domain& domain) {
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    if (!(std::isfinite(s.r) && s.r > 0)) {
      throw InvalidArgument("sift: sample " + std::to_string(i) +
                            " has a radius that is not finite and > 0");
    }
    if (!(std::isfinite(s.x) && std::isfinite(s.y) && domain.contains(s.x, s.y))) {
      throw InvalidArgument("sift: sample " + std::to_string(i) + " lies outside the domain");
    }
  }
  if (samples.size() >= kNoIndex / 2) throw InvalidArgument("sift: too many samples");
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

// Sifts constant-radius samples on a grid (sift_grid.cpp); false, with `samples` untouched,
// when the grid does not fit them (too sparse for its size, or two samples in one cell).
bool sift_on_grid(std::span<const Sample> samples, double r, Domain domain,
                  const SiftOptions& options, std::vector<Sample>& out, SiftStats& stats);

// Sifts samples of any radii on per-block lists (sift_blocks.cpp); false when the radii span
// too wide a range for one block size.
bool sift_on_blocks(std::span<const Sample> samples, const SizingField& field,
                    const SiftOptions& options, std::vector<Sample>& out, SiftStats& stats);

}  // namespace stipple::sift_detail
