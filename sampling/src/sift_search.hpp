#pragma once
// The flat-quadtree search for a replacement o, shared by the three sifters. Internal to the
// sampling library.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include "sift_common.hpp"
#include "sift_corners.hpp"
#include "stipple/sampling/random.hpp"

namespace stipple::sift_detail {

constexpr int kMaxLevels = 14;  // squares of side bbox / 2^14 are "tiny": give up
constexpr std::size_t kMaxSquares = 4096;
constexpr int kMaxSlackCandidates = 4;

struct Square {
  double x0, y0;
};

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
  if (!(side > 0)) side = kDegenerateSide * (1 + std::abs(gx0) + std::abs(gy0));
  DCHECK_GT(side, 0.0);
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

// The search for o over the box of the void's corners (coordinates relative to `origin`), cut
// first to where o can be within `reach` of the extreme corners when `reach` is given (o must
// cover them all, and r(o) <= reach). survives(x, y, side) and judge(x, y) take global
// coordinates, as in quadtree_search; so is `found`.
template <class Survives, class Judge>
bool search_corner_box(const CornerSet& corners, const Vec& origin, std::optional<double> reach,
                       Rng& rng, Placement placement, std::vector<Square>& squares,
                       std::vector<Square>& children, Survives&& survives, Judge&& judge,
                       Vec& found) {
  double x0 = corners.x0(), y0 = corners.y0(), x1 = corners.x1(), y1 = corners.y1();
  if (reach && !cut_to_reach(x0, y0, x1, y1, *reach)) return false;
  return quadtree_search(x0 + origin.x, y0 + origin.y, std::max(x1 - x0, y1 - y0), rng, placement,
                         squares, children, survives, judge, found);
}

}  // namespace stipple::sift_detail
