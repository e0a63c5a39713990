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
// The constant-radius grid path is in sift_grid.cpp, the variable-radius block path in
// sift_blocks.cpp, what they share in sift_common.hpp.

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

#include "sift_common.hpp"
#include "sift_corners.hpp"
#include "sift_geometry.hpp"
#include "sift_passes.hpp"
#include "sift_search.hpp"
#include "stipple/sampling/random.hpp"
#include "stipple/sampling/sift.hpp"

namespace stipple {
namespace {

using namespace sift_detail;

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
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

// A disk in coordinates relative to the pair's midpoint; pw = |x|^2 - r^2 (power of origin).
struct LocalDisk {
  double x, y, r2, pw;
  std::uint32_t index;
};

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
    sorted_passes(
        options_, kSweepStrip * field_.global_range().max, domain_.width, samples_.size(), stats,
        [this](const std::vector<std::uint8_t>& dirty, std::vector<PairKey>& pairs) {
          collect_pairs(dirty, pairs);
        },
        [this] { return std::span<const Sample>(samples_); },
        [this](std::uint32_t i) { return alive_[i] != 0; },
        [this](std::uint32_t u, std::uint32_t v, std::vector<std::uint8_t>& dirty) {
          return try_pair(u, v, dirty);
        });
    stats.hidden_dropped = hidden_dropped_;
    if (options_.validate_triangulation) stats.triangulation_valid = rt_.is_valid();
    return survivors(samples_, samples_.size(), alive_, options_, stats, rt_.number_of_vertices());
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
  // hidden_vertices_begin() scans the vertex container from its start, so taking the first
  // hidden vertex again after each removal was quadratic (77% of sifting var-100 of
  // bench_sift digest). A hidden vertex is in no face: removing it changes neither the
  // triangulation nor which others are hidden, so one scan collects them in the order the
  // loop took them; the outer loop only repeats should a removal hide more.
  void drop_hidden() {
    while (rt_.number_of_hidden_vertices() > 0) {
      hidden_.clear();
      for (auto it = rt_.hidden_vertices_begin(); it != rt_.hidden_vertices_end(); ++it) {
        hidden_.push_back(it);
      }
      DCHECK_EQ(hidden_.size(), rt_.number_of_hidden_vertices());
      for (Vh v : hidden_) {
        const std::uint32_t i = v->info().index;
        rt_.remove(v);
        if (i != kNoIndex) {
          alive_[i] = 0;
          handles_[i] = Vh();
        }
        ++hidden_dropped_;
      }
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
  bool add_corner(double x, double y) { return corners_.add(x, y); }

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
  void corner_hull() { convex_hull(corners_.points(), hull_, hull_out_); }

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
    for (const Vec& c : corners_.points()) {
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
    return search_corner_box(
        corners_, origin_, std::nullopt, rng_, options_.placement, squares_, children_,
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
    Vec crossings[2];
    if (!circle_crossings({k.x, k.y}, std::sqrt(k.r2), k.r2, {l.x, l.y}, std::sqrt(l.r2), l.r2,
                          crossings)) {
      return true;
    }
    for (const Vec& x : crossings) {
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
    DCHECK(alive_[p] && alive_[q]);
    DCHECK_NE(p, q);
    const Sample& sp = samples_[p];
    const Sample& sq = samples_[q];
    origin_ = {0.5 * (sp.x + sq.x), 0.5 * (sp.y + sq.y)};
    gather_neighbours(p, q);
    const LocalDisk dp = local_disk(p), dq = local_disk(q);
    corners_.clear();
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
    corners_.set_reach2(4 * r_max * r_max * (1 - kCoverMargin));
    // Likeliest corners first, so that most pairs are rejected early. For a maximal input the
    // ring's corners are a subset of the full set, which is recomputed from scratch for pairs
    // that pass; otherwise the ring can only reject more, never accept what the full set would
    // not.
    if (!add_ring_crossings(dp, dq)) return Outcome::kept;
    owner_cell(dp, dq, cell_p_);
    owner_cell(dq, dp, cell_q_);
    corners_.clear();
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
  std::vector<Vh> hidden_;  // drop_hidden's scratch
  Rt rt_;
  std::size_t hidden_dropped_ = 0;

  // Scratch of one pair, reused so that a pair allocates nothing once warm.
  Vec origin_;
  std::vector<LocalDisk> near_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ring_;  // positions in near_
  std::vector<std::pair<std::uint32_t, std::uint32_t>> side_ring_[2];
  const LocalDisk* ring_p_ = nullptr;  // the pair, for in_pair_region
  const LocalDisk* ring_q_ = nullptr;
  std::vector<Vec> cell_p_, cell_q_, clip_out_, hull_, hull_out_;
  CornerSet corners_;
  std::vector<double> side_;
  double tolerance_ = 0;  // for point-in-cell tests of void points, relative to the radii
  std::vector<Square> squares_, children_;
};

}  // namespace

std::vector<Sample> sift(std::span<const Sample> samples, const SizingField& field,
                         const SiftOptions& options, SiftStats* stats) {
  using namespace sift_detail;
  SiftStats local;
  SiftStats& out_stats = stats ? *stats : local;
  validate(samples, field.domain());
  const RadiusRange global = field.global_range();
  std::vector<Sample> out;
  const bool constant =
      global.min == global.max && std::all_of(samples.begin(), samples.end(),
                                              [&](const Sample& s) { return s.r == global.max; });
  const std::optional<SiftMethod> forced = options.force_method;
  if ((!forced || forced == SiftMethod::grid) && constant &&
      sift_on_grid(samples, global.max, field.domain(), options, out, out_stats)) {
    return out;
  }
  if (forced == SiftMethod::grid)
    throw InvalidArgument("sift: the grid path cannot take this input");
  if ((!forced || forced == SiftMethod::blocks) &&
      sift_on_blocks(samples, field, options, out, out_stats)) {
    return out;
  }
  if (forced == SiftMethod::blocks) {
    throw InvalidArgument("sift: the block path cannot take this input (radii span > 64x)");
  }
  Sifter sifter(samples, field, options);
  out = sifter.run(out_stats);
  out_stats.method = SiftMethod::triangulation;
  return out;
}

}  // namespace stipple
