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
// sift_blocks.cpp; the judge of a pair, the corners' tests and the search for o that all three
// share in sift_judge.hpp (here with the power cells as its region: kPowerCells).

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
#include "sift_judge.hpp"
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

// The triangulation's neighbourhood for the shared judge (sift_judge.hpp): N is p's and q's
// neighbours in it, and their clipped power cells bound the void (kPowerCells).
struct CellNeighbourhood {
  using Disk = LocalDisk;
  static constexpr bool kEndsFirstFound = false;
  static constexpr bool kVectorLoops = false;
  static constexpr bool kPowerCells = true;

  const SizingField* field = nullptr;
  double constant_radius = 0;  // > 0 when the field is constant: saves the field calls
  Domain domain;
  // cell(p) and cell(q) clipped to the domain and to their disk's box (owner_cell), and
  // whether the void is tested in them yet.
  std::vector<Vec> cell_p, cell_q;
  bool cells = false;

  double r(const Disk& k) const { return std::sqrt(k.r2); }
  double r2(const Disk& k) const { return k.r2; }
  double radius_at(double x, double y) const {
    return constant_radius > 0 ? constant_radius : field->radius(x, y);
  }
  bool crossings(double ax, double ay, double ra, double ra2, double bx, double by, double rb,
                 double rb2, Vec (&x)[2]) const {
    return circle_crossings({ax, ay}, ra, ra2, {bx, by}, rb, rb2, x);
  }
  bool square_reaches(double x0, double y0, double x1, double y1, double far2) const {
    double rmax = constant_radius;
    if (rmax == 0) {
      const Box clamped{std::max(x0, 0.0), std::max(y0, 0.0), std::min(x1, domain.width),
                        std::min(y1, domain.height)};
      rmax = field->radius_range(clamped).max;
    }
    return far2 < rmax * rmax;
  }
  bool in_cells(double x, double y, double tolerance) const {
    return inside_convex(cell_p, {x, y}, tolerance) || inside_convex(cell_q, {x, y}, tolerance);
  }
  static bool inside_convex(const std::vector<Vec>& poly, const Vec& p, double tolerance) {
    const std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = i + 1 == n ? 0 : i + 1;
      const Vec& a = poly[i];
      const Vec& b = poly[j];
      const double ex = b.x - a.x, ey = b.y - a.y;
      const double c = ex * (p.y - a.y) - ey * (p.x - a.x);
      if (c < -tolerance * std::sqrt(ex * ex + ey * ey)) return false;
    }
    return true;
  }
};

class Sifter {
 public:
  Sifter(std::span<const Sample> input, const SizingField& field, const SiftOptions& options)
      : field_(field), options_(options), domain_(field.domain()), rng_(options.seed) {
    const RadiusRange global = field.global_range();
    constant_radius_ = global.min == global.max ? global.max : 0;
    samples_.assign(input.begin(), input.end());
    judge_.neighbourhood() = {&field, constant_radius_, domain_, {}, {}, false};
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

  LocalDisk local_disk(std::uint32_t i) const {
    const Sample& s = samples_[i];
    const Vec& origin = judge_.origin();
    const double x = s.x - origin.x, y = s.y - origin.y, r2 = s.r * s.r;
    return {x, y, r2, x * x + y * y - r2, i};
  }

  // The power cell of `c` (among c's candidate neighbours) clipped to the domain and to the
  // bounding box of c's disk (the void inside the cell lies in the disk).
  void owner_cell(const LocalDisk& c, const LocalDisk& other, std::vector<Vec>& poly) {
    const double r = std::sqrt(c.r2);
    const Vec& origin = judge_.origin();
    const double x0 = std::max(-origin.x, c.x - r),
                 x1 = std::min(domain_.width - origin.x, c.x + r);
    const double y0 = std::max(-origin.y, c.y - r),
                 y1 = std::min(domain_.height - origin.y, c.y + r);
    poly.clear();
    if (!(x0 < x1 && y0 < y1)) return;
    poly.push_back({x0, y0});
    poly.push_back({x1, y0});
    poly.push_back({x1, y1});
    poly.push_back({x0, y1});
    clip_convex(poly, 2 * (other.x - c.x), 2 * (other.y - c.y), other.pw - c.pw, side_, clip_out_);
    for (const LocalDisk& j : judge_.near()) {
      if (poly.empty()) return;
      clip_convex(poly, 2 * (j.x - c.x), 2 * (j.y - c.y), j.pw - c.pw, side_, clip_out_);
    }
  }

  // The corners of V ∩ cell = cell \ ∪_N D_k (see the top of the file): the cell's vertices
  // (here), the crossings of its edges with the circles (add_edge_crossings) and the
  // circle-circle intersections inside it (add_circle_crossings), each kept when no other disk
  // of N covers it. Together with the farthest-point test of `judge` these are every point
  // where |x - o| can be largest over the void. Each returns false as soon as a corner proves
  // the pair cannot be replaced.
  bool add_cell_void(const std::vector<Vec>& cell) {
    for (const Vec& v : cell) {
      if (!judge_.covered(v.x, v.y, kNoIndex, kNoIndex) && !judge_.add_corner(v.x, v.y)) {
        return false;
      }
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
      for (const LocalDisk& k : judge_.near()) {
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
          if (!judge_.covered(x.x, x.y, k.index, kNoIndex) && !judge_.add_corner(x.x, x.y)) {
            return false;
          }
        }
      }
    }
    return true;
  }

  // All circle-circle crossings inside cell(p) or cell(q), each computed once for both.
  bool add_circle_crossings() {
    const NearDisks<LocalDisk>& near = judge_.near();
    for (std::size_t i = 0; i < near.size(); ++i) {
      for (std::size_t j = i + 1; j < near.size(); ++j) {
        if (!judge_.add_crossings(near[i], near[j])) return false;
      }
    }
    return true;
  }

  // N into the judge's list, and into ring_ the pairs of N consecutive around p or q (the pairs
  // whose circles' crossing is most likely a corner: the paper's L_pq).
  void gather_neighbours(std::uint32_t p, std::uint32_t q) {
    NearDisks<LocalDisk>& near = judge_.near();
    const Vec& origin = judge_.origin();
    near.clear();
    ring_.clear();
    constexpr std::uint32_t kNone = kNoIndex;
    auto add = [&](std::uint32_t i, Vh v) -> std::uint32_t {
      if (i == p || i == q) return kNone;
      for (std::uint32_t j = 0; j < near.size(); ++j) {
        if (near[j].index == i) return j;
      }
      if (v == Vh()) {
        near.offer(local_disk(i), true);
      } else {
        // From the vertex, which is in cache already: samples_ is in input order, so reading
        // it here was a cache miss per neighbour. The weight is exactly r^2 (see build()).
        const WeightedPoint& w = v->point();
        const double x = w.x() - origin.x, y = w.y() - origin.y, r2 = w.weight();
        near.offer({x, y, r2, x * x + y * y - r2, i}, true);
      }
      return static_cast<std::uint32_t>(near.size() - 1);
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
  // Before the cells are computed, a point covered by no disk of N is in cell(p) ∪ cell(q)
  // (clipped to the domain) iff it lies in D_p ∪ D_q and the domain: all of p's and q's
  // power-diagram neighbours are in N, so with pow_k(x) >= 0 for every k in N, x is in one of
  // the two cells iff pow_p(x) <= 0 or pow_q(x) <= 0. The judge tests that (cells = false),
  // tolerant like the cell tests of the full pass, so that the ring's corners are (up to
  // rounding) a subset of the full set.
  bool add_ring_crossings() {
    const NearDisks<LocalDisk>& near = judge_.near();
    judge_.neighbourhood().cells = false;
    for (const auto& [a, b] : ring_) {
      if (!judge_.add_crossings(near[a], near[b])) return false;
    }
    return true;
  }

  Outcome try_pair(std::uint32_t p, std::uint32_t q, std::vector<std::uint8_t>& dirty) {
    DCHECK(alive_[p] && alive_[q]);
    DCHECK_NE(p, q);
    const Sample& sp = samples_[p];
    const Sample& sq = samples_[q];
    double r_max = constant_radius_;
    if (r_max == 0) {
      // o is only accepted inside cell(p) ∪ cell(q), which lies in the disks' boxes.
      const Box box{std::max(0.0, std::min(sp.x - sp.r, sq.x - sq.r)),
                    std::max(0.0, std::min(sp.y - sp.r, sq.y - sq.r)),
                    std::min(domain_.width, std::max(sp.x + sp.r, sq.x + sq.r)),
                    std::min(domain_.height, std::max(sp.y + sp.r, sq.y + sq.r))};
      r_max = field_.radius_range(box).max;
    }
    judge_.start(domain_, sp, sq, kInsideTolerance * (sp.r + sq.r), r_max);
    NearDisks<LocalDisk>& near = judge_.near();
    gather_neighbours(p, q);
    while (near.overflow()) {  // again, with room for twice as many
      near.reserve(2 * near.capacity());
      gather_neighbours(p, q);
    }
    const LocalDisk dp = local_disk(p), dq = local_disk(q);
    // Likeliest corners first, so that most pairs are rejected early. For a maximal input the
    // ring's corners are a subset of the full set, which is recomputed from scratch for pairs
    // that pass; otherwise the ring can only reject more, never accept what the full set would
    // not.
    if (!add_ring_crossings()) return Outcome::kept;
    CellNeighbourhood& cells = judge_.neighbourhood();
    owner_cell(dp, dq, cells.cell_p);
    owner_cell(dq, dp, cells.cell_q);
    cells.cells = true;
    judge_.corners().clear();
    if (!add_cell_void(cells.cell_p) || !add_cell_void(cells.cell_q) ||
        !add_edge_crossings(cells.cell_p) || !add_edge_crossings(cells.cell_q) ||
        !add_circle_crossings()) {
      return Outcome::kept;
    }
    Vec o{};
    bool replace_by_nothing = judge_.corners().empty();  // the pair covers nothing alone
    if (!replace_by_nothing) {
      judge_.corner_hull();
      if (!judge_.resample(rng_, options_.placement, o)) return Outcome::kept;
    }
    // Accept: retriangulate locally (CGAL removes and inserts; both stay within the void).
    rt_.remove(handles_[p]);
    rt_.remove(handles_[q]);
    alive_[p] = alive_[q] = 0;
    handles_[p] = handles_[q] = Vh();
    for (const LocalDisk& k : near) dirty[k.index] = 1;
    Rt::Face_handle hint;
    if (!near.empty()) hint = handles_[near[0].index]->face();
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
  PairJudge<CellNeighbourhood> judge_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ring_;  // positions in N
  std::vector<std::pair<std::uint32_t, std::uint32_t>> side_ring_[2];
  std::vector<Vec> clip_out_;
  std::vector<double> side_;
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
