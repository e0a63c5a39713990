// Sifting (paper section 4) on a CGAL regular triangulation (weights r^2), and, further down,
// without one: on a grid for constant radii and on per-block sample lists for variable radii
// (sift() at the end picks). The only translation unit of sift that sees CGAL.
//
// How a pair (p, q) is judged, exactly. Let N be the vertices adjacent to p or q. Removing a
// vertex hands its power cell to its neighbours only, so after removing p and q every point of
// R = cell(p) ∪ cell(q) belongs to the power cell of some k in N, and is uncovered iff no disk
// of N covers it (points outside R keep their owner, which covered them). Hence the void is
//   V = ∪_{c in {p,q}} (cell(c) \ ∪_{k in N} D_k),
// and D_o ⊇ V iff D_o contains every point where |x - o| can be largest on V's boundary: the
// cell vertices, the crossings of cell edges with circles and the circle-circle intersections,
// each when no other disk covers it, and, on each circle, its farthest point from o when that
// point bounds V (|x - o| is unimodal along a circle, so elsewhere an arc's maximum is one of
// its ends). These are the "corners" of the paper, made exact for ring-shaped voids around
// small disks and for voids on the border: cells are clipped to the rectangle, so its sides
// and corners give corners too.
// A replacement o must lie in V (then |x_i - o| >= r_i for every remaining sample, eq. 2a)
// and cover all of the above (eq. 2b); both are checked for every candidate.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>

#include "huge_page_allocator.hpp"
#include "stipple/sampling/random.hpp"
#include "stipple/sampling/sift.hpp"

namespace stipple {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
constexpr std::uint32_t kNoIndex = std::numeric_limits<std::uint32_t>::max();
struct VertexInfo {
  std::uint32_t index = kNoIndex;
};
using Vb =
    CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, Kernel,
                                                CGAL::Regular_triangulation_vertex_base_2<Kernel>>;
using Fb = CGAL::Regular_triangulation_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Rt = CGAL::Regular_triangulation_2<Kernel, Tds>;
using Vh = Rt::Vertex_handle;
using WeightedPoint = Kernel::Weighted_point_2;
using BarePoint = Kernel::Point_2;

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

// A disk in coordinates relative to the pair's midpoint; pw = |x|^2 - r^2 (power of origin).
struct LocalDisk {
  double x, y, r2, pw;
  std::uint32_t index;
};

struct Square {
  double x0, y0;
};

struct PairKey {
  std::uint32_t u, v;
  double key;
};

enum class Outcome { kept, replaced, removed };

double cross(const Vec& o, const Vec& a, const Vec& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Convex hull of `points` into `hull` (monotone chain; `scratch` is reused storage). Covering
// the hull of a void's corners covers them all.
void convex_hull(const std::vector<Vec>& points, std::vector<Vec>& hull,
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
void clip_convex(std::vector<Vec>& poly, double ax, double ay, double b, std::vector<double>& side,
                 std::vector<Vec>& scratch) {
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
void order_pairs(std::vector<PairKey>& pairs, const std::vector<Sample>& samples,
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
bool cut_to_reach(double& x0, double& y0, double& x1, double& y1, double reach) {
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

void validate(std::span<const Sample> samples, const Domain& domain) {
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

class Sifter {
 public:
  Sifter(std::span<const Sample> input, const SizingField& field, const SiftOptions& options)
      : field_(field), options_(options), domain_(field.domain()), rng_(options.seed) {
    const RadiusRange global = field.global_range();
    constant_radius_ = global.min == global.max ? global.max : 0;
    samples_.assign(input.begin(), input.end());
  }

  std::vector<Sample> run(SiftStats& stats) {
    stats = {};
    stats.points_in = samples_.size();
    build();
    stats.hidden_dropped = hidden_dropped_;
    std::vector<std::uint8_t> dirty(samples_.size(), 1);
    std::vector<PairKey> pairs;
    double reported = 0;
    while (true) {
      collect_pairs(dirty, pairs);
      if (pairs.empty()) break;
      ++stats.passes;
      order_pairs(pairs, samples_, options_, kSweepStrip * field_.global_range().max, domain_.width,
                  stats.passes);
      std::fill(dirty.begin(), dirty.end(), 0);
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        const PairKey& pair = pairs[i];
        if (!alive_[pair.u] || !alive_[pair.v]) continue;
        ++stats.pairs_tried;
        switch (try_pair(pair.u, pair.v, dirty)) {
          case Outcome::kept:
            break;
          case Outcome::replaced:
            ++stats.pairs_replaced;
            break;
          case Outcome::removed:
            ++stats.pairs_removed;
            break;
        }
        if (options_.progress && (i & 4095) == 0) {
          // Passes shrink geometrically; the first is most of the work.
          const double pass_fraction = double(i) / double(pairs.size());
          const double f = 1.0 - (1.0 - pass_fraction) / double(stats.passes * stats.passes);
          reported = std::max(reported, std::min(0.99, f));
          options_.progress(reported);
        }
      }
      dirty.resize(samples_.size(), 0);
    }
    stats.hidden_dropped = hidden_dropped_;
    if (options_.validate_triangulation) stats.triangulation_valid = rt_.is_valid();
    std::vector<Sample> out;
    out.reserve(rt_.number_of_vertices());
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      if (alive_[i]) out.push_back(samples_[i]);
    }
    stats.points_out = out.size();
    if (options_.progress) options_.progress(1.0);
    return out;
  }

 private:
  // --- the triangulation --------------------------------------------------------------------

  void build() {
    const std::size_t n = samples_.size();
    alive_.assign(n, 0);
    handles_.assign(n, Vh());
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    auto point_of = [this](std::uint32_t i) { return BarePoint(samples_[i].x, samples_[i].y); };
    using Map = boost::function_property_map<decltype(point_of), std::uint32_t, BarePoint>;
    CGAL::spatial_sort(order.begin(), order.end(),
                       CGAL::Spatial_sort_traits_adapter_2<Kernel, Map>(Map(point_of)));
    Rt::Face_handle hint;
    for (std::uint32_t i : order) {
      const Sample& s = samples_[i];
      Vh v = rt_.insert(WeightedPoint(BarePoint(s.x, s.y), s.r * s.r), hint);
      if (v == Vh()) continue;
      if (v->info().index != kNoIndex) {
        // The very same weighted point again: the second copy is redundant.
        ++hidden_dropped_;
        continue;
      }
      v->info().index = i;
      handles_[i] = v;
      alive_[i] = 1;
      hint = v->face();
    }
    drop_hidden();
  }

  // A hidden vertex (empty power cell) covers nothing that others do not cover more strongly;
  // dropping it keeps the sample maximal and conflict-free, and keeps every void local.
  void drop_hidden() {
    while (rt_.number_of_hidden_vertices() > 0) {
      Vh v = rt_.hidden_vertices_begin();
      const std::uint32_t i = v->info().index;
      rt_.remove(v);
      if (i != kNoIndex) {
        alive_[i] = 0;
        handles_[i] = Vh();
      }
      ++hidden_dropped_;
    }
  }

  bool overlap(std::uint32_t a, std::uint32_t b) const {
    const Sample& s = samples_[a];
    const Sample& t = samples_[b];
    const double dx = s.x - t.x, dy = s.y - t.y, rr = s.r + t.r;
    return dx * dx + dy * dy < rr * rr;
  }

  // Pairs of neighbours (adjacent, disks overlap) with at least one dirty end.
  void collect_pairs(const std::vector<std::uint8_t>& dirty, std::vector<PairKey>& pairs) {
    pairs.clear();
    if (rt_.dimension() < 2) {
      // Degenerate (fewer than three points or all collinear): every overlapping pair.
      std::vector<std::uint32_t> live;
      for (std::uint32_t i = 0; i < samples_.size(); ++i) {
        if (alive_[i]) live.push_back(i);
      }
      for (std::size_t a = 0; a < live.size(); ++a) {
        for (std::size_t b = a + 1; b < live.size(); ++b) {
          if ((dirty[live[a]] || dirty[live[b]]) && overlap(live[a], live[b])) {
            pairs.push_back({live[a], live[b], 0});
          }
        }
      }
      return;
    }
    for (std::uint32_t u = 0; u < samples_.size(); ++u) {
      if (!alive_[u] || !dirty[u]) continue;
      Rt::Vertex_circulator c = rt_.incident_vertices(handles_[u]), end = c;
      do {
        if (!rt_.is_infinite(c)) {
          const std::uint32_t v = c->info().index;
          if ((!dirty[v] || u < v) && overlap(u, v))
            pairs.push_back({std::min(u, v), std::max(u, v), 0});
        }
      } while (++c != end);
    }
  }

  // --- one pair --------------------------------------------------------------------------------

  static bool inside_convex(const std::vector<Vec>& poly, std::size_t begin, std::size_t end,
                            const Vec& p, double tolerance) {
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t j = i + 1 == end ? begin : i + 1;
      const Vec& a = poly[i];
      const Vec& b = poly[j];
      const double ex = b.x - a.x, ey = b.y - a.y;
      const double c = ex * (p.y - a.y) - ey * (p.x - a.x);
      if (c < -tolerance * std::sqrt(ex * ex + ey * ey)) return false;
    }
    return true;
  }

  LocalDisk local_disk(std::uint32_t i) const {
    const Sample& s = samples_[i];
    const double x = s.x - origin_.x, y = s.y - origin_.y, r2 = s.r * s.r;
    return {x, y, r2, x * x + y * y - r2, i};
  }

  // The power cell of `c` (among c's candidate neighbours) clipped to the domain and to the
  // bounding box of c's disk (the void inside the cell lies in the disk).
  void owner_cell(const LocalDisk& c, const LocalDisk& other, std::vector<Vec>& poly) {
    const double r = std::sqrt(c.r2);
    const double x0 = std::max(-origin_.x, c.x - r),
                 x1 = std::min(domain_.width - origin_.x, c.x + r);
    const double y0 = std::max(-origin_.y, c.y - r),
                 y1 = std::min(domain_.height - origin_.y, c.y + r);
    poly.clear();
    if (!(x0 < x1 && y0 < y1)) return;
    poly.push_back({x0, y0});
    poly.push_back({x1, y0});
    poly.push_back({x1, y1});
    poly.push_back({x0, y1});
    clip_convex(poly, 2 * (other.x - c.x), 2 * (other.y - c.y), other.pw - c.pw, side_, clip_out_);
    for (const LocalDisk& j : near_) {
      if (poly.empty()) return;
      clip_convex(poly, 2 * (j.x - c.x), 2 * (j.y - c.y), j.pw - c.pw, side_, clip_out_);
    }
  }

  // Adds a corner; returns false when it proves that no replacement can exist: two corners
  // at least 2 r_max apart cannot both lie within r(o) <= r_max of one o. About 9 in 10 tried
  // pairs fail this way, so corners are computed cheapest first and the pair is dropped at the
  // first such corner instead of after all of them. The threshold is the cover margin's own
  // bound (both distances < r sqrt(1 - margin)), so this rejects only what judge() would.
  bool add_corner(double x, double y) {
    for (const Vec& c : corners_) {
      const double dx = c.x - x, dy = c.y - y;
      if (dx * dx + dy * dy >= reach2_) return false;
    }
    corners_.push_back({x, y});
    box_x0_ = std::min(box_x0_, x);
    box_x1_ = std::max(box_x1_, x);
    box_y0_ = std::min(box_y0_, y);
    box_y1_ = std::max(box_y1_, y);
    return true;
  }

  // Whether a disk of N other than `skip_a` and `skip_b` strictly covers x.
  bool covered_by_near(const Vec& x, std::uint32_t skip_a, std::uint32_t skip_b) const {
    for (const LocalDisk& k : near_) {
      if (k.index == skip_a || k.index == skip_b) continue;
      const double dx = x.x - k.x, dy = x.y - k.y;
      if (dx * dx + dy * dy < k.r2) return true;
    }
    return false;
  }

  // The corners of V ∩ cell = cell \ ∪_N D_k (see the top of the file): the cell's vertices
  // (here), the crossings of its edges with the circles (add_edge_crossings) and the
  // circle-circle intersections inside it (add_circle_crossings), each kept when no other disk
  // of N covers it. Together with the farthest-point test of `judge` these are every point
  // where |x - o| can be largest over the void. Each returns false as soon as add_corner
  // proves the pair cannot be replaced.
  bool add_cell_void(const std::vector<Vec>& cell) {
    for (const Vec& v : cell) {
      if (!covered_by_near(v, kNoIndex, kNoIndex) && !add_corner(v.x, v.y)) return false;
    }
    return true;
  }

  bool add_edge_crossings(const std::vector<Vec>& cell) {
    const std::size_t m = cell.size();
    for (std::size_t i = 0; i < m; ++i) {
      const Vec& a = cell[i];
      const Vec& b = cell[i + 1 == m ? 0 : i + 1];
      const double dx = b.x - a.x, dy = b.y - a.y;
      const double qa = dx * dx + dy * dy;
      if (qa == 0) continue;
      for (const LocalDisk& k : near_) {
        const double ax = a.x - k.x, ay = a.y - k.y;
        const double qb = 2 * (dx * ax + dy * ay);
        const double qc = ax * ax + ay * ay - k.r2;
        const double disc = qb * qb - 4 * qa * qc;
        if (disc < 0) continue;
        const double sq = std::sqrt(disc);
        // Numerically stable roots of qa t^2 + qb t + qc.
        const double qq = -0.5 * (qb + (qb >= 0 ? sq : -sq));
        const double roots[2] = {qq / qa, qq != 0 ? qc / qq : qq / qa};
        for (double t : roots) {
          if (!(t >= 0 && t <= 1)) continue;
          const Vec x{a.x + t * dx, a.y + t * dy};
          if (!covered_by_near(x, k.index, kNoIndex) && !add_corner(x.x, x.y)) return false;
        }
      }
    }
    return true;
  }

  // All circle-circle crossings inside cell(p) or cell(q), each computed once for both.
  bool add_circle_crossings() {
    for (std::size_t i = 0; i < near_.size(); ++i) {
      for (std::size_t j = i + 1; j < near_.size(); ++j) {
        if (!add_crossings(near_[i], near_[j], Region::cells)) return false;
      }
    }
    return true;
  }

  // Convex hull of corners_ into hull_ (monotone chain): covering the hull covers them all.
  void corner_hull() {
    convex_hull(corners_, hull_, hull_out_);
  }

  // Candidate o (global coordinates); returns the slack (> 0) when valid, else a value <= 0.
  double judge(double ox, double oy) {
    if (!domain_.contains(ox, oy)) return 0;
    const Vec o{ox - origin_.x, oy - origin_.y};
    if (!inside_convex(cell_p_, 0, cell_p_.size(), o, 0) &&
        !inside_convex(cell_q_, 0, cell_q_.size(), o, 0)) {
      return 0;
    }
    for (const LocalDisk& k : near_) {
      const double dx = o.x - k.x, dy = o.y - k.y;
      if (dx * dx + dy * dy < k.r2 * (1 + kConflictMargin)) return 0;
    }
    const double r = constant_radius_ > 0 ? constant_radius_ : field_.radius(ox, oy);
    const double limit = r * r * (1 - kCoverMargin);
    double worst = 0;
    for (const Vec& c : corners_) {
      const double dx = c.x - o.x, dy = c.y - o.y;
      worst = std::max(worst, dx * dx + dy * dy);
      if (worst >= limit) return 0;
    }
    // The farthest point of each circle from o, when it bounds the void.
    for (const LocalDisk& k : near_) {
      const double dx = k.x - o.x, dy = k.y - o.y;
      const double d = std::sqrt(dx * dx + dy * dy);
      const double rk = std::sqrt(k.r2);
      const Vec far{k.x + rk * dx / d, k.y + rk * dy / d};
      const double fx = far.x - o.x, fy = far.y - o.y;
      const double f2 = fx * fx + fy * fy;
      if (f2 <= worst) continue;  // farther corners are covered already
      // Tolerant inside tests: checking a point slightly outside only over-constrains.
      if ((inside_convex(cell_p_, 0, cell_p_.size(), far, tolerance_) ||
           inside_convex(cell_q_, 0, cell_q_.size(), far, tolerance_)) &&
          !covered_by_near(far, k.index, kNoIndex)) {
        worst = f2;
        if (worst >= limit) return 0;
      }
    }
    return limit - worst;
  }

  bool square_survives(double x0, double y0, double side) {
    const double x1 = x0 + side, y1 = y0 + side;
    if (x0 > domain_.width || y0 > domain_.height || x1 < 0 || y1 < 0) return false;
    const double lx0 = x0 - origin_.x, ly0 = y0 - origin_.y, lx1 = lx0 + side, ly1 = ly0 + side;
    for (const LocalDisk& k : near_) {
      const double fx = std::max(std::abs(lx0 - k.x), std::abs(lx1 - k.x));
      const double fy = std::max(std::abs(ly0 - k.y), std::abs(ly1 - k.y));
      if (fx * fx + fy * fy < k.r2) return false;  // inside a neighbour's disk
    }
    double rmax = constant_radius_;
    if (rmax == 0) {
      const Box clamped{std::max(x0, 0.0), std::max(y0, 0.0), std::min(x1, domain_.width),
                        std::min(y1, domain_.height)};
      rmax = field_.radius_range(clamped).max;
    }
    const double r2 = rmax * rmax;
    for (const Vec& c : hull_) {
      const double dx = std::max({lx0 - c.x, 0.0, c.x - lx1});
      const double dy = std::max({ly0 - c.y, 0.0, c.y - ly1});
      if (dx * dx + dy * dy >= r2) return false;  // no disk from here reaches this corner
    }
    return true;
  }

  // Flat-quadtree search for o inside the corners' box. Returns false when none was found.
  bool resample(Vec& found) {
    const double gx0 = box_x0_ + origin_.x, gy0 = box_y0_ + origin_.y;
    return quadtree_search(
        gx0, gy0, std::max(box_x1_ - box_x0_, box_y1_ - box_y0_), rng_, options_.placement,
        squares_, children_,
        [this](double x, double y, double side) { return square_survives(x, y, side); },
        [this](double x, double y) { return judge(x, y); }, found);
  }

  // N into near_, and into ring_ the pairs of N consecutive around p or q (the pairs whose
  // circles' crossing is most likely a corner: the paper's L_pq).
  void gather_neighbours(std::uint32_t p, std::uint32_t q) {
    near_.clear();
    ring_.clear();
    constexpr std::uint32_t kNone = kNoIndex;
    auto add = [&](std::uint32_t i, Vh v) -> std::uint32_t {
      if (i == p || i == q) return kNone;
      for (std::uint32_t j = 0; j < near_.size(); ++j) {
        if (near_[j].index == i) return j;
      }
      if (v == Vh()) {
        near_.push_back(local_disk(i));
      } else {
        // From the vertex, which is in cache already: samples_ is in input order, so reading
        // it here was a cache miss per neighbour. The weight is exactly r^2 (see build()).
        const WeightedPoint& w = v->point();
        const double x = w.x() - origin_.x, y = w.y() - origin_.y, r2 = w.weight();
        near_.push_back({x, y, r2, x * x + y * y - r2, i});
      }
      return static_cast<std::uint32_t>(near_.size() - 1);
    };
    if (rt_.dimension() < 2) {
      for (std::uint32_t i = 0; i < samples_.size(); ++i) {
        if (alive_[i]) add(i, Vh());
      }
      return;
    }
    for (int side = 0; side < 2; ++side) {
      const std::uint32_t c = side == 0 ? p : q;
      const Vh other = handles_[side == 0 ? q : p];
      std::vector<std::pair<std::uint32_t, std::uint32_t>>& list = side_ring_[side];
      list.clear();
      // Started at the other vertex of the pair, so that the list runs around c from one side
      // of the edge pq to the other; its middle is the part of the ring farthest from it.
      Rt::Vertex_circulator v = rt_.incident_vertices(handles_[c]), end = v;
      do {
        if (v == other) break;
      } while (++v != end);
      end = v;
      std::uint32_t previous = kNone;
      do {
        const std::uint32_t j = rt_.is_infinite(v) ? kNone : add(v->info().index, v);
        if (j != kNone && previous != kNone) list.push_back({previous, j});
        previous = j;
      } while (++v != end);
    }
    // The two far ends first, alternating between p's side and q's: when the void is too
    // long to be covered, as for about 9 in 10 pairs, a corner near each end rejects it.
    const std::size_t n0 = side_ring_[0].size(), n1 = side_ring_[1].size();
    for (std::size_t step = 0; step < std::max(n0, n1); ++step) {
      for (int side = 0; side < 2; ++side) {
        const auto& list = side_ring_[side];
        const std::size_t n = list.size();
        if (step >= n) continue;
        // Middle out: mid, mid + 1, mid - 1, mid + 2, ...
        const std::size_t mid = n / 2;
        const std::size_t k = (step + 1) / 2;
        ring_.push_back(step % 2 == 1 ? list[mid + k < n ? mid + k : mid - k]
                                      : list[mid >= k ? mid - k : mid + k]);
      }
    }
  }

  // The crossings of the circles of ring_ pairs that are void corners; false as soon as
  // add_corner rejects. A cheap first pass, before any cell is computed: most rejected pairs
  // are rejected here.
  bool add_ring_crossings(const LocalDisk& dp, const LocalDisk& dq) {
    ring_p_ = &dp;
    ring_q_ = &dq;
    for (const auto& [a, b] : ring_) {
      if (!add_crossings(near_[a], near_[b], Region::disks)) return false;
    }
    return true;
  }

  // Whether x, a point covered by no disk of N, lies in cell(p) ∪ cell(q) (clipped to the
  // domain), without the cells: all of p's and q's power-diagram neighbours are in N, so with
  // pow_k(x) >= 0 for every k in N, x is in one of the two cells iff pow_p(x) <= 0 or
  // pow_q(x) <= 0, i.e. iff it lies in D_p ∪ D_q. Tolerant like the cell tests of the full
  // pass, so that the ring's corners are (up to rounding) a subset of the full set.
  bool in_pair_region(const Vec& x) const {
    if (x.x < -origin_.x - tolerance_ || x.y < -origin_.y - tolerance_ ||
        x.x > domain_.width - origin_.x + tolerance_ ||
        x.y > domain_.height - origin_.y + tolerance_) {
      return false;
    }
    for (const LocalDisk* c : {ring_p_, ring_q_}) {
      const double dx = x.x - c->x, dy = x.y - c->y;
      if (dx * dx + dy * dy <= c->r2 * (1 + kInsideTolerance)) return true;
    }
    return false;
  }

  // Where add_crossings looks for void points: in the clipped cells (exact for any input), or
  // in D_p ∪ D_q and the domain (the same for a maximal input; needs no cells).
  enum class Region { cells, disks };

  // The crossings of circles k and l that are void corners (covered by no other disk of N and
  // inside `region`).
  bool add_crossings(const LocalDisk& k, const LocalDisk& l, Region region) {
    const double rk = std::sqrt(k.r2);
    const double ex = l.x - k.x, ey = l.y - k.y;
    const double d2 = ex * ex + ey * ey;
    const double rl = std::sqrt(l.r2);
    if (d2 >= (rk + rl) * (rk + rl) || d2 <= (rk - rl) * (rk - rl)) return true;
    const double d = std::sqrt(d2);
    const double along = (d2 + k.r2 - l.r2) / (2 * d);
    const double h = std::sqrt(std::max(0.0, k.r2 - along * along));
    const double ux = ex / d, uy = ey / d;
    const double bx = k.x + along * ux, by = k.y + along * uy;
    for (double sign : {1.0, -1.0}) {
      const Vec x{bx - sign * h * uy, by + sign * h * ux};
      const bool inside = region == Region::cells
                              ? inside_convex(cell_p_, 0, cell_p_.size(), x, tolerance_) ||
                                    inside_convex(cell_q_, 0, cell_q_.size(), x, tolerance_)
                              : in_pair_region(x);
      if (!inside) continue;
      if (!covered_by_near(x, k.index, l.index) && !add_corner(x.x, x.y)) return false;
    }
    return true;
  }

  Outcome try_pair(std::uint32_t p, std::uint32_t q, std::vector<std::uint8_t>& dirty) {
    const Sample& sp = samples_[p];
    const Sample& sq = samples_[q];
    origin_ = {0.5 * (sp.x + sq.x), 0.5 * (sp.y + sq.y)};
    gather_neighbours(p, q);
    const LocalDisk dp = local_disk(p), dq = local_disk(q);
    corners_.clear();
    box_x0_ = box_y0_ = std::numeric_limits<double>::infinity();
    box_x1_ = box_y1_ = -std::numeric_limits<double>::infinity();
    tolerance_ = kInsideTolerance * (sp.r + sq.r);
    double r_max = constant_radius_;
    if (r_max == 0) {
      // o is only accepted inside cell(p) ∪ cell(q), which lies in the disks' boxes.
      const Box box{std::max(0.0, std::min(sp.x - sp.r, sq.x - sq.r)),
                    std::max(0.0, std::min(sp.y - sp.r, sq.y - sq.r)),
                    std::min(domain_.width, std::max(sp.x + sp.r, sq.x + sq.r)),
                    std::min(domain_.height, std::max(sp.y + sp.r, sq.y + sq.r))};
      r_max = field_.radius_range(box).max;
    }
    reach2_ = 4 * r_max * r_max * (1 - kCoverMargin);
    // Likeliest corners first, so that most pairs are rejected early. For a maximal input the
    // ring's corners are a subset of the full set, which is recomputed from scratch for pairs
    // that pass; otherwise the ring can only reject more, never accept what the full set would
    // not.
    if (!add_ring_crossings(dp, dq)) return Outcome::kept;
    owner_cell(dp, dq, cell_p_);
    owner_cell(dq, dp, cell_q_);
    corners_.clear();
    box_x0_ = box_y0_ = std::numeric_limits<double>::infinity();
    box_x1_ = box_y1_ = -std::numeric_limits<double>::infinity();
    if (!add_cell_void(cell_p_) || !add_cell_void(cell_q_) || !add_edge_crossings(cell_p_) ||
        !add_edge_crossings(cell_q_) || !add_circle_crossings()) {
      return Outcome::kept;
    }
    Vec o{};
    bool replace_by_nothing = corners_.empty();  // the pair covers nothing alone
    if (!replace_by_nothing) {
      corner_hull();
      if (!resample(o)) return Outcome::kept;
    }
    // Accept: retriangulate locally (CGAL removes and inserts; both stay within the void).
    rt_.remove(handles_[p]);
    rt_.remove(handles_[q]);
    alive_[p] = alive_[q] = 0;
    handles_[p] = handles_[q] = Vh();
    for (const LocalDisk& k : near_) dirty[k.index] = 1;
    Rt::Face_handle hint;
    if (!near_.empty()) hint = handles_[near_.front().index]->face();
    if (!replace_by_nothing) {
      const double r = constant_radius_ > 0 ? constant_radius_ : field_.radius(o.x, o.y);
      const std::uint32_t index = static_cast<std::uint32_t>(samples_.size());
      samples_.push_back({o.x, o.y, r});
      Vh v = rt_.insert(WeightedPoint(BarePoint(o.x, o.y), r * r),
                        rt_.dimension() >= 2 ? hint : Rt::Face_handle());
      v->info().index = index;
      handles_.push_back(v);
      alive_.push_back(1);
      dirty.push_back(1);
      drop_hidden();
    }
    return replace_by_nothing ? Outcome::removed : Outcome::replaced;
  }

  const SizingField& field_;
  const SiftOptions& options_;
  Domain domain_;
  Rng rng_;
  double constant_radius_ = 0;  // > 0 when the field is constant: saves the field calls
  std::vector<Sample> samples_;
  std::vector<std::uint8_t> alive_;
  std::vector<Vh> handles_;
  Rt rt_;
  std::size_t hidden_dropped_ = 0;

  // Scratch of one pair, reused so that a pair allocates nothing once warm.
  Vec origin_;
  std::vector<LocalDisk> near_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ring_;  // positions in near_
  std::vector<std::pair<std::uint32_t, std::uint32_t>> side_ring_[2];
  const LocalDisk* ring_p_ = nullptr;  // the pair, for in_pair_region
  const LocalDisk* ring_q_ = nullptr;
  std::vector<Vec> cell_p_, cell_q_, clip_out_, corners_, hull_, hull_out_;
  std::vector<double> side_;
  double tolerance_ = 0;  // for point-in-cell tests of void points, relative to the radii
  double reach2_ = 0;     // corners this far apart (squared) cannot be covered by one disk
  std::vector<Square> squares_, children_;
  double box_x0_ = 0, box_y0_ = 0, box_x1_ = 0, box_y1_ = 0;
};

// --- constant radius: a grid instead of the triangulation ------------------------------------
//
// When every disk has the same radius r (the field is constant and so are the input's radii),
// sifting needs no triangulation. A background grid of cell side just under r / sqrt(2) holds
// at most one sample per cell (two points in one cell are closer than r: a conflict), so
// updating it after a replacement is two stores and a load, and the disks that can bound a
// pair's void are found by scanning the cells within 2 r of p and q.
//
// The void, exactly and for any input. Removing p and q uncovers only points of D_p ∪ D_q, and
// among those exactly the ones no disk of N = {k : |x_k - x_p| < 2r or |x_k - x_q| < 2r}
// covers (no other disk reaches D_p ∪ D_q):
//   V = (closed D_p ∪ D_q) ∩ domain \ ∪_{k in N} D_k.
// Its boundary is made of arcs of the circles of N ∪ {p, q} and of pieces of the rectangle's
// sides. |x - o| is convex along a side and unimodal along a circle, so its maximum over V is
// at a corner (a crossing of two circles, of a circle and a side, or a rectangle corner, each
// in V) or at the farthest point of a circle from o when that point is in V; for every circle
// of N that point is r + |x_k - o| > r away, so a valid o has none of them in V. With the
// input conflict-free, p and q themselves lie in V, so V is never empty here.
// o itself is drawn in D_p ∪ D_q outside every disk of N: no other disk comes within r of it.

// Pseudo-angle of (x, y) in [0, 4), monotone in the true angle.
// Without branches on the quadrant (the angles are random: a branch mispredicts half the time),
// and exactly the values of the quadrant formulas y / (x + y), 1 - x / (-x + y),
// 2 - y / (-x - y), 3 + x / (x - y): the denominator is |x| + |y| in all four, and negating a
// numerator or a quotient is exact.
double diamond_angle(double x, double y) {
  if (x == 0 && y == 0) return 0;
  const bool upper = y >= 0, right = x >= 0;
  const double d = std::abs(x) + std::abs(y);
  // The numerator is y in the first and third quadrants, x in the others (selected with masks:
  // the compiler branches on a selection of doubles).
  const std::uint64_t pick_y = std::uint64_t(0) - std::uint64_t(upper == right);
  const double num = std::bit_cast<double>((std::bit_cast<std::uint64_t>(y) & pick_y) |
                                           (std::bit_cast<std::uint64_t>(x) & ~pick_y));
  const double t = std::bit_cast<double>(std::bit_cast<std::uint64_t>(num / d) ^
                                         (std::uint64_t(!right) << 63));
  return double(2 * int(!upper) + int(upper != right)) + t;
}

class GridSifter {
 public:
  GridSifter(detail::HugeVector<Sample>&& samples, double r, Domain domain,
             const SiftOptions& options)
      : options_(options), domain_(domain), rng_(options.seed), r_(r), r2_(r * r),
        samples_(std::move(samples)) {
    reach2_ = 4 * r2_ * (1 - kCoverMargin);
    // Slightly enlarged, so that a disk left out of N is certainly more than r(1 + margin)
    // from any o inside D_p ∪ D_q.
    gather2_ = 4 * r2_ * (1 + 1e-6);
    cell_ = r / std::sqrt(2.0) * (1 - 1e-9);
    inv_cell_ = 1 / cell_;
    columns_ = static_cast<std::size_t>(domain_.width * inv_cell_) + 1;
    rows_ = static_cast<std::size_t>(domain_.height * inv_cell_) + 1;
    strip_rows_ = static_cast<std::size_t>(std::ceil(kSweepStrip * r * inv_cell_));
    // The most cells a scan can meet: 6 r (1 + 1e-6) wide for a pair, 4 r for partners.
    const std::size_t pair_side = static_cast<std::size_t>(6.00001 * r * inv_cell_) + 3;
    const std::size_t partner_side = static_cast<std::size_t>(4.00001 * r * inv_cell_) + 3;
    // ... and 8 r for the candidates shared by u's partners.
    const std::size_t shared_side = static_cast<std::size_t>(8.00002 * r * inv_cell_) + 3;
    near_storage_.resize(std::max(pair_side * pair_side, shared_side * shared_side));
    shared_storage_.resize(shared_side * shared_side);
    partner_storage_.resize(2 * partner_side * partner_side);
  }

  // Fills the grid; false when the grid would be too large for the input or two samples share
  // a cell (a conflict, which the triangulation path handles).
  bool build() {
    const double cells = double(columns_) * double(rows_);
    if (cells > 64.0 * double(samples_.size()) + 4096 || cells >= double(kNoIndex)) return false;
    grid_.assign(columns_ * rows_, Slot{});
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      Slot& s = grid_[cell_of(samples_[i].x, samples_[i].y)];
      if (s.index != kNoIndex) return false;
      s = {samples_[i].x, samples_[i].y, static_cast<std::uint32_t>(i), 1, 0};
    }
    alive_.reserve(samples_.capacity());
    alive_.assign(samples_.size(), 1);
    return true;
  }

  std::vector<Sample> run(SiftStats& stats) {
    stats = {};
    stats.points_in = samples_.size();
    while (true) {
      const std::size_t tried = stats.pairs_tried;
      ++stats.passes;
      if (options_.order == PairOrder::sweep) {
        sweep_pass(stats);
      } else {
        sorted_pass(stats);
      }
      if (stats.pairs_tried == tried) {
        --stats.passes;
        break;
      }
      for (Slot& slot : grid_) {
        slot.dirty = slot.next_dirty;
        slot.next_dirty = 0;
      }
    }
    if (options_.validate_triangulation) stats.triangulation_valid = grid_valid();
    std::vector<Sample> out;
    out.reserve(static_cast<std::size_t>(std::count(alive_.begin(), alive_.end(), 1)));
    detail::advise_huge_pages(out.data(), out.capacity() * sizeof(Sample));
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      if (alive_[i]) out.push_back(samples_[i]);
    }
    stats.points_out = out.size();
    if (options_.progress) options_.progress(1.0);
    return out;
  }

 private:
  // An empty cell lies far away, so that scans test distances without branching on it.
  // The flags live in the cell too: samples_ is in input order, so a per-sample array costs a
  // cache miss per look-up.
  struct Slot {
    double x = 1e150, y = 1e150;
    std::uint32_t index = kNoIndex;  // into samples_
    std::uint8_t dirty = 0;          // to be visited in this pass
    std::uint8_t next_dirty = 0;     // ... in the next one
  };
  struct Disk {  // relative to the pair's midpoint
    double x, y;
    std::uint32_t index;  // its cell, which identifies it
    float angle;
  };

  std::size_t column_of(double x) const {
    return std::min(columns_ - 1, static_cast<std::size_t>(std::max(0.0, x * inv_cell_)));
  }
  std::size_t row_of(double y) const {
    return std::min(rows_ - 1, static_cast<std::size_t>(std::max(0.0, y * inv_cell_)));
  }
  std::size_t cell_of(double x, double y) const { return row_of(y) * columns_ + column_of(x); }

  // Position of a cell in the sweep: strips of strip_rows_ rows bottom to top, each swept
  // column by column from left to right, each column bottom to top.
  std::uint64_t sweep_key(double x, double y) const {
    const std::size_t cx = column_of(x), cy = row_of(y);
    const std::size_t strip = cy / strip_rows_;
    return (std::uint64_t(strip) * columns_ + cx) * strip_rows_ + (cy - strip * strip_rows_);
  }

  bool grid_valid() const {
    std::size_t alive = 0, occupied = 0;
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      if (!alive_[i]) continue;
      ++alive;
      const Slot& s = grid_[cell_of(samples_[i].x, samples_[i].y)];
      if (s.index != i || s.x != samples_[i].x || s.y != samples_[i].y) return false;
    }
    for (const Slot& s : grid_) occupied += s.index != kNoIndex;
    return alive == occupied;
  }

  // The partners v of u that can possibly be replaced with it (|u - v| < 2 r: both centres
  // lie in the void), for which `take(v)` holds, in grid order.
  template <class Take>
  void partners(std::uint32_t u, double ux, double uy, Take&& take) {
    const double reach = 2 * r_;
    const std::size_t cx0 = column_of(ux - reach), cx1 = column_of(ux + reach);
    const std::size_t cy0 = row_of(uy - reach), cy1 = row_of(uy + reach);
    Slot* out = partner_storage_.data();
    std::size_t n = 0;
    for (std::size_t cy = cy0; cy <= cy1; ++cy) {
      const Slot* row = &grid_[cy * columns_];
      for (std::size_t cx = cx0; cx <= cx1; ++cx) {
        const Slot& s = row[cx];
        const double dx = s.x - ux, dy = s.y - uy;
        out[n] = s;
        n += (dx * dx + dy * dy < reach2_) & (s.index != u);
      }
    }
    around_ = std::span<const Slot>(out, n);
    Slot* taken = out + n;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (take(out[i])) taken[kept++] = out[i];
    }
    partners_ = std::span<const Slot>(taken, kept);
  }

  // A rejection of (u, v) from around_ (the samples within 2 r of u) alone, before the full
  // gather: the crossing of the two circles angularly next to the ray from u away from v, if
  // it lies in D_u and no other disk covers it, is a point of the void (every disk that could
  // cover a point of D_u is within 2 r of u), and so is v's centre; too far apart, no disk
  // covers both. Rejects about half of the pairs.
  bool far_end_rejects(const Slot& u, const Slot& v) const {
    const double ax = u.x - v.x, ay = u.y - v.y;
    std::size_t first = around_.size(), last = around_.size();
    float first_angle = 5, last_angle = -1;
    for (std::size_t i = 0; i < around_.size(); ++i) {
      const Slot& w = around_[i];
      if (w.index == v.index) continue;
      const double x = w.x - u.x, y = w.y - u.y;
      const float angle = static_cast<float>(diamond_angle(x * ax + y * ay, y * ax - x * ay));
      if (angle < first_angle) first_angle = angle, first = i;
      if (angle > last_angle) last_angle = angle, last = i;
    }
    if (first == around_.size() || first == last) return false;
    const Slot& a = around_[first];
    const Slot& b = around_[last];
    const double ex = b.x - a.x, ey = b.y - a.y, d2 = ex * ex + ey * ey;
    if (d2 >= 4 * r2_ || d2 == 0) return false;
    const double h = std::sqrt(std::max(0.0, r2_ / d2 - 0.25));
    const double mx = 0.5 * (a.x + b.x) - u.x, my = 0.5 * (a.y + b.y) - u.y;
    const double inner = r2_ * (1 - kInsideTolerance);
    for (double sign : {1.0, -1.0}) {
      const double x = mx - sign * h * ey, y = my + sign * h * ex;  // relative to u
      if (x * x + y * y > r2_) continue;
      const double gx = x + u.x, gy = y + u.y;
      if (!domain_.contains(gx, gy)) continue;
      const double vx = gx - v.x, vy = gy - v.y;
      if (vx * vx + vy * vy < reach2_) continue;
      bool covered = false;
      for (const Slot& w : around_) {
        if (w.index == v.index || w.index == a.index || w.index == b.index) continue;
        const double dx = gx - w.x, dy = gy - w.y;
        covered |= dx * dx + dy * dy < inner;
      }
      if (!covered) return true;
    }
    return false;
  }

  void report(double fraction, const SiftStats& stats) {
    if (!options_.progress) return;
    const double f = 1.0 - (1.0 - fraction) / double(stats.passes * stats.passes);
    reported_ = std::max(reported_, std::min(0.99, f));
    options_.progress(reported_);
  }

  void count(Outcome outcome, SiftStats& stats) {
    ++stats.pairs_tried;
    if (outcome == Outcome::replaced) ++stats.pairs_replaced;
  }

  // One sweep: every dirty sample in sweep order, with its partners that are clean or come
  // later in the sweep (a pair of two dirty samples is tried once, from the first).
  void sweep_pass(SiftStats& stats) {
    const std::size_t strips = (rows_ + strip_rows_ - 1) / strip_rows_;
    std::size_t visited = 0;
    for (std::size_t strip = 0; strip < strips; ++strip) {
      const std::size_t y0 = strip * strip_rows_, y1 = std::min(rows_, y0 + strip_rows_);
      for (std::size_t cx = 0; cx < columns_; ++cx) {
        for (std::size_t cy = y0; cy < y1; ++cy) {
          const Slot su = grid_[cy * columns_ + cx];
          const std::uint32_t u = su.index;
          if (u == kNoIndex || !su.dirty) continue;
          if (options_.progress && (++visited & 4095) == 0) {
            report(double(cy * columns_ + cx) / double(grid_.size()), stats);
          }
          const std::uint64_t key = sweep_key(su.x, su.y);
          partners(u, su.x, su.y, [&](const Slot& v) {
            return !v.dirty || sweep_key(v.x, v.y) > key;
          });
          // Only a replacement changes the grid, and it removes u: the partners stay valid,
          // and so do the candidates of N, gathered once for all of u's partners.
          bool gathered = false;
          for (const Slot& v : partners_) {
            if (far_end_rejects(su, v)) {
              ++stats.pairs_tried;
              continue;
            }
            if (!gathered) {
              gather_shared(su);
              gathered = true;
            }
            const Outcome outcome = try_pair(su, v, true);
            count(outcome, stats);
            if (outcome != Outcome::kept) break;
          }
        }
      }
    }
  }

  // The other orders: all pairs with a dirty end, sorted, then tried.
  void sorted_pass(SiftStats& stats) {
    pairs_.clear();
    for (std::uint32_t u = 0; u < samples_.size(); ++u) {
      if (!alive_[u] || !grid_[cell_of(samples_[u].x, samples_[u].y)].dirty) continue;
      partners(u, samples_[u].x, samples_[u].y,
               [&](const Slot& v) { return !v.dirty || u < v.index; });
      for (const Slot& s : partners_) {
        pairs_.push_back({std::min(u, s.index), std::max(u, s.index), 0});
      }
    }
    auto by_key = [](const PairKey& a, const PairKey& b) {
      if (a.key != b.key) return a.key < b.key;
      if (a.u != b.u) return a.u < b.u;
      return a.v < b.v;
    };
    if (options_.order == PairOrder::shortest_first) {
      for (PairKey& p : pairs_) {
        const double dx = samples_[p.u].x - samples_[p.v].x;
        const double dy = samples_[p.u].y - samples_[p.v].y;
        p.key = dx * dx + dy * dy;
      }
      std::sort(pairs_.begin(), pairs_.end(), by_key);
    } else {
      std::sort(pairs_.begin(), pairs_.end(), by_key);
      Rng shuffle = Rng::derive(options_.seed, 1000 + stats.passes);
      for (std::size_t i = pairs_.size(); i > 1; --i) {
        std::swap(pairs_[i - 1], pairs_[shuffle.below(i)]);
      }
    }
    for (std::size_t i = 0; i < pairs_.size(); ++i) {
      const PairKey& pair = pairs_[i];
      if (options_.progress && (i & 4095) == 0) report(double(i) / double(pairs_.size()), stats);
      if (!alive_[pair.u] || !alive_[pair.v]) continue;
      const Sample& a = samples_[pair.u];
      const Sample& b = samples_[pair.v];
      count(try_pair({a.x, a.y, pair.u}, {b.x, b.y, pair.v}), stats);
    }
  }

  // --- one pair --------------------------------------------------------------------------------

  // Whether x (relative to the midpoint) may lie in the closed void: in the domain, in the
  // closed D_p ∪ D_q and not strictly inside a disk of N other than skip_a, skip_b. Tolerant
  // both ways, so that a point near a border counts as in the void: a corner too many only
  // over-constrains o.
  bool in_void(double x, double y, std::uint32_t skip_a, std::uint32_t skip_b) const {
    if (x < dom_x0_ - tolerance_ || x > dom_x1_ + tolerance_ || y < dom_y0_ - tolerance_ ||
        y > dom_y1_ + tolerance_) {
      return false;
    }
    const double outer = r2_ * (1 + kInsideTolerance);
    const double px = x - p_.x, py = y - p_.y, qx = x + p_.x, qy = y + p_.y;  // q = -p
    // One branch per test (`&`, not `&&`): the outcomes are random.
    if ((px * px + py * py > outer) & (qx * qx + qy * qy > outer)) return false;
    const double inner = r2_ * (1 - kInsideTolerance);
    for (const Disk& k : near_) {
      const double dx = x - k.x, dy = y - k.y;
      if ((dx * dx + dy * dy < inner) & (k.index != skip_a) & (k.index != skip_b)) return false;
    }
    return true;
  }

  // See GridSifter's add_corner twin in Sifter: false when two points of the void are too far
  // apart for one disk; p's and q's centres are in the void too and checked against.
  bool add_corner(double x, double y) {
    for (const Vec& c : corners_) {
      const double dx = c.x - x, dy = c.y - y;
      if (dx * dx + dy * dy >= reach2_) return false;
    }
    for (const Vec& c : {p_, Vec{-p_.x, -p_.y}}) {
      const double dx = c.x - x, dy = c.y - y;
      if (dx * dx + dy * dy >= reach2_) return false;
    }
    corners_.push_back({x, y});
    box_x0_ = std::min(box_x0_, x);
    box_x1_ = std::max(box_x1_, x);
    box_y0_ = std::min(box_y0_, y);
    box_y1_ = std::max(box_y1_, y);
    return true;
  }

  // The crossings of two circles of radius r centred at a and b that lie in the void.
  bool add_crossings(const Vec& a, const Vec& b, std::uint32_t ia, std::uint32_t ib) {
    const double ex = b.x - a.x, ey = b.y - a.y;
    const double d2 = ex * ex + ey * ey;
    if (d2 >= 4 * r2_ || d2 == 0) return true;
    const double h = std::sqrt(std::max(0.0, r2_ / d2 - 0.25));  // half chord / d
    const double mx = a.x + 0.5 * ex, my = a.y + 0.5 * ey;
    if (in_void(mx - h * ey, my + h * ex, ia, ib) && !add_corner(mx - h * ey, my + h * ex)) {
      return false;
    }
    if (in_void(mx + h * ey, my - h * ex, ia, ib) && !add_corner(mx + h * ey, my - h * ex)) {
      return false;
    }
    return true;
  }

  // The crossings of circle c with the rectangle's sides, and the rectangle's corners, that
  // lie in the void.
  bool add_border_corners() {
    auto side = [&](const Vec& c, std::uint32_t index) {
      for (double x : {dom_x0_, dom_x1_}) {
        const double dx = x - c.x, h2 = r2_ - dx * dx;
        if (h2 < 0) continue;
        const double h = std::sqrt(h2);
        for (double y : {c.y - h, c.y + h}) {
          if (in_void(x, y, index, kNoIndex) && !add_corner(x, y)) return false;
        }
      }
      for (double y : {dom_y0_, dom_y1_}) {
        const double dy = y - c.y, h2 = r2_ - dy * dy;
        if (h2 < 0) continue;
        const double h = std::sqrt(h2);
        for (double x : {c.x - h, c.x + h}) {
          if (in_void(x, y, index, kNoIndex) && !add_corner(x, y)) return false;
        }
      }
      return true;
    };
    for (double x : {dom_x0_, dom_x1_}) {
      for (double y : {dom_y0_, dom_y1_}) {
        if (in_void(x, y, kNoIndex, kNoIndex) && !add_corner(x, y)) return false;
      }
    }
    if (!side(p_, kNoIndex) || !side(Vec{-p_.x, -p_.y}, kNoIndex)) return false;
    for (const Disk& k : near_) {
      if (!side(Vec{k.x, k.y}, k.index)) return false;
    }
    return true;
  }

  // Every corner of the void (see above); false as soon as two are too far apart. First the
  // crossings of angular neighbours around the midpoint nearest the axis through p and q (the
  // void's far ends, where about 9 in 10 pairs are rejected), then everything else.
  bool find_corners() {
    const std::size_t n = near_.size();
    const double len = std::sqrt(p_.x * p_.x + p_.y * p_.y);
    const double ux = p_.x / len, uy = p_.y / len;
    // The pairs of angular neighbours across the axis, at both ends, before any sorting: they
    // reject about 6 in 10 pairs.
    std::size_t first = 0, last = 0, below_pi = n, above_pi = n;
    for (std::size_t i = 0; i < n; ++i) {
      Disk& k = near_[i];
      k.angle = static_cast<float>(diamond_angle(k.x * ux + k.y * uy, k.x * -uy + k.y * ux));
      if (k.angle < near_[first].angle) first = i;
      if (k.angle > near_[last].angle) last = i;
      if (k.angle < 2 && (below_pi == n || k.angle > near_[below_pi].angle)) below_pi = i;
      if (k.angle >= 2 && (above_pi == n || k.angle < near_[above_pi].angle)) above_pi = i;
    }
    std::uint32_t done[2][2] = {{kNoIndex, kNoIndex}, {kNoIndex, kNoIndex}};
    if (n >= 2) {
      done[0][0] = near_[last].index;
      done[0][1] = near_[first].index;
      if (!add_crossings({near_[last].x, near_[last].y}, {near_[first].x, near_[first].y},
                         near_[last].index, near_[first].index)) {
        return false;
      }
    }
    if (below_pi != n && above_pi != n && n >= 3) {
      done[1][0] = near_[below_pi].index;
      done[1][1] = near_[above_pi].index;
      if (!add_crossings({near_[below_pi].x, near_[below_pi].y},
                         {near_[above_pi].x, near_[above_pi].y}, near_[below_pi].index,
                         near_[above_pi].index)) {
        return false;
      }
    }
    std::sort(near_.begin(), near_.end(), [](const Disk& a, const Disk& b) {
      return a.angle < b.angle || (a.angle == b.angle && a.index < b.index);
    });
    ring_.clear();
    if (n >= 2) {
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t j = i + 1 == n ? 0 : i + 1;
        double mid = 0.5 * (double(near_[i].angle) + double(near_[j].angle) + (j == 0 ? 4 : 0));
        if (mid >= 4) mid -= 4;
        const double axis = std::min({mid, std::abs(mid - 2), 4 - mid});
        ring_.push_back({axis, static_cast<std::uint32_t>(i)});
        if (n == 2) break;
      }
      std::sort(ring_.begin(), ring_.end());
      for (const auto& [axis, i] : ring_) {
        const Disk& a = near_[i];
        const Disk& b = near_[i + 1 == n ? 0 : i + 1];
        if ((a.index == done[0][0] && b.index == done[0][1]) ||
            (a.index == done[1][0] && b.index == done[1][1])) {
          continue;
        }
        if (!add_crossings({a.x, a.y}, {b.x, b.y}, a.index, b.index)) return false;
      }
    }
    const Vec q{-p_.x, -p_.y};
    if (!add_crossings(p_, q, kNoIndex, kNoIndex)) return false;
    for (const Disk& k : near_) {
      if (!add_crossings(p_, {k.x, k.y}, k.index, kNoIndex) ||
          !add_crossings(q, {k.x, k.y}, k.index, kNoIndex)) {
        return false;
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 2; j < n; ++j) {
        if (i == 0 && j + 1 == n) continue;  // angular neighbours: done
        if (!add_crossings({near_[i].x, near_[i].y}, {near_[j].x, near_[j].y}, near_[i].index,
                           near_[j].index)) {
          return false;
        }
      }
    }
    const double extent = len + r_ + tolerance_;
    if (-extent < dom_x0_ || extent > dom_x1_ || -extent < dom_y0_ || extent > dom_y1_) {
      if (!add_border_corners()) return false;
    }
    return true;
  }

  // Candidate o (global coordinates); the slack (> 0) when valid, else a value <= 0.
  double judge(double ox, double oy) {
    if (!domain_.contains(ox, oy)) return 0;
    const Vec o{ox - origin_.x, oy - origin_.y};
    {
      const double px = o.x - p_.x, py = o.y - p_.y, qx = o.x + p_.x, qy = o.y + p_.y;
      if (px * px + py * py >= r2_ && qx * qx + qy * qy >= r2_) return 0;
    }
    const double apart = r2_ * (1 + kConflictMargin);
    for (const Disk& k : near_) {
      const double dx = o.x - k.x, dy = o.y - k.y;
      if (dx * dx + dy * dy < apart) return 0;
    }
    const double limit = r2_ * (1 - kCoverMargin);
    double worst = 0;
    for (const Vec& c : corners_) {
      const double dx = c.x - o.x, dy = c.y - o.y;
      worst = std::max(worst, dx * dx + dy * dy);
      if (worst >= limit) return 0;
    }
    // The farthest point of each circle from o is more than r away: none may be in the void.
    auto far_in_void = [&](double cx, double cy, std::uint32_t index) {
      const double dx = cx - o.x, dy = cy - o.y;
      const double d2 = dx * dx + dy * dy;
      if (!(d2 > 1e-24 * r2_)) return true;
      const double s = r_ / std::sqrt(d2);
      return in_void(cx + s * dx, cy + s * dy, index, kNoIndex);
    };
    if (far_in_void(p_.x, p_.y, kNoIndex) || far_in_void(-p_.x, -p_.y, kNoIndex)) return 0;
    for (const Disk& k : near_) {
      if (far_in_void(k.x, k.y, k.index)) return 0;
    }
    return limit - worst;
  }

  bool square_survives(double x0, double y0, double side) const {
    const double x1 = x0 + side, y1 = y0 + side;
    if (x0 > domain_.width || y0 > domain_.height || x1 < 0 || y1 < 0) return false;
    const double lx0 = x0 - origin_.x, ly0 = y0 - origin_.y, lx1 = lx0 + side, ly1 = ly0 + side;
    for (const Disk& k : near_) {
      const double fx = std::max(std::abs(lx0 - k.x), std::abs(lx1 - k.x));
      const double fy = std::max(std::abs(ly0 - k.y), std::abs(ly1 - k.y));
      if (fx * fx + fy * fy < r2_) return false;  // inside a neighbour's disk
    }
    for (const Vec& c : hull_) {
      const double dx = std::max({lx0 - c.x, 0.0, c.x - lx1});
      const double dy = std::max({ly0 - c.y, 0.0, c.y - ly1});
      if (dx * dx + dy * dy >= r2_) return false;  // no disk from here reaches this corner
    }
    return true;
  }

  // Convex hull of corners_ into hull_ (monotone chain): covering the hull covers them all.
  void corner_hull() {
    convex_hull(corners_, hull_, hull_out_);
  }

  // Flat-quadtree search for o inside the corners' box, as in Sifter::resample, cut to where
  // o can be within reach of the extreme corners (it must cover them all).
  bool resample(Vec& found) {
    double x0 = box_x0_, y0 = box_y0_, x1 = box_x1_, y1 = box_y1_;
    if (!cut_to_reach(x0, y0, x1, y1, r_)) return false;
    const double gx0 = x0 + origin_.x, gy0 = y0 + origin_.y;
    return quadtree_search(
        gx0, gy0, std::max(x1 - x0, y1 - y0), rng_, options_.placement, squares_, children_,
        [this](double x, double y, double side) { return square_survives(x, y, side); },
        [this](double x, double y) { return judge(x, y); }, found);
  }

  // The occupied cells within 4 r of u (a little more), into shared_: every disk within 2 r
  // of u or of a partner of u (which is within 2 r of u).
  void gather_shared(const Slot& u) {
    Disk* out = shared_storage_.data();
    std::size_t n = 0;
    const double reach = 4 * r_ * (1 + 2e-6), reach2 = reach * reach, slack = 1e-6 * r_;
    const std::size_t cy0 = row_of(u.y - reach), cy1 = row_of(u.y + reach);
    for (std::size_t cy = cy0; cy <= cy1; ++cy) {
      const double row_y0 = double(cy) * cell_ - slack, row_y1 = double(cy + 1) * cell_ + slack;
      const double dy = std::max({0.0, row_y0 - u.y, u.y - row_y1});
      if (dy >= reach) continue;
      const double w = std::sqrt(reach2 - dy * dy) + slack;
      const std::size_t cx0 = column_of(u.x - w), cx1 = column_of(u.x + w);
      const Slot* row = &grid_[cy * columns_];
      // Branch-free: about a third of the cells are occupied, at random.
      for (std::size_t cx = cx0; cx <= cx1; ++cx) {
        const Slot& s = row[cx];
        out[n] = {s.x, s.y, static_cast<std::uint32_t>(cy * columns_ + cx), 0};
        n += s.index != kNoIndex;
      }
    }
    shared_ = std::span<const Disk>(out, n);
  }

  // `shared`: take N from shared_ (gather_shared of sp) instead of scanning the grid.
  Outcome try_pair(const Slot sp, const Slot sq, bool shared = false) {
    const std::uint32_t p = sp.index, q = sq.index;
    const std::size_t cell_p = cell_of(sp.x, sp.y), cell_q = cell_of(sq.x, sq.y);
    origin_ = {0.5 * (sp.x + sq.x), 0.5 * (sp.y + sq.y)};
    p_ = {sp.x - origin_.x, sp.y - origin_.y};  // q is at -p_
    dom_x0_ = -origin_.x;
    dom_y0_ = -origin_.y;
    dom_x1_ = domain_.width - origin_.x;
    dom_y1_ = domain_.height - origin_.y;
    tolerance_ = kInsideTolerance * r_;
    // N, and a conflict check of p and q on the way (the void argument needs their centres
    // uncovered).
    // Branch-free: about a third of the cells are occupied, at random.
    bool conflict = false;
    if (shared) {
      Disk* out = near_storage_.data();
      std::size_t n = 0;
      for (const Disk& c : shared_) {
        const double x = c.x - origin_.x, y = c.y - origin_.y;
        const double px = x - p_.x, py = y - p_.y, qx = x + p_.x, qy = y + p_.y;
        const double dp = px * px + py * py, dq = qx * qx + qy * qy;
        const bool take =
            ((dp < gather2_) | (dq < gather2_)) & (c.index != cell_p) & (c.index != cell_q);
        out[n] = {x, y, c.index, 0};
        n += take;
        conflict |= take & ((dp < r2_) | (dq < r2_));
      }
      near_ = std::span<Disk>(out, n);
    } else {
      const double reach = 2 * r_ * (1 + 1e-6), reach2 = reach * reach, slack = 1e-6 * r_;
      const std::size_t cy0 = row_of(std::min(sp.y, sq.y) - reach);
      const std::size_t cy1 = row_of(std::max(sp.y, sq.y) + reach);
      Disk* out = near_storage_.data();
      std::size_t n = 0;
      for (std::size_t cy = cy0; cy <= cy1; ++cy) {
        // Only the columns of this row that the two disks of radius 2 r reach (the box of
        // both has half again as many cells).
        const double row_y0 = double(cy) * cell_ - slack, row_y1 = double(cy + 1) * cell_ + slack;
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const Slot* c : {&sp, &sq}) {
          const double dy = std::max({0.0, row_y0 - c->y, c->y - row_y1});
          if (dy >= reach) continue;
          const double w = std::sqrt(reach2 - dy * dy) + slack;
          lo = std::min(lo, c->x - w);
          hi = std::max(hi, c->x + w);
        }
        if (!(lo <= hi)) continue;
        const std::size_t cx0 = column_of(lo), cx1 = column_of(hi);
        const Slot* row = &grid_[cy * columns_];
        for (std::size_t cx = cx0; cx <= cx1; ++cx) {
          const Slot& s = row[cx];
          const std::size_t cell = cy * columns_ + cx;
          const double x = s.x - origin_.x, y = s.y - origin_.y;
          const double px = x - p_.x, py = y - p_.y, qx = x + p_.x, qy = y + p_.y;
          const double dp = px * px + py * py, dq = qx * qx + qy * qy;
          const bool take =
              ((dp < gather2_) | (dq < gather2_)) & (cell != cell_p) & (cell != cell_q);
          out[n] = {x, y, static_cast<std::uint32_t>(cell), 0};
          n += take;
          conflict |= take & ((dp < r2_) | (dq < r2_));
        }
      }
      near_ = std::span<Disk>(out, n);
    }
    if (conflict) return Outcome::kept;
    corners_.clear();
    box_x0_ = box_y0_ = std::numeric_limits<double>::infinity();
    box_x1_ = box_y1_ = -std::numeric_limits<double>::infinity();
    // The centres are in the void: the corners' box holds them too.
    for (const Vec& c : {p_, Vec{-p_.x, -p_.y}}) {
      box_x0_ = std::min(box_x0_, c.x);
      box_x1_ = std::max(box_x1_, c.x);
      box_y0_ = std::min(box_y0_, c.y);
      box_y1_ = std::max(box_y1_, c.y);
    }
    if (!find_corners()) return Outcome::kept;
    corners_.push_back(p_);
    corners_.push_back({-p_.x, -p_.y});
    corner_hull();
    Vec o{};
    if (!resample(o)) return Outcome::kept;
    // The new point's cell is empty once p and q are gone (o is more than r from the others).
    const std::size_t cell = cell_of(o.x, o.y);
    const std::uint32_t there = grid_[cell].index;
    if (there != kNoIndex && there != p && there != q) return Outcome::kept;
    grid_[cell_p] = Slot{};
    grid_[cell_q] = Slot{};
    alive_[p] = alive_[q] = 0;
    for (const Disk& k : near_) grid_[k.index].next_dirty = 1;
    const std::uint32_t index = static_cast<std::uint32_t>(samples_.size());
    samples_.push_back({o.x, o.y, r_});
    grid_[cell] = {o.x, o.y, index, 1, 1};
    alive_.push_back(1);
    return Outcome::replaced;
  }

  const SiftOptions& options_;
  Domain domain_;
  Rng rng_;
  double r_, r2_, reach2_ = 0, gather2_ = 0;
  double cell_ = 0, inv_cell_ = 0;
  std::size_t columns_ = 0, rows_ = 0, strip_rows_ = 1;
  // The grid is scanned a few rows at a time, 40 kB apart at a million points: in huge pages,
  // a scan misses the TLB far less, and filling them faults once per 2 MiB.
  detail::HugeVector<Sample> samples_;
  detail::HugeVector<Slot> grid_;
  std::vector<std::uint8_t> alive_;
  std::vector<Slot> partner_storage_;
  std::span<const Slot> around_, partners_;
  std::vector<PairKey> pairs_;
  double reported_ = 0;

  // Scratch of one pair.
  Vec origin_, p_;
  double dom_x0_ = 0, dom_y0_ = 0, dom_x1_ = 0, dom_y1_ = 0, tolerance_ = 0;
  std::vector<Disk> near_storage_;
  std::span<Disk> near_;  // N, in near_storage_
  std::vector<Disk> shared_storage_;
  std::span<const Disk> shared_;  // gather_shared: absolute coordinates, index = cell
  std::vector<std::pair<double, std::uint32_t>> ring_;
  std::vector<Vec> corners_, hull_, hull_out_;
  std::vector<Square> squares_, children_;
  double box_x0_ = 0, box_y0_ = 0, box_x1_ = 0, box_y1_ = 0;
};

// --- variable radii: blocks of sample lists instead of the triangulation ---------------------
//
// The same exact judgement as the grid path, for disks of any radii. Removing p and q uncovers
// only points of D_p ∪ D_q, and among those exactly the ones no disk of
// N = {k : D_k meets D_p or D_q} covers:
//   V = (closed D_p ∪ D_q) ∩ domain \ ∪_{k in N} D_k.
// Its boundary is made of arcs of the circles of N ∪ {p, q} and pieces of the rectangle's
// sides, so |x - o| is largest over V at a corner (a crossing of two circles, of a circle and
// a side, or a rectangle corner, each in V) or at the farthest point of a circle from o when
// that point is in V; judge() checks all of them against r(o) = field.radius(o). o is drawn in
// D_p ∪ D_q, outside every disk of N: a disk not in N misses D_p ∪ D_q, so |x_i - o| >= r_i
// for every remaining sample (eq. 2a). Neither conflict-freeness nor uncovered centres are
// assumed; a pair whose void has no corner at all is kept.
// Samples live in per-block lists (block side at least 2 r_min), each block with the largest
// radius in it, so that a scan visits only the blocks whose disks can reach the query.
// Redundant samples, whose own disk misses their power cell (their disk is covered by the
// others': this includes CGAL's hidden vertices), are dropped at the start and whenever a new
// disk covers a centre.

class VarSifter {
 public:
  VarSifter(std::span<const Sample> input, const SizingField& field, const SiftOptions& options)
      : field_(field), options_(options), domain_(field.domain()), rng_(options.seed) {
    // A replacement turns two samples into one: at most n / 2 new ones, no reallocation.
    samples_.reserve(input.size() + input.size() / 2 + 1);
    samples_.assign(input.begin(), input.end());
  }

  // False when the blocks would not fit the radii (the triangulation path takes over).
  bool build() {
    const RadiusRange global = field_.global_range();
    double rmin = global.min, rmax = global.max;
    for (const Sample& s : samples_) {
      rmin = std::min(rmin, s.r);
      rmax = std::max(rmax, s.r);
    }
    if (!(rmin > 0) || !std::isfinite(rmax)) return false;
    rmax_ = rmax;
    block_ = std::max(2 * rmin, 0.25 * rmax);
    if (block_ > 16 * rmin) return false;  // too wide a radius range for one block size
    const double n = double(samples_.size());
    while (true) {
      const double cells = std::ceil(domain_.width / block_ + 1e-9) *
                           std::ceil(domain_.height / block_ + 1e-9);
      if (cells <= 4 * n + 4096) break;
      block_ *= 2;
      if (block_ > 16 * rmin) return false;
    }
    inv_block_ = 1 / block_;
    columns_ = static_cast<std::size_t>(domain_.width * inv_block_) + 1;
    rows_ = static_cast<std::size_t>(domain_.height * inv_block_) + 1;
    blocks_.assign(columns_ * rows_, {});
    block_r_.assign(columns_ * rows_, 0);
    super_ = kSuper * block_;
    inv_super_ = 1 / super_;
    scolumns_ = (columns_ + kSuper - 1) / kSuper;
    srows_ = (rows_ + kSuper - 1) / kSuper;
    super_r_.assign(scolumns_ * srows_, 0);
    // The field's largest radius over each block: bounds for boxes without a field query.
    field_max_.resize(columns_ * rows_);
    field_min_.resize(columns_ * rows_);
    for (std::size_t cy = 0; cy < rows_; ++cy) {
      for (std::size_t cx = 0; cx < columns_; ++cx) {
        const Box box{double(cx) * block_, double(cy) * block_,
                      std::min(domain_.width, double(cx + 1) * block_),
                      std::min(domain_.height, double(cy + 1) * block_)};
        const RadiusRange range = field_.radius_range(box);
        field_max_[cy * columns_ + cx] = range.max;
        field_min_[cy * columns_ + cx] = range.min;
      }
    }
    alive_.reserve(samples_.capacity());
    alive_.assign(samples_.size(), 1);
    for (std::uint32_t i = 0; i < samples_.size(); ++i) insert(i);
    return true;
  }

  std::vector<Sample> run(SiftStats& stats) {
    stats = {};
    stats.points_in = samples_.size();
    // Redundant input samples: only a sample whose centre another disk covers can be one.
    for (std::uint32_t i = 0; i < samples_.size(); ++i) {
      if (alive_[i] && centre_covered(i) && redundant(i)) drop(i);
    }
    if (options_.order == PairOrder::sweep) {
      sweep_passes(stats);
    } else {
      sorted_passes(stats);
    }
    stats.hidden_dropped = dropped_;
    if (options_.validate_triangulation) stats.triangulation_valid = blocks_valid();
    std::vector<Sample> out;
    out.reserve(static_cast<std::size_t>(std::count(alive_.begin(), alive_.end(), 1)));
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      if (alive_[i]) out.push_back(samples_[i]);
    }
    stats.points_out = out.size();
    if (options_.progress) options_.progress(1.0);
    return out;
  }

 private:
  // Sweep order: the blocks in strips of kSweepStrip r_max rows, bottom to top, each swept
  // column by column; every dirty sample u met is tried with its partners that are clean or
  // come later (a pair of two dirty samples in one block: from the smaller index). The pair's
  // neighbours are filtered from one scan per u, shared by all of u's partners (only a
  // replacement changes the blocks, and it removes u).
  std::size_t sweep_position(double x, double y) const {
    const std::size_t cx = column_of(x), cy = row_of(y), strip = cy / strip_rows_;
    return (strip * columns_ + cx) * strip_rows_ + (cy - strip * strip_rows_);
  }

  void sweep_passes(SiftStats& stats) {
    strip_rows_ = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::ceil(kSweepStrip * field_.global_range().max / block_)));
    std::vector<std::uint8_t> now(samples_.size(), 1), next;
    double reported = 0;
    std::size_t visited = 0;
    while (true) {
      next.assign(samples_.size(), 0);
      const std::size_t tried = stats.pairs_tried;
      ++stats.passes;
      const std::size_t strips = (rows_ + strip_rows_ - 1) / strip_rows_;
      for (std::size_t strip = 0; strip < strips; ++strip) {
        const std::size_t y0 = strip * strip_rows_, y1 = std::min(rows_, y0 + strip_rows_);
        for (std::size_t cx = 0; cx < columns_; ++cx) {
          for (std::size_t cy = y0; cy < y1; ++cy) {
            const std::vector<Entry>& list = blocks_[cy * columns_ + cx];
            if (list.empty()) continue;
            visit_.clear();
            for (const Entry& e : list) visit_.push_back(e.index);
            const std::size_t position = (strip * columns_ + cx) * strip_rows_ + (cy - y0);
            for (const std::uint32_t u : visit_) {
              if (!alive_[u] || !now[u]) continue;
              if (options_.progress && (++visited & 4095) == 0) {
                const double fraction = double(cy * columns_ + cx) / double(blocks_.size());
                const double f = 1.0 - (1.0 - fraction) / double(stats.passes * stats.passes);
                reported = std::max(reported, std::min(0.99, f));
                options_.progress(reported);
              }
              const Sample su = samples_[u];
              partners_.clear();
              double reach = su.r;  // N holds the disks meeting D_u too
              scan(su.x, su.y, su.r, [&](const Entry& e) {
                const std::uint32_t v = e.index;
                if (v == u) return;
                const double dx = e.x - su.x, dy = e.y - su.y, rr = e.r + su.r;
                const double d2 = dx * dx + dy * dy;
                if (d2 >= rr * rr) return;
                if (now[v]) {
                  const std::size_t pv = sweep_position(e.x, e.y);
                  if (pv < position || (pv == position && v < u)) return;
                }
                partners_.push_back(v);
                reach = std::max(reach, std::sqrt(d2) + e.r);
              });
              if (partners_.empty()) continue;
              // Every disk meeting D_u or D_v lies within reach + its radius of u
              // (reach >= r_u, and >= |u - v| + r_v for every partner v).
              cands_.clear();
              reach *= 1 + 1e-6;
              scan(su.x, su.y, reach, [&](const Entry& e) {
                const double dx = e.x - su.x, dy = e.y - su.y, rr = (reach + e.r) * (1 + 1e-6);
                if (dx * dx + dy * dy < rr * rr) cands_.push_back(e);
              });
              for (const std::uint32_t v : partners_) {
                ++stats.pairs_tried;
                if (try_pair(u, v, next, &cands_)) {
                  ++stats.pairs_replaced;
                  now.resize(samples_.size(), 1);
                  break;
                }
              }
            }
          }
        }
      }
      if (stats.pairs_tried == tried) {
        --stats.passes;
        break;
      }
      now.swap(next);
      now.resize(samples_.size(), 0);
    }
  }

  void sorted_passes(SiftStats& stats) {
    std::vector<std::uint8_t> dirty(samples_.size(), 1);
    std::vector<PairKey> pairs;
    double reported = 0;
    while (true) {
      collect_pairs(dirty, pairs);
      if (pairs.empty()) break;
      ++stats.passes;
      order_pairs(pairs, samples_, options_, kSweepStrip * field_.global_range().max, domain_.width,
                  stats.passes);
      std::fill(dirty.begin(), dirty.end(), 0);
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        const PairKey& pair = pairs[i];
        if (!alive_[pair.u] || !alive_[pair.v]) continue;
        ++stats.pairs_tried;
        if (try_pair(pair.u, pair.v, dirty)) ++stats.pairs_replaced;
        if (options_.progress && (i & 4095) == 0) {
          const double pass_fraction = double(i) / double(pairs.size());
          const double f = 1.0 - (1.0 - pass_fraction) / double(stats.passes * stats.passes);
          reported = std::max(reported, std::min(0.99, f));
          options_.progress(reported);
        }
      }
      dirty.resize(samples_.size(), 0);
    }
  }

  struct Entry {
    double x, y, r;
    std::uint32_t index;
  };
  struct Disk {  // relative to the pair's midpoint
    double x, y, r, r2;
    std::uint32_t index;
    float angle;
  };

  std::size_t column_of(double x) const {
    return std::min(columns_ - 1, static_cast<std::size_t>(std::max(0.0, x * inv_block_)));
  }
  std::size_t row_of(double y) const {
    return std::min(rows_ - 1, static_cast<std::size_t>(std::max(0.0, y * inv_block_)));
  }
  std::size_t block_of(double x, double y) const { return row_of(y) * columns_ + column_of(x); }

  void insert(std::uint32_t i) {
    const Sample& s = samples_[i];
    const std::size_t b = block_of(s.x, s.y);
    blocks_[b].push_back({s.x, s.y, s.r, i});
    block_r_[b] = std::max(block_r_[b], s.r);
    // A bound only ever raised: erasing leaves it valid.
    double& sr = super_r_[(row_of(s.y) / kSuper) * scolumns_ + column_of(s.x) / kSuper];
    sr = std::max(sr, s.r);
  }

  void erase(std::uint32_t i) {
    const Sample& s = samples_[i];
    const std::size_t b = block_of(s.x, s.y);
    std::vector<Entry>& list = blocks_[b];
    double r = 0;
    for (std::size_t j = 0; j < list.size(); ++j) {
      if (list[j].index == i) {
        list.erase(list.begin() + std::ptrdiff_t(j));  // keeps the order: deterministic scans
        --j;
        continue;
      }
      r = std::max(r, list[j].r);
    }
    block_r_[b] = r;
  }

  void drop(std::uint32_t i) {
    erase(i);
    alive_[i] = 0;
    ++dropped_;
  }

  // Calls visit(entry) for every live sample whose disk can meet the disk (x, y, reach) (the
  // entry's own radius is added to reach when pruning blocks; the caller tests exactly).
  template <class Visit>
  void scan(double x, double y, double reach, Visit&& visit) const {
    // The largest radius of the superblocks whose disks can reach the query bounds the window:
    // a disk meeting it lies in a superblock at distance < reach + r <= reach + its bound.
    double local = 0;
    {
      const double far = reach + rmax_;
      const double sx0 = std::max(0.0, (x - far) * inv_super_), sx1 = (x + far) * inv_super_;
      const double sy0 = std::max(0.0, (y - far) * inv_super_), sy1 = (y + far) * inv_super_;
      const std::size_t ax0 = static_cast<std::size_t>(sx0),
                        ax1 = std::min(scolumns_ - 1, static_cast<std::size_t>(std::max(0.0, sx1)));
      const std::size_t ay0 = static_cast<std::size_t>(sy0),
                        ay1 = std::min(srows_ - 1, static_cast<std::size_t>(std::max(0.0, sy1)));
      for (std::size_t sy = std::min(ay0, srows_ - 1); sy <= ay1; ++sy) {
        const double by0 = double(sy) * super_, by1 = by0 + super_;
        const double dy = std::max({0.0, by0 - y, y - by1});
        for (std::size_t sx = std::min(ax0, scolumns_ - 1); sx <= ax1; ++sx) {
          const double r = super_r_[sy * scolumns_ + sx];
          if (r <= local) continue;
          const double bx0 = double(sx) * super_, bx1 = bx0 + super_;
          const double dx = std::max({0.0, bx0 - x, x - bx1});
          const double limit = (reach + r) * (1 + 1e-6) + 1e-9 * super_;
          if (dx * dx + dy * dy < limit * limit) local = r;
        }
      }
    }
    const double far = (reach + local) * (1 + 1e-6) + 1e-9 * block_;
    const std::size_t cx0 = column_of(x - far), cx1 = column_of(x + far);
    const std::size_t cy0 = row_of(y - far), cy1 = row_of(y + far);
    for (std::size_t cy = cy0; cy <= cy1; ++cy) {
      const double by0 = double(cy) * block_, by1 = by0 + block_;
      const double dy = std::max({0.0, by0 - y, y - by1});
      for (std::size_t cx = cx0; cx <= cx1; ++cx) {
        const std::size_t b = cy * columns_ + cx;
        if (blocks_[b].empty()) continue;
        const double bx0 = double(cx) * block_, bx1 = bx0 + block_;
        const double dx = std::max({0.0, bx0 - x, x - bx1});
        const double limit = (reach + block_r_[b]) * (1 + 1e-6) + 1e-9 * block_;
        if (dx * dx + dy * dy >= limit * limit) continue;
        for (const Entry& e : blocks_[b]) visit(e);
      }
    }
  }

  bool centre_covered(std::uint32_t i) const {
    const Sample& s = samples_[i];
    bool covered = false;
    scan(s.x, s.y, 0, [&](const Entry& e) {
      if (e.index == i) return;
      const double dx = e.x - s.x, dy = e.y - s.y;
      covered |= dx * dx + dy * dy < e.r * e.r;
    });
    return covered;
  }

  // Whether i's power cell misses D_i ∩ domain (then the others cover D_i ∩ domain: every point
  // of it lies in the cell of some j with pow_j <= pow_i < 0). Only disks meeting D_i can own a
  // point of D_i; the cell is enlarged a little, so that only a clear miss counts.
  bool redundant(std::uint32_t i) {
    const Sample& s = samples_[i];
    const double r = s.r, slack = 1e-7 * r * r;
    poly_.clear();
    const double x0 = std::max(-s.x, -r), x1 = std::min(domain_.width - s.x, r);
    const double y0 = std::max(-s.y, -r), y1 = std::min(domain_.height - s.y, r);
    if (!(x0 < x1 && y0 < y1)) return false;
    poly_ = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    bool empty = false;
    scan(s.x, s.y, r, [&](const Entry& e) {
      if (empty || e.index == i) return;
      const double dx = e.x - s.x, dy = e.y - s.y, d2 = dx * dx + dy * dy;
      if (d2 >= (r + e.r) * (r + e.r)) return;
      // pow_i(y) <= pow_j(y), y relative to x_i: 2 d.y <= |d|^2 - r_j^2 + r_i^2.
      clip_convex(poly_, 2 * dx, 2 * dy, d2 - e.r * e.r + r * r + slack, side_, clip_out_);
      empty = poly_.empty();
    });
    if (empty) return true;
    // Distance from x_i (the origin) to the convex polygon.
    const std::size_t m = poly_.size();
    bool inside = true;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < m; ++a) {
      const Vec& u = poly_[a];
      const Vec& v = poly_[a + 1 == m ? 0 : a + 1];
      const double ex = v.x - u.x, ey = v.y - u.y;
      if (ex * (-u.y) - ey * (-u.x) < 0) inside = false;
      const double l2 = ex * ex + ey * ey;
      const double t = l2 > 0 ? std::clamp(-(u.x * ex + u.y * ey) / l2, 0.0, 1.0) : 0.0;
      const double px = u.x + t * ex, py = u.y + t * ey;
      best = std::min(best, px * px + py * py);
    }
    return !inside && best > r * r * (1 + 1e-6);
  }

  bool blocks_valid() const {
    std::size_t alive = 0, listed = 0;
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      if (!alive_[i]) continue;
      ++alive;
      const auto& list = blocks_[block_of(samples_[i].x, samples_[i].y)];
      std::size_t found = 0;
      for (const Entry& e : list) found += e.index == i && e.r == samples_[i].r;
      if (found != 1) return false;
    }
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      double r = 0;
      for (const Entry& e : blocks_[b]) {
        if (!alive_[e.index]) return false;
        r = std::max(r, e.r);
      }
      if (r > block_r_[b]) return false;
      listed += blocks_[b].size();
    }
    return alive == listed;
  }

  // Pairs of live samples whose disks overlap, with at least one dirty end.
  void collect_pairs(const std::vector<std::uint8_t>& dirty, std::vector<PairKey>& pairs) {
    pairs.clear();
    for (std::uint32_t u = 0; u < samples_.size(); ++u) {
      if (!alive_[u] || !dirty[u]) continue;
      const Sample& s = samples_[u];
      scan(s.x, s.y, s.r, [&](const Entry& e) {
        const std::uint32_t v = e.index;
        if (v == u || (dirty[v] && v < u)) return;
        const double dx = e.x - s.x, dy = e.y - s.y, rr = e.r + s.r;
        if (dx * dx + dy * dy < rr * rr) pairs.push_back({std::min(u, v), std::max(u, v), 0});
      });
    }
  }

  // --- one pair --------------------------------------------------------------------------------

  // Whether x (relative to the midpoint) may lie in the closed void; tolerant both ways, so
  // that a point near a border counts as in the void (a corner too many only over-constrains).
  bool in_void(double x, double y, std::uint32_t skip_a, std::uint32_t skip_b) const {
    if (x < dom_x0_ - tolerance_ || x > dom_x1_ + tolerance_ || y < dom_y0_ - tolerance_ ||
        y > dom_y1_ + tolerance_) {
      return false;
    }
    bool in_pair = false;
    for (const Disk* c : {&dp_, &dq_}) {
      const double dx = x - c->x, dy = y - c->y;
      in_pair |= dx * dx + dy * dy <= c->r2 * (1 + kInsideTolerance);
    }
    if (!in_pair) return false;
    for (const Disk& k : near_) {
      const double dx = x - k.x, dy = y - k.y;
      if (dx * dx + dy * dy < k.r2 * (1 - kInsideTolerance) && k.index != skip_a &&
          k.index != skip_b) {
        return false;
      }
    }
    return true;
  }

  bool add_corner(double x, double y) {
    for (const Vec& c : corners_) {
      const double dx = c.x - x, dy = c.y - y;
      if (dx * dx + dy * dy >= reach2_) return false;
    }
    corners_.push_back({x, y});
    box_x0_ = std::min(box_x0_, x);
    box_x1_ = std::max(box_x1_, x);
    box_y0_ = std::min(box_y0_, y);
    box_y1_ = std::max(box_y1_, y);
    return true;
  }

  bool add_crossings(const Disk& a, const Disk& b) {
    const double ex = b.x - a.x, ey = b.y - a.y;
    const double d2 = ex * ex + ey * ey;
    if (d2 >= (a.r + b.r) * (a.r + b.r) || d2 <= (a.r - b.r) * (a.r - b.r) || d2 == 0) {
      return true;
    }
    const double d = std::sqrt(d2);
    const double along = (d2 + a.r2 - b.r2) / (2 * d);
    const double h = std::sqrt(std::max(0.0, a.r2 - along * along));
    const double ux = ex / d, uy = ey / d;
    const double bx = a.x + along * ux, by = a.y + along * uy;
    for (double sign : {1.0, -1.0}) {
      const double x = bx - sign * h * uy, y = by + sign * h * ux;
      if (in_void(x, y, a.index, b.index) && !add_corner(x, y)) return false;
    }
    return true;
  }

  bool add_border_corners() {
    auto side = [&](const Disk& c) {
      for (double x : {dom_x0_, dom_x1_}) {
        const double dx = x - c.x, h2 = c.r2 - dx * dx;
        if (h2 < 0) continue;
        const double h = std::sqrt(h2);
        for (double y : {c.y - h, c.y + h}) {
          if (in_void(x, y, c.index, kNoIndex) && !add_corner(x, y)) return false;
        }
      }
      for (double y : {dom_y0_, dom_y1_}) {
        const double dy = y - c.y, h2 = c.r2 - dy * dy;
        if (h2 < 0) continue;
        const double h = std::sqrt(h2);
        for (double x : {c.x - h, c.x + h}) {
          if (in_void(x, y, c.index, kNoIndex) && !add_corner(x, y)) return false;
        }
      }
      return true;
    };
    for (double x : {dom_x0_, dom_x1_}) {
      for (double y : {dom_y0_, dom_y1_}) {
        if (in_void(x, y, kNoIndex, kNoIndex) && !add_corner(x, y)) return false;
      }
    }
    if (!side(dp_) || !side(dq_)) return false;
    for (const Disk& k : near_) {
      if (!side(k)) return false;
    }
    return true;
  }

  // Every corner of the void; false as soon as two are too far apart. The centres and the
  // crossings of angular neighbours around the midpoint nearest the axis through p and q (the
  // void's far ends) first, where most pairs are rejected, then everything else.
  bool find_corners() {
    for (const Disk* c : {&dp_, &dq_}) {
      if (in_void(c->x, c->y, kNoIndex, kNoIndex) && !add_corner(c->x, c->y)) return false;
    }
    const std::size_t n = near_.size();
    const double len = std::sqrt(dp_.x * dp_.x + dp_.y * dp_.y);
    const double ux = len > 0 ? dp_.x / len : 1, uy = len > 0 ? dp_.y / len : 0;
    auto before = [](const Disk& a, const Disk& b) {
      return a.angle < b.angle || (a.angle == b.angle && a.index < b.index);
    };
    // The angular neighbours across the axis at both ends, found before sorting (in the sorted
    // order they are near_[n - 1], near_[0] and the pair around angle 2): the ring pairs tried
    // first below, where most rejections happen. Trying them here, with the same orientation,
    // spares the sorts for the pairs they reject, and gives the same corners.
    std::size_t first = 0, last = 0, below_pi = n, above_pi = n;
    for (std::size_t i = 0; i < n; ++i) {
      Disk& k = near_[i];
      k.angle = static_cast<float>(diamond_angle(k.x * ux + k.y * uy, k.x * -uy + k.y * ux));
      if (before(k, near_[first])) first = i;
      if (before(near_[last], k)) last = i;
      if (k.angle < 2 && (below_pi == n || before(near_[below_pi], k))) below_pi = i;
      if (k.angle >= 2 && (above_pi == n || before(k, near_[above_pi]))) above_pi = i;
    }
    std::uint32_t done[2][2] = {{kNoIndex, kNoIndex}, {kNoIndex, kNoIndex}};
    if (n >= 2) {
      // The ring pair (n - 1, 0); with two disks the ring holds (0, 1) only.
      const Disk& a = near_[n == 2 ? first : last];
      const Disk& b = near_[n == 2 ? last : first];
      done[0][0] = a.index;
      done[0][1] = b.index;
      if (!add_crossings(a, b)) return false;
    }
    if (below_pi != n && above_pi != n && n >= 3) {
      done[1][0] = near_[below_pi].index;
      done[1][1] = near_[above_pi].index;
      if (!add_crossings(near_[below_pi], near_[above_pi])) return false;
    }
    std::sort(near_.begin(), near_.end(), before);
    ring_.clear();
    if (n >= 2) {
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t j = i + 1 == n ? 0 : i + 1;
        double mid = 0.5 * (double(near_[i].angle) + double(near_[j].angle) + (j == 0 ? 4 : 0));
        if (mid >= 4) mid -= 4;
        const double axis = std::min({mid, std::abs(mid - 2), 4 - mid});
        ring_.push_back({axis, static_cast<std::uint32_t>(i)});
        if (n == 2) break;
      }
      std::sort(ring_.begin(), ring_.end());
      for (const auto& [axis, i] : ring_) {
        const Disk& a = near_[i];
        const Disk& b = near_[i + 1 == n ? 0 : i + 1];
        if ((a.index == done[0][0] && b.index == done[0][1]) ||
            (a.index == done[1][0] && b.index == done[1][1])) {
          continue;
        }
        if (!add_crossings(a, b)) return false;
      }
    }
    if (!add_crossings(dp_, dq_)) return false;
    for (const Disk& k : near_) {
      if (!add_crossings(dp_, k) || !add_crossings(dq_, k)) return false;
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 2; j < n; ++j) {
        if (i == 0 && j + 1 == n) continue;  // angular neighbours: done
        if (!add_crossings(near_[i], near_[j])) return false;
      }
    }
    const double ex0 = std::min(dp_.x - dp_.r, dq_.x - dq_.r) - tolerance_;
    const double ex1 = std::max(dp_.x + dp_.r, dq_.x + dq_.r) + tolerance_;
    const double ey0 = std::min(dp_.y - dp_.r, dq_.y - dq_.r) - tolerance_;
    const double ey1 = std::max(dp_.y + dp_.r, dq_.y + dq_.r) + tolerance_;
    if (ex0 < dom_x0_ || ex1 > dom_x1_ || ey0 < dom_y0_ || ey1 > dom_y1_) {
      if (!add_border_corners()) return false;
    }
    return true;
  }

  // Candidate o (global coordinates); the slack (> 0) when valid, else a value <= 0.
  double judge(double ox, double oy) {
    if (!domain_.contains(ox, oy)) return 0;
    const Vec o{ox - origin_.x, oy - origin_.y};
    {
      const double px = o.x - dp_.x, py = o.y - dp_.y, qx = o.x - dq_.x, qy = o.y - dq_.y;
      if (px * px + py * py >= dp_.r2 && qx * qx + qy * qy >= dq_.r2) return 0;
    }
    for (const Disk& k : near_) {
      const double dx = o.x - k.x, dy = o.y - k.y;
      if (dx * dx + dy * dy < k.r2 * (1 + kConflictMargin)) return 0;
    }
    // The corners against the largest radius first: a field look-up only for a likely o.
    double worst = 0;
    for (const Vec& c : corners_) {
      const double dx = c.x - o.x, dy = c.y - o.y;
      worst = std::max(worst, dx * dx + dy * dy);
    }
    if (worst >= reach_limit_) return 0;
    const double r = field_.radius(ox, oy);
    const double limit = r * r * (1 - kCoverMargin);
    if (worst >= limit) return 0;
    // The farthest point of each circle from o, when it may lie in the void.
    auto far_ok = [&](const Disk& c) {
      const double dx = c.x - o.x, dy = c.y - o.y;
      const double d2 = dx * dx + dy * dy;
      if (!(d2 > 1e-24 * c.r2)) return false;
      const double d = std::sqrt(d2), s = c.r / d;
      const double f = d + c.r, f2 = f * f;
      if (f2 <= worst) return true;
      if (!in_void(c.x + s * dx, c.y + s * dy, c.index, kNoIndex)) return true;
      worst = f2;
      return worst < limit;
    };
    if (!far_ok(dp_) || !far_ok(dq_)) return 0;
    for (const Disk& k : near_) {
      if (!far_ok(k)) return 0;
    }
    return limit - worst;
  }

  bool square_survives(double x0, double y0, double side) const {
    const double x1 = x0 + side, y1 = y0 + side;
    if (x0 > domain_.width || y0 > domain_.height || x1 < 0 || y1 < 0) return false;
    const double lx0 = x0 - origin_.x, ly0 = y0 - origin_.y, lx1 = lx0 + side, ly1 = ly0 + side;
    bool in_pair = false;
    for (const Disk* c : {&dp_, &dq_}) {
      const double dx = std::max({lx0 - c->x, 0.0, c->x - lx1});
      const double dy = std::max({ly0 - c->y, 0.0, c->y - ly1});
      in_pair |= dx * dx + dy * dy < c->r2;
    }
    if (!in_pair) return false;
    for (const Disk& k : near_) {
      const double fx = std::max(std::abs(lx0 - k.x), std::abs(lx1 - k.x));
      const double fy = std::max(std::abs(ly0 - k.y), std::abs(ly1 - k.y));
      if (fx * fx + fy * fy < k.r2) return false;  // inside a neighbour's disk
    }
    double far2 = 0;
    for (const Vec& c : hull_) {
      const double dx = std::max({lx0 - c.x, 0.0, c.x - lx1});
      const double dy = std::max({ly0 - c.y, 0.0, c.y - ly1});
      far2 = std::max(far2, dx * dx + dy * dy);
    }
    if (far2 >= r_max_ * r_max_) return false;  // no disk from here reaches some corner
    // The same with the largest radius over this square only.
    // Cheaper bounds from the blocks first, often enough.
    const double loose = field_bound(x0, y0, x1, y1);
    if (far2 >= loose * loose) return false;
    if (far2 < field_low(x0, y0, x1, y1) * field_low(x0, y0, x1, y1)) return true;
    const Box clamped{std::max(x0, 0.0), std::max(y0, 0.0), std::min(x1, domain_.width),
                      std::min(y1, domain_.height)};
    const double rmax = field_.radius_range(clamped).max;
    return far2 < rmax * rmax;
  }

  void corner_hull() {
    convex_hull(corners_, hull_, hull_out_);
  }

  // Flat-quadtree search for o inside the corners' box, as in Sifter::resample, cut to where
  // o can be within reach of the extreme corners (it must cover them all).
  bool resample(Vec& found) {
    double x0 = box_x0_, y0 = box_y0_, x1 = box_x1_, y1 = box_y1_;
    if (!cut_to_reach(x0, y0, x1, y1, r_max_)) return false;
    const double gx0 = x0 + origin_.x, gy0 = y0 + origin_.y;
    return quadtree_search(
        gx0, gy0, std::max(x1 - x0, y1 - y0), rng_, options_.placement, squares_, children_,
        [this](double x, double y, double side) { return square_survives(x, y, side); },
        [this](double x, double y) { return judge(x, y); }, found);
  }

  // Tries to replace p and q; `candidates`, when given, holds every live disk that can meet
  // D_p or D_q (else they are found by a scan).
  bool try_pair(std::uint32_t p, std::uint32_t q, std::vector<std::uint8_t>& dirty,
                const std::vector<Entry>* candidates = nullptr) {
    const Sample& sp = samples_[p];
    const Sample& sq = samples_[q];
    origin_ = {0.5 * (sp.x + sq.x), 0.5 * (sp.y + sq.y)};
    dp_ = {sp.x - origin_.x, sp.y - origin_.y, sp.r, sp.r * sp.r, kNoIndex - 1, 0};
    dq_ = {sq.x - origin_.x, sq.y - origin_.y, sq.r, sq.r * sq.r, kNoIndex - 2, 0};
    dom_x0_ = -origin_.x;
    dom_y0_ = -origin_.y;
    dom_x1_ = domain_.width - origin_.x;
    dom_y1_ = domain_.height - origin_.y;
    tolerance_ = kInsideTolerance * (sp.r + sq.r);
    // o lies in D_p ∪ D_q: the field's largest radius there bounds r(o).
    r_max_ = field_bound(std::min(sp.x - sp.r, sq.x - sq.r), std::min(sp.y - sp.r, sq.y - sq.r),
                         std::max(sp.x + sp.r, sq.x + sq.r), std::max(sp.y + sp.r, sq.y + sq.r));
    reach2_ = 4 * r_max_ * r_max_ * (1 - kCoverMargin);
    reach_limit_ = r_max_ * r_max_ * (1 - kCoverMargin);
    // N: the disks meeting D_p or D_q, slightly enlarged, so that a disk left out is certainly
    // more than r_i (1 + margin) from any o in D_p ∪ D_q.
    const double reach = 0.5 * std::sqrt((sp.x - sq.x) * (sp.x - sq.x) +
                                         (sp.y - sq.y) * (sp.y - sq.y)) +
                         std::max(sp.r, sq.r);
    // Without branches on the (random) outcome: every entry is written, the count advances
    // only for the taken ones.
    std::size_t n = 0;
    auto take = [&](const Entry& e) {
      if (n == near_storage_.size()) near_storage_.resize(2 * n + 64);
      const double x = e.x - origin_.x, y = e.y - origin_.y;
      const double px = x - dp_.x, py = y - dp_.y, qx = x - dq_.x, qy = y - dq_.y;
      const double rp = (e.r + sp.r) * (1 + 1e-6), rq = (e.r + sq.r) * (1 + 1e-6);
      near_storage_[n] = {x, y, e.r, e.r * e.r, e.index, 0};
      n += ((px * px + py * py < rp * rp) | (qx * qx + qy * qy < rq * rq)) & (e.index != p) &
           (e.index != q);
    };
    if (candidates) {
      for (const Entry& e : *candidates) take(e);
    } else {
      scan(origin_.x, origin_.y, reach, take);
    }
    near_ = std::span<Disk>(near_storage_.data(), n);
    corners_.clear();
    box_x0_ = box_y0_ = std::numeric_limits<double>::infinity();
    box_x1_ = box_y1_ = -std::numeric_limits<double>::infinity();
    if (!find_corners() || corners_.empty()) return false;
    corner_hull();
    Vec o{};
    if (!resample(o)) return false;
    erase(p);
    erase(q);
    alive_[p] = alive_[q] = 0;
    for (const Disk& k : near_) dirty[k.index] = 1;
    const double r = field_.radius(o.x, o.y);
    const std::uint32_t index = static_cast<std::uint32_t>(samples_.size());
    samples_.push_back({o.x, o.y, r});
    alive_.push_back(1);
    dirty.push_back(1);
    insert(index);
    // A centre the new disk covers may have become redundant.
    for (const Disk& k : near_) {
      const double dx = k.x + origin_.x - o.x, dy = k.y + origin_.y - o.y;
      if (dx * dx + dy * dy < r * r && alive_[k.index] && redundant(k.index)) drop(k.index);
    }
    return true;
  }

  const SizingField& field_;
  const SiftOptions& options_;
  Domain domain_;
  Rng rng_;
  std::vector<Sample> samples_;
  std::vector<std::uint8_t> alive_;
  std::size_t dropped_ = 0;
  double rmax_ = 0, block_ = 1, inv_block_ = 1;
  std::size_t columns_ = 0, rows_ = 0;
  std::vector<std::vector<Entry>> blocks_;
  std::vector<double> block_r_;
  // Superblocks of kSuper x kSuper blocks, each with a bound on the radii ever in it.
  static constexpr std::size_t kSuper = 4;
  double super_ = 1, inv_super_ = 1;
  std::size_t scolumns_ = 0, srows_ = 0;
  std::vector<double> super_r_;
  std::vector<double> field_max_, field_min_;  // per block
  std::size_t strip_rows_ = 1;     // of blocks, for the sweep
  std::vector<std::uint32_t> visit_, partners_;
  std::vector<Entry> cands_;

  // An upper bound of the field's radius over the box (global coordinates).
  double field_bound(double x0, double y0, double x1, double y1) const {
    const std::size_t cx0 = column_of(x0), cx1 = column_of(x1);
    const std::size_t cy0 = row_of(y0), cy1 = row_of(y1);
    double r = 0;
    for (std::size_t cy = cy0; cy <= cy1; ++cy) {
      for (std::size_t cx = cx0; cx <= cx1; ++cx) r = std::max(r, field_max_[cy * columns_ + cx]);
    }
    return r;
  }

  // A lower bound of the field's radius over the box ∩ domain (global coordinates).
  double field_low(double x0, double y0, double x1, double y1) const {
    const std::size_t cx0 = column_of(x0), cx1 = column_of(x1);
    const std::size_t cy0 = row_of(y0), cy1 = row_of(y1);
    double r = std::numeric_limits<double>::infinity();
    for (std::size_t cy = cy0; cy <= cy1; ++cy) {
      for (std::size_t cx = cx0; cx <= cx1; ++cx) r = std::min(r, field_min_[cy * columns_ + cx]);
    }
    return r;
  }

  // Scratch.
  std::vector<Vec> poly_, clip_out_;
  std::vector<double> side_;
  Vec origin_;
  Disk dp_{}, dq_{};
  double dom_x0_ = 0, dom_y0_ = 0, dom_x1_ = 0, dom_y1_ = 0, tolerance_ = 0;
  double r_max_ = 0, reach2_ = 0, reach_limit_ = 0;
  std::vector<Disk> near_storage_;
  std::span<Disk> near_;  // N, in near_storage_
  std::vector<std::pair<double, std::uint32_t>> ring_;
  std::vector<Vec> corners_, hull_, hull_out_;
  std::vector<Square> squares_, children_;
  double box_x0_ = 0, box_y0_ = 0, box_x1_ = 0, box_y1_ = 0;
};

}  // namespace

std::vector<Sample> sift(std::span<const Sample> samples, const SizingField& field,
                         const SiftOptions& options, SiftStats* stats) {
  SiftStats local;
  SiftStats& out_stats = stats ? *stats : local;
  validate(samples, field.domain());
  const RadiusRange global = field.global_range();
  if (global.min == global.max &&
      std::all_of(samples.begin(), samples.end(),
                  [&](const Sample& s) { return s.r == global.max; })) {
    // A replacement turns two samples into one: at most n / 2 new ones, no reallocation.
    detail::HugeVector<Sample> copy;
    copy.reserve(samples.size() + samples.size() / 2 + 1);
    copy.assign(samples.begin(), samples.end());
    GridSifter grid(std::move(copy), global.max, field.domain(), options);
    if (grid.build()) {
      std::vector<Sample> out = grid.run(out_stats);
      out_stats.method = SiftMethod::grid;
      return out;
    }
  }
  {
    VarSifter blocks(samples, field, options);
    if (blocks.build()) {
      std::vector<Sample> out = blocks.run(out_stats);
      out_stats.method = SiftMethod::blocks;
      return out;
    }
  }
  Sifter sifter(samples, field, options);
  std::vector<Sample> out = sifter.run(out_stats);
  out_stats.method = SiftMethod::triangulation;
  return out;
}

}  // namespace stipple
