#pragma once
// The corners of a pair's void, as the three sifters collect them: the points, their bounding
// box (where the replacement search starts) and the early rejection of a pair whose corners
// are too far apart for one disk; and the corners the domain's border adds. Internal to the
// sampling library.

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "sift_geometry.hpp"
#include "stipple/sampling/check.hpp"

namespace stipple::sift_detail {

// The corners found so far, in the order found, with their box. reach2 is the squared
// distance at which two corners cannot both lie within r(o) <= r_max of one o: with the
// threshold 4 r_max^2 (1 - kCoverMargin), the cover margin's own bound, add() rejects only
// what the judge would.
class CornerSet {
 public:
  void clear() {
    points_.clear();
    x0_ = y0_ = std::numeric_limits<double>::infinity();
    x1_ = y1_ = -std::numeric_limits<double>::infinity();
  }
  void set_reach2(double reach2) {
    DCHECK_GE(reach2, 0.0);
    reach2_ = reach2;
  }
  double reach2() const { return reach2_; }

  // Whether x is at least reach away from c.
  bool apart(const Vec& c, double x, double y) const {
    const double dx = c.x - x, dy = c.y - y;
    return dx * dx + dy * dy >= reach2_;
  }
  // Adds a corner; false, without adding it, when it proves that no replacement can exist.
  // (Inlined into each of the judge's crossing loops: called out of line, it cost the block
  // path 2% more instructions.)
  [[gnu::always_inline]] bool add(double x, double y) {
    for (const Vec& c : points_) {
      if (apart(c, x, y)) return false;
    }
    push(x, y);
    return true;
  }
  // Adds a corner already tested against the others (and grows the box).
  void push(double x, double y) {
    points_.push_back({x, y});
    extend_box(x, y);
  }
  // Grows the box alone, for points of the void that are no corner (the grid path's centres).
  void extend_box(double x, double y) {
    x0_ = std::min(x0_, x);
    x1_ = std::max(x1_, x);
    y0_ = std::min(y0_, y);
    y1_ = std::max(y1_, y);
  }

  const std::vector<Vec>& points() const { return points_; }
  std::size_t size() const { return points_.size(); }
  bool empty() const { return points_.empty(); }
  const Vec& operator[](std::size_t i) const {
    DCHECK_LT(i, points_.size());
    return points_[i];
  }
  double x0() const { return x0_; }
  double y0() const { return y0_; }
  double x1() const { return x1_; }
  double y1() const { return y1_; }

 private:
  std::vector<Vec> points_;
  double x0_ = 0, y0_ = 0, x1_ = 0, y1_ = 0;
  double reach2_ = 0;
};

// A circle bounding the void, in the coordinates of the pair.
struct Circle {
  double x, y, r2;
  std::uint32_t index;
};

// The corners the rectangle [x0, x1] x [y0, y1] (coordinates relative to the pair) gives the
// void: its corners, tested with in_void(x, y, kNoIndex), and the crossings of its sides with
// the pair's two circles and those of near (radius squared r2_of(k)), tested with
// in_void(x, y, index of the circle). add(x, y) takes a corner and returns false to stop (the
// pair cannot be replaced); so does this.
template <class InVoid, class Add, class Near, class R2Of>
bool add_border_corners(double x0, double y0, double x1, double y1, InVoid&& in_void, Add&& add,
                        const Circle (&pair)[2], const Near& near, R2Of&& r2_of) {
  const double xs[2] = {x0, x1}, ys[2] = {y0, y1};
  for (double x : xs) {
    for (double y : ys) {
      if (in_void(x, y, kNoIndex) && !add(x, y)) return false;
    }
  }
  // The sides at x = xs (vertical) or y = ys cross the circle at its centre -+ h on the other
  // axis.
  auto sides = [&](const Circle& c, bool vertical) {
    for (double at : vertical ? xs : ys) {
      const double d = at - (vertical ? c.x : c.y), h2 = c.r2 - d * d;
      if (h2 < 0) continue;
      const double h = std::sqrt(h2), along = vertical ? c.y : c.x;
      for (double t : {along - h, along + h}) {
        const double x = vertical ? at : t, y = vertical ? t : at;
        if (in_void(x, y, c.index) && !add(x, y)) return false;
      }
    }
    return true;
  };
  for (const Circle& c : pair) {
    if (!sides(c, true) || !sides(c, false)) return false;
  }
  for (const auto& k : near) {
    const Circle c{k.x, k.y, r2_of(k), k.index};
    if (!sides(c, true) || !sides(c, false)) return false;
  }
  return true;
}

}  // namespace stipple::sift_detail
