#pragma once
// The judge of one pair (p, q), written once for the three sifters, which find their
// neighbours on a grid (sift_grid.cpp, one constant radius), in blocks (sift_blocks.cpp, any
// radii) or in a regular triangulation (sift.cpp): the exact void, its corners (the domain's
// border included), the test of a candidate o, the test of a quadtree square and the search
// for o. What differs between the paths is a policy, in the manner of CGAL Mesh_2's levels:
// the Neighbourhood supplies the radii of N's disks and how two of them cross (constant or per
// disk), the field's radius at o and its bounds over a square, for the grid vector loops over
// N and the corners, and for the triangulation the pair's power cells, which bound its void
// there (kPowerCells, below).
//
// The void, exactly and for any input. Removing p and q uncovers only points of D_p ∪ D_q,
// and among those exactly the ones no disk of N = {k : D_k meets D_p or D_q} covers:
//   V = (closed D_p ∪ D_q) ∩ domain \ ∪_{k in N} D_k.
// Its boundary is made of arcs of the circles of N ∪ {p, q} and pieces of the rectangle's
// sides, so |x - o| is largest over V at a corner (a crossing of two circles, of a circle and
// a side, or a rectangle corner, each in V) or at the farthest point of a circle from o when
// that point is in V; judge() checks all of them against r(o). o is drawn in D_p ∪ D_q,
// outside every disk of N: a disk not in N misses D_p ∪ D_q, so |x_i - o| >= r_i for every
// remaining sample (eq. 2a). Internal to the sampling library.
//
// The Neighbourhood policy:
//   using Disk = ...;  // x, y (relative to the pair's midpoint), index, angle
//   double r(const Disk&) const, r2(const Disk&) const;
//   bool crossings(ax, ay, ra, ra2, bx, by, rb, rb2, Vec (&x)[2]) const;  // as circle_crossings
//   double radius_at(double x, double y) const;  // r(o), global coordinates
//   // Whether a disk of r(o) for o in the square can reach a point far2 (squared) away, given
//   // that r_max (the pair's bound) can: global coordinates.
//   bool square_reaches(double x0, double y0, double x1, double y1, double far2) const;
//   static constexpr bool kEndsFirstFound;  // see axis_ends()
//   static constexpr bool kVectorLoops;     // then vectorized(), vector_judge, vector_square
//   static constexpr bool kPowerCells;      // then cells, in_cells(x, y, tolerance)
//
// With kPowerCells (the triangulation: N is p's and q's neighbours in it), the void is
//   V = (cell(p) ∪ cell(q)) \ ∪_{k in N} D_k
// (cells clipped to the domain; see sift.cpp): a point is in the void when it is in a cell
// (with the tolerance), or, while `cells` is false (a first pass before the cells exist), in
// D_p ∪ D_q and the domain, and strictly inside no disk of N. o must lie in a cell; the cells'
// edges, not p's and q's circles, bound V, and no bound of r(o) cuts the search (r_max only
// rejects corners too far apart).

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "sift_common.hpp"
#include "sift_corners.hpp"
#include "sift_geometry.hpp"
#include "sift_near.hpp"
#include "sift_search.hpp"
#include "stipple/sampling/random.hpp"

namespace stipple::sift_detail {

// p or q, relative to the pair's midpoint; its index matches no disk of N.
struct PairDisk {
  double x, y, r, r2;
  std::uint32_t index;
};

template <class Neighbourhood>
class PairJudge {
 public:
  using Disk = typename Neighbourhood::Disk;

  PairJudge() = default;
  explicit PairJudge(Neighbourhood neighbourhood) : nb_(std::move(neighbourhood)) {}

  Neighbourhood& neighbourhood() { return nb_; }
  const Neighbourhood& neighbourhood() const { return nb_; }

  // Starts the pair of samples p and q (global coordinates) in `domain`; r_max bounds r(o)
  // over D_p ∪ D_q, `tolerance` is the in-void tests' (absolute).
  void start(const Domain& domain, const Sample& sp, const Sample& sq, double tolerance,
             double r_max) {
    const Vec origin{0.5 * (sp.x + sq.x), 0.5 * (sp.y + sq.y)};
    start(domain, origin, {sp.x - origin.x, sp.y - origin.y, sp.r, sp.r * sp.r, kNoIndex - 1},
          {sq.x - origin.x, sq.y - origin.y, sq.r, sq.r * sq.r, kNoIndex - 2}, tolerance, r_max);
  }
  // The grid's pair: both radii are r, and q's centre is -p's, bit for bit.
  void start_symmetric(const Domain& domain, const Vec& origin, const Vec& p, double r,
                       double tolerance) {
    start(domain, origin, {p.x, p.y, r, r * r, kNoIndex - 1}, {-p.x, -p.y, r, r * r, kNoIndex - 2},
          tolerance, r);
  }

  const Vec& origin() const { return origin_; }
  const PairDisk& p() const { return dp_; }
  const PairDisk& q() const { return dq_; }
  double tolerance() const { return tolerance_; }
  double dom_x0() const { return dom_x0_; }
  double dom_y0() const { return dom_y0_; }
  double dom_x1() const { return dom_x1_; }
  double dom_y1() const { return dom_y1_; }
  NearDisks<Disk>& near() { return near_; }
  const NearDisks<Disk>& near() const { return near_; }
  CornerSet& corners() { return corners_; }
  const CornerSet& corners() const { return corners_; }

  // Whether x (relative to the midpoint) may lie in the closed void: in the domain, in the
  // closed D_p ∪ D_q and not strictly inside a disk of N other than skip_a, skip_b. Tolerant
  // both ways, so that a point near a border counts as in the void: a corner too many only
  // over-constrains o. `start`: the disk of N to test first (then on around N), where one
  // covering x is likelier; it changes no answer.
  bool in_void(double x, double y, std::uint32_t skip_a, std::uint32_t skip_b,
               std::size_t start = 0) const {
    return in_pair_region(x, y) && !covered(x, y, skip_a, skip_b, start);
  }
  // Whether x may lie in the closed region the void is cut from (see in_void).
  bool in_pair_region(double x, double y) const {
    if constexpr (Neighbourhood::kPowerCells) {
      if (nb_.cells) return nb_.in_cells(x, y, tolerance_);
    }
    if (x < dom_x0_ - tolerance_ || x > dom_x1_ + tolerance_ || y < dom_y0_ - tolerance_ ||
        y > dom_y1_ + tolerance_) {
      return false;
    }
    bool in_pair = false;
    for (const PairDisk* c : {&dp_, &dq_}) {
      const double dx = x - c->x, dy = y - c->y;
      in_pair |= dx * dx + dy * dy <= c->r2 * (1 + kInsideTolerance);
    }
    return in_pair;
  }
  // Whether a disk of N other than skip_a and skip_b covers x: strictly, and with the
  // tolerance unless kPowerCells.
  bool covered(double x, double y, std::uint32_t skip_a, std::uint32_t skip_b,
               std::size_t start = 0) const {
    constexpr double kShrink = Neighbourhood::kPowerCells ? 1.0 : 1 - kInsideTolerance;
    // One branch per disk (`&`, not `&&`): the outcomes are random.
    auto covers = [&](const Disk& k) {
      const double dx = x - k.x, dy = y - k.y;
      return (dx * dx + dy * dy < nb_.r2(k) * kShrink) & (k.index != skip_a) & (k.index != skip_b);
    };
    const std::size_t n = near_.size();
    if (start >= n) start = 0;
    for (std::size_t i = start; i < n; ++i) {
      if (covers(near_[i])) return true;
    }
    for (std::size_t i = 0; i < start; ++i) {
      if (covers(near_[i])) return true;
    }
    return false;
  }

  // Adds a corner; false when it proves that no replacement can exist: two corners at least
  // 2 r_max apart cannot both lie within r(o) <= r_max of one o. About 9 in 10 tried pairs fail
  // this way, so corners are computed likeliest first and the pair is dropped at the first
  // such corner. The threshold is the cover margin's own bound (CornerSet), so this rejects
  // only what judge() would.
  bool add_corner(double x, double y) { return corners_.add(x, y); }

  // The crossings of the circles of a and b (each a Disk of N or p or q) that lie in the void.
  template <class A, class B>
  bool add_crossings(const A& a, const B& b, std::size_t start = 0) {
    Vec x[2];
    if (!nb_.crossings(a.x, a.y, radius(a), radius2(a), b.x, b.y, radius(b), radius2(b), x)) {
      return true;
    }
    for (const Vec& c : x) {
      if (in_void(c.x, c.y, a.index, b.index, start) && !add_corner(c.x, c.y)) return false;
    }
    return true;
  }

  // The corners the domain's border gives the void (sift_corners.hpp).
  bool add_border_corners() {
    const Circle pair[2] = {Circle{dp_.x, dp_.y, dp_.r2, dp_.index},
                            Circle{dq_.x, dq_.y, dq_.r2, dq_.index}};
    return sift_detail::add_border_corners(
        dom_x0_, dom_y0_, dom_x1_, dom_y1_,
        [this](double x, double y, std::uint32_t index) { return in_void(x, y, index, kNoIndex); },
        [this](double x, double y) { return add_corner(x, y); }, pair, near_,
        [this](const Disk& k) { return nb_.r2(k); });
  }
  // Whether D_p ∪ D_q (with the tolerance) reaches beyond the domain: then the border bounds
  // the void too.
  bool reaches_border() const {
    const double ex0 = std::min(dp_.x - dp_.r, dq_.x - dq_.r) - tolerance_;
    const double ex1 = std::max(dp_.x + dp_.r, dq_.x + dq_.r) + tolerance_;
    const double ey0 = std::min(dp_.y - dp_.r, dq_.y - dq_.r) - tolerance_;
    const double ey1 = std::max(dp_.y + dp_.r, dq_.y + dq_.r) + tolerance_;
    return ex0 < dom_x0_ || ex1 > dom_x1_ || ey0 < dom_y0_ || ey1 > dom_y1_;
  }

  // The pseudo-angle of every disk of N about the midpoint, from the axis through p and q
  // (p at angle 0), and the disks at both ends of that order and on both sides of angle 2 (n
  // where there is none). Among equal angles: the first found (kEndsFirstFound, the grid's
  // N in cell order), or by index as find_corners' sort orders them.
  struct AxisEnds {
    std::size_t first, last, below_pi, above_pi;
  };
  AxisEnds axis_ends() {
    const std::size_t n = near_.size();
    const double len = std::sqrt(dp_.x * dp_.x + dp_.y * dp_.y);
    const double ux = len > 0 ? dp_.x / len : 1, uy = len > 0 ? dp_.y / len : 0;
    std::size_t first = 0, last = 0, below_pi = n, above_pi = n;
    for (std::size_t i = 0; i < n; ++i) {
      Disk& k = near_[i];
      k.angle = static_cast<float>(diamond_angle(k.x * ux + k.y * uy, k.x * -uy + k.y * ux));
      if constexpr (Neighbourhood::kEndsFirstFound) {
        if (k.angle < near_[first].angle) first = i;
        if (k.angle > near_[last].angle) last = i;
        if (k.angle < 2 && (below_pi == n || k.angle > near_[below_pi].angle)) below_pi = i;
        if (k.angle >= 2 && (above_pi == n || k.angle < near_[above_pi].angle)) above_pi = i;
      } else {
        if (before(k, near_[first])) first = i;
        if (before(near_[last], k)) last = i;
        if (k.angle < 2 && (below_pi == n || before(near_[below_pi], k))) below_pi = i;
        if (k.angle >= 2 && (above_pi == n || before(k, near_[above_pi]))) above_pi = i;
      }
    }
    return {first, last, below_pi, above_pi};
  }
  static bool before(const Disk& a, const Disk& b) {
    return a.angle < b.angle || (a.angle == b.angle && a.index < b.index);
  }
  // Sorts N as before() orders it, by one 64-bit key a disk (its angle's bits, which order as
  // the angles do, for they are >= +0, then its index), the disks moved once.
  void sort_by_angle() {
    const std::size_t n = near_.size();
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Disk& k = near_[i];
      DCHECK(k.angle >= 0 && !std::signbit(k.angle));
      order_[i] = {(std::uint64_t(std::bit_cast<std::uint32_t>(k.angle)) << 32) | k.index,
                   static_cast<std::uint32_t>(i)};
    }
    const auto by_key = [](const SortKey& a, const SortKey& b) { return a.key < b.key; };
    if (n <= 32) {
      for (std::size_t i = 1; i < n; ++i) {
        const SortKey key = order_[i];
        std::size_t j = i;
        for (; j > 0 && by_key(key, order_[j - 1]); --j) order_[j] = order_[j - 1];
        order_[j] = key;
      }
    } else {
      std::sort(order_.begin(), order_.end(), by_key);
    }
    sorted_.resize(n);
    for (std::size_t i = 0; i < n; ++i) sorted_[i] = near_[order_[i].at];
    std::copy(sorted_.begin(), sorted_.end(), near_.begin());
  }

  // Every corner of the void; false as soon as two are too far apart. The centres and the
  // crossings of angular neighbours around the midpoint nearest the axis through p and q (the
  // void's far ends, where about 9 in 10 pairs are rejected) first, then the other crossings
  // of angular neighbours and with p's and q's circles, which hold the void's outline, then
  // those of all other pairs of N (the most work) and the border's. Given `bound` (of r(o)
  // over a box, global coordinates), corners_fit tests the corners found so far after the far
  // ends and after the outline, and may end the pair there.
  struct NoBound {};
  bool find_corners() { return find_corners(NoBound{}); }
  template <class Bound>
  bool find_corners(Bound&& bound) {
    for (const PairDisk* c : {&dp_, &dq_}) {
      if (in_void(c->x, c->y, kNoIndex, kNoIndex) && !add_corner(c->x, c->y)) return false;
    }
    const std::size_t n = near_.size();
    // The angular neighbours across the axis at both ends, found before sorting (in the sorted
    // order they are near_[n - 1], near_[0] and the pair around angle 2): the ring pairs tried
    // first below, where most rejections happen. Trying them here, with the same orientation,
    // spares the sorts for the pairs they reject, and gives the same corners.
    const auto [first, last, below_pi, above_pi] = axis_ends();
    std::uint32_t done[2][2] = {{kNoIndex, kNoIndex}, {kNoIndex, kNoIndex}};
    if (n >= 2) {
      // The ring pair (n - 1, 0); with two disks the ring holds (0, 1) only (the grid's order
      // keeps (last, first) and tries the ring's (0, 1) too).
      const bool swap = !Neighbourhood::kEndsFirstFound && n == 2;
      const Disk& a = near_[swap ? first : last];
      const Disk& b = near_[swap ? last : first];
      done[0][0] = a.index;
      done[0][1] = b.index;
      if (!add_crossings(a, b)) return false;
    }
    if (below_pi != n && above_pi != n && n >= 3) {
      done[1][0] = near_[below_pi].index;
      done[1][1] = near_[above_pi].index;
      if (!add_crossings(near_[below_pi], near_[above_pi])) return false;
    }
    if constexpr (!std::is_same_v<std::decay_t<Bound>, NoBound>) {
      if (!corners_fit(bound, corners_.points())) return false;
    }
    sort_by_angle();
    if (!visit_ring(near_, ring_, done, [this](const Disk& a, const Disk& b, std::size_t i) {
          return add_crossings(a, b, i);
        })) {
      return false;
    }
    if (!add_crossings(dp_, dq_)) return false;
    for (std::size_t i = 0; i < n; ++i) {
      const Disk& k = near_[i];
      if (!add_crossings(dp_, k, i) || !add_crossings(dq_, k, i)) return false;
    }
    if constexpr (!std::is_same_v<std::decay_t<Bound>, NoBound>) {
      if (!corners_fit(bound, corners_.points())) return false;
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 2; j < n; ++j) {
        if (i == 0 && j + 1 == n) continue;  // angular neighbours: done
        if (!add_crossings(near_[i], near_[j], i + 1)) return false;
      }
    }
    if (reaches_border() && !add_border_corners()) return false;
    return true;
  }

  // After the corners: the hull that square_survives tests (unless the vector loops test all
  // corners instead).
  void corner_hull() { convex_hull(corners_.points(), hull_, hull_out_); }

  // With every corner and their hull: corners_fit (below) over all of them.
  template <class Bound>
  bool all_corners_fit(Bound&& bound) {
    return corners_fit(bound, hull_);
  }

 private:
  // Whether one disk of r(o) can hold `points` (the corners found so far, or the hull of them
  // all), r(o) bounded by bound(x0, y0, x1, y1) over the box where o may lie (global
  // coordinates, within the domain): within r_max of each corner on both axes, and in D_p ∪
  // D_q's box. Lowers r_max to that bound (every valid o lies in the box: the search and the
  // corners to come may use it). A false proves that no replacement exists: a valid o has
  // r(o)^2 (1 - kCoverMargin) > |c - o|^2 for every corner c, so the smallest circle holding
  // them, whose rounding enlarges it by a few units in the last place at most, is smaller
  // than the bound.
  template <class Bound>
  bool corners_fit(Bound&& bound, const std::vector<Vec>& points) {
    if (points.empty()) return true;
    double x0 = corners_.x1() - r_max_, x1 = corners_.x0() + r_max_;
    double y0 = corners_.y1() - r_max_, y1 = corners_.y0() + r_max_;
    x0 = std::max(x0, std::min(dp_.x - dp_.r, dq_.x - dq_.r)) + origin_.x;
    x1 = std::min(x1, std::max(dp_.x + dp_.r, dq_.x + dq_.r)) + origin_.x;
    y0 = std::max(y0, std::min(dp_.y - dp_.r, dq_.y - dq_.r)) + origin_.y;
    y1 = std::min(y1, std::max(dp_.y + dp_.r, dq_.y + dq_.r)) + origin_.y;
    x0 = std::max(x0, 0.0), y0 = std::max(y0, 0.0);
    x1 = std::min(x1, domain_.width), y1 = std::min(y1, domain_.height);
    if (!(x0 <= x1 && y0 <= y1)) return false;  // nowhere
    const double r = bound(x0, y0, x1, y1);
    if (r < r_max_) {
      r_max_ = r;
      reach_limit_ = r_max_ * r_max_ * (1 - kCoverMargin);
      corners_.set_reach2(4 * reach_limit_);
    }
    return enclosing_radius2(points) < r_max_ * r_max_;
  }

 public:
  // Candidate o (global coordinates); the slack (> 0) when valid, else a value <= 0.
  double judge(double ox, double oy) {
    if (!domain_.contains(ox, oy)) return 0;
    const Vec o{ox - origin_.x, oy - origin_.y};
    if constexpr (Neighbourhood::kPowerCells) {
      if (!nb_.in_cells(o.x, o.y, 0)) return 0;
    } else {
      const double px = o.x - dp_.x, py = o.y - dp_.y, qx = o.x - dq_.x, qy = o.y - dq_.y;
      if (px * px + py * py >= dp_.r2 && qx * qx + qy * qy >= dq_.r2) return 0;
    }
    // Clear of N, and the farthest corner (a max: in any order, the same value).
    double worst = 0;
    if (!clear_and_farthest(o, worst)) return 0;
    // Against the largest radius first: a field look-up only for a likely o.
    if (worst >= reach_limit_) return 0;
    const double r = nb_.radius_at(ox, oy);
    const double limit = r * r * (1 - kCoverMargin);
    if (worst >= limit) return 0;
    // The farthest point of each circle from o, when it may lie in the void.
    // (o is outside every disk of N: there d > r > 0. The triangulation's far point and its
    // distance are rounded as |far - o|, the others' as d + r.)
    auto far_ok = [&](double cx, double cy, double cr, double cr2, std::uint32_t index,
                      std::size_t start) {
      const double dx = cx - o.x, dy = cy - o.y;
      const double d2 = dx * dx + dy * dy;
      Vec far;
      double f2;
      if constexpr (Neighbourhood::kPowerCells) {
        const double d = std::sqrt(d2);
        far = {cx + cr * dx / d, cy + cr * dy / d};
        const double fx = far.x - o.x, fy = far.y - o.y;
        f2 = fx * fx + fy * fy;
      } else {
        if (!(d2 > kDegenerateDistance2 * cr2)) return false;
        const double d = std::sqrt(d2), s = cr / d;
        far = {cx + s * dx, cy + s * dy};
        const double f = d + cr;
        f2 = f * f;
      }
      if (f2 <= worst) return true;
      if (!in_void(far.x, far.y, index, kNoIndex, start)) return true;
      worst = f2;
      return worst < limit;
    };
    // p's and q's circles bound the void unless the cells do.
    if (!Neighbourhood::kPowerCells && (!far_ok(dp_.x, dp_.y, dp_.r, dp_.r2, dp_.index, 0) ||
                                        !far_ok(dq_.x, dq_.y, dq_.r, dq_.r2, dq_.index, 0))) {
      return 0;
    }
    for (std::size_t i = 0; i < near_.size(); ++i) {
      const Disk& k = near_[i];
      if (!far_ok(k.x, k.y, nb_.r(k), nb_.r2(k), k.index, i)) return 0;
    }
    return limit - worst;
  }

  // Whether the square of `side` at (x0, y0) (global coordinates) may hold a valid o.
  bool square_survives(double x0, double y0, double side) const {
    const double x1 = x0 + side, y1 = y0 + side;
    if (x0 > domain_.width || y0 > domain_.height || x1 < 0 || y1 < 0) return false;
    const double lx0 = x0 - origin_.x, ly0 = y0 - origin_.y, lx1 = lx0 + side, ly1 = ly0 + side;
    if constexpr (Neighbourhood::kVectorLoops) {
      // Every corner instead of the hull's (the points less than r from the square form a
      // convex set: it holds the corners exactly when it holds their hull), p's and q's
      // centres among them: the square meets D_p ∪ D_q.
      if (nb_.vectorized()) return nb_.vector_square(lx0, ly0, lx1, ly1, near_.size());
    }
    if constexpr (!Neighbourhood::kPowerCells) {  // o lies in D_p ∪ D_q
      bool in_pair = false;
      for (const PairDisk* c : {&dp_, &dq_}) {
        const double dx = std::max({lx0 - c->x, 0.0, c->x - lx1});
        const double dy = std::max({ly0 - c->y, 0.0, c->y - ly1});
        in_pair |= dx * dx + dy * dy < c->r2;
      }
      if (!in_pair) return false;
    }
    for (const Disk& k : near_) {
      const double fx = std::max(std::abs(lx0 - k.x), std::abs(lx1 - k.x));
      const double fy = std::max(std::abs(ly0 - k.y), std::abs(ly1 - k.y));
      if (fx * fx + fy * fy < nb_.r2(k)) return false;  // inside a neighbour's disk
    }
    double far2 = 0;
    for (const Vec& c : hull_) {
      const double dx = std::max({lx0 - c.x, 0.0, c.x - lx1});
      const double dy = std::max({ly0 - c.y, 0.0, c.y - ly1});
      far2 = std::max(far2, dx * dx + dy * dy);
    }
    // No disk from here reaches some corner (r_max bounds r(o) in D_p ∪ D_q).
    if (!Neighbourhood::kPowerCells && far2 >= r_max_ * r_max_) return false;
    // The same with the radii over this square only.
    return nb_.square_reaches(x0, y0, x1, y1, far2);
  }

  // The flat-quadtree search for o inside the corners' box, cut to where o can be within
  // r_max of the extreme corners (it must cover them all; not with kPowerCells). `found` in
  // global coordinates.
  bool resample(Rng& rng, Placement placement, Vec& found) {
    const std::optional<double> reach =
        Neighbourhood::kPowerCells ? std::nullopt : std::optional<double>(r_max_);
    return search_corner_box(
        corners_, origin_, reach, rng, placement, squares_, children_,
        [this](double x, double y, double side) { return square_survives(x, y, side); },
        [this](double x, double y) { return judge(x, y); }, found);
  }

 private:
  void start(const Domain& domain, const Vec& origin, const PairDisk& p, const PairDisk& q,
             double tolerance, double r_max) {
    domain_ = domain;
    origin_ = origin;
    dp_ = p;
    dq_ = q;
    dom_x0_ = -origin_.x;
    dom_y0_ = -origin_.y;
    dom_x1_ = domain_.width - origin_.x;
    dom_y1_ = domain_.height - origin_.y;
    tolerance_ = tolerance;
    r_max_ = r_max;
    corners_.set_reach2(4 * r_max_ * r_max_ * (1 - kCoverMargin));
    reach_limit_ = r_max_ * r_max_ * (1 - kCoverMargin);
    corners_.clear();
  }

  double radius(const PairDisk& c) const { return c.r; }
  double radius2(const PairDisk& c) const { return c.r2; }
  double radius(const Disk& k) const { return nb_.r(k); }
  double radius2(const Disk& k) const { return nb_.r2(k); }

  // Whether o is clear of every disk of N (with the conflict margin), with the farthest
  // corner's squared distance from o in `worst`.
  bool clear_and_farthest(const Vec& o, double& worst) const {
    if constexpr (Neighbourhood::kVectorLoops) {
      if (nb_.vectorized()) return nb_.vector_judge(o, near_.size(), worst);
    }
    for (const Disk& k : near_) {
      const double dx = o.x - k.x, dy = o.y - k.y;
      if (dx * dx + dy * dy < nb_.r2(k) * (1 + kConflictMargin)) return false;
    }
    for (const Vec& c : corners_.points()) {
      const double dx = c.x - o.x, dy = c.y - o.y;
      worst = std::max(worst, dx * dx + dy * dy);
    }
    return true;
  }

  Neighbourhood nb_;
  Domain domain_;
  Vec origin_;
  PairDisk dp_{}, dq_{};
  double dom_x0_ = 0, dom_y0_ = 0, dom_x1_ = 0, dom_y1_ = 0, tolerance_ = 0;
  double r_max_ = 0, reach_limit_ = 0;
  NearDisks<Disk> near_;
  std::vector<std::pair<double, std::uint32_t>> ring_;
  struct SortKey {
    std::uint64_t key;
    std::uint32_t at;
  };
  std::vector<SortKey> order_;
  std::vector<Disk> sorted_;
  std::vector<Vec> hull_, hull_out_;
  CornerSet corners_;
  std::vector<Square> squares_, children_;
};

}  // namespace stipple::sift_detail
