// Sifting constant-radius samples on a background grid, without a triangulation (sift.cpp
// picks this path when the field and the input's radii are one constant).

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "huge_page_allocator.hpp"
#include "sift_common.hpp"
#include "sift_corners.hpp"
#include "sift_geometry.hpp"
#include "sift_judge.hpp"
#include "sift_passes.hpp"
#include "sift_private_corners.hpp"
#include "sift_search.hpp"
#include "sift_vector_loops.hpp"

namespace stipple::sift_detail {
namespace {

// --- constant radius: a grid instead of the triangulation ------------------------------------
//
// When every disk has the same radius r (the field is constant and so are the input's radii),
// sifting needs no triangulation. A background grid of cell side just under r / sqrt(2) holds
// at most one sample per cell (two points in one cell are closer than r: a conflict), so
// updating it after a replacement is two stores and a load, and the disks that can bound a
// pair's void are found by scanning the cells within 2 r of p and q.
//
// The void is judged exactly, for any input, by the judge all paths share (sift_judge.hpp),
// with N = {k : |x_k - x_p| < 2r or |x_k - x_q| < 2r} (no other disk reaches D_p ∪ D_q). For
// every circle of N the farthest point from o is r + |x_k - o| > r away, so a valid o has none
// of them in V. With the input conflict-free (try_pair checks), p and q themselves lie in V,
// so V is never empty here.
//
// The sweep rejects most pairs before it gathers N, from corners of the void it knows already:
// the "private corners" of p and of q (see below), cached while the sweep passes them.

// The input, read in place, followed by the samples the sifter adds (a copy of the input
// would cost as much again in fresh pages as the grid's first pass reads).
class SampleStore {
 public:
  explicit SampleStore(std::span<const Sample> input) : input_(input) {
    // A replacement turns two samples into one: at most n / 2 new ones, no reallocation.
    added_.reserve(input.size() / 2 + 1);
  }
  std::size_t size() const { return input_.size() + added_.size(); }
  const Sample& operator[](std::size_t i) const {
    DCHECK_LT(i, size());
    return i < input_.size() ? input_[i] : added_[i - input_.size()];
  }
  const Sample& back() const { return added_.back(); }  // only after a push_back
  void push_back(const Sample& s) { added_.push_back(s); }
  std::span<const Sample> input() const { return input_; }
  std::span<const Sample> added() const { return added_; }

 private:
  std::span<const Sample> input_;
  detail::HugeVector<Sample> added_;
};

// The grid's neighbourhood for the shared judge (sift_judge.hpp): one constant radius, N's
// disks identified by their cells, and vector loops over N and the corners (find_corners_all
// fills them) for judge() and square_survives().
struct GridNeighbourhood {
  struct Disk {  // relative to the pair's midpoint
    double x, y;
    std::uint32_t index;  // its cell, which identifies it
    float angle;
  };
  static constexpr bool kEndsFirstFound = true;  // N is in cell order (see try_pair)
  static constexpr bool kPowerCells = false;
#if defined(__SSE2__)
  static constexpr bool kVectorLoops = true;
#else
  static constexpr bool kVectorLoops = false;  // then the judge's own loops, over the hull
#endif
  static constexpr std::size_t kFixedDisks = 12;    // |N| <= 12: 99.9%
  static constexpr std::size_t kFixedCorners = 16;  // 94% of voids

  double r_ = 1, r2_ = 1;
  bool soa = false;  // whether fx, fy hold N and kx, ky the corners (the vector loops)
  std::vector<double> fx = std::vector<double>(68), fy = std::vector<double>(68);
  std::vector<double> kx, ky;  // the corners in columns (corners_soa)
  std::size_t corner_count = 0;

  double r(const Disk&) const {
    return r_;
  }
  double r2(const Disk&) const {
    return r2_;
  }
  double radius_at(double, double) const {
    return r_;
  }
  bool square_reaches(double, double, double, double, double) const {
    return true;
  }
  bool crossings(double ax, double ay, double, double, double bx, double by, double, double,
                 Vec (&x)[2]) const {
    const double ex = bx - ax, ey = by - ay;
    const double d2 = ex * ex + ey * ey;
    if (d2 >= 4 * r2_ || d2 == 0) return false;
    equal_crossings(ax, ay, ex, ey, d2, r2_, x[0].x, x[0].y, x[1].x, x[1].y);
    return true;
  }

  // `corners` into kx, ky, padded with copies of p (the last but one) to an even count and to
  // kFixedCorners: a corner twice changes no test.
  void corners_soa(const CornerSet& corners, const Vec& p) {
    const std::size_t count = corners.size();
    const std::size_t padded = std::max<std::size_t>(kFixedCorners, (count + 1) / 2 * 2);
    if (kx.size() < padded) {
      kx.resize(padded);
      ky.resize(padded);
    }
    for (std::size_t i = 0; i < count; ++i) {
      kx[i] = corners[i].x;
      ky[i] = corners[i].y;
    }
    for (std::size_t i = count; i < padded; ++i) {
      kx[i] = p.x;
      ky[i] = p.y;
    }
    corner_count = count;
  }

  bool vectorized() const {
    return kVectorLoops && soa;
  }
#if defined(__SSE2__)
  // Whether o is clear of the n disks of N, with the farthest corner in worst (PairJudge).
  bool vector_judge(const Vec& o, std::size_t n, double& worst) const {
    // Without a branch per disk or corner (the outcomes are random); o fails if it is in
    // a disk of N or too far from a corner, in any order.
    const double apart = r2_ * (1 + kConflictMargin);
    const __m128d vx = _mm_set1_pd(o.x), vy = _mm_set1_pd(o.y);
    std::uint64_t inside = 0;
    for_each_step<2, kFixedDisks>(n, [&](std::size_t i) {
      const __m128d dx = _mm_sub_pd(vx, _mm_loadu_pd(fx.data() + i));
      const __m128d dy = _mm_sub_pd(vy, _mm_loadu_pd(fy.data() + i));
      const __m128d d2 = _mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy));
      inside |= std::uint64_t(_mm_movemask_pd(_mm_cmplt_pd(d2, _mm_set1_pd(apart)))) << i;
    });
    // (Past n, fx holds p's and q's centres, far points, then those of earlier pairs: not
    // disks of N.)
    if ((inside & ((std::uint64_t(1) << n) - 1)) != 0) return false;
    // The farthest corner (a max is exact: in any order, the same value).
    __m128d far = _mm_setzero_pd();
    for_each_step<2, kFixedCorners>(corner_count, [&](std::size_t i) {
      const __m128d dx = _mm_sub_pd(_mm_loadu_pd(kx.data() + i), vx);
      const __m128d dy = _mm_sub_pd(_mm_loadu_pd(ky.data() + i), vy);
      far = _mm_max_pd(far, _mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)));
    });
    worst = std::max(_mm_cvtsd_f64(far), _mm_cvtsd_f64(_mm_unpackhi_pd(far, far)));
    return true;
  }
  // Whether the square [lx0, lx1] x [ly0, ly1] (relative) is within r of every corner and
  // inside none of the n disks of N.
  bool vector_square(double lx0, double ly0, double lx1, double ly1, std::size_t n) const {
    // The same tests without a branch per corner or disk (the outcomes are random). Only
    // dx * dx counts, so a max giving a -0 for a 0 changes nothing.
    const __m128d zero = _mm_setzero_pd();
    const __m128d sign = _mm_set1_pd(-0.0);
    const __m128d vx0 = _mm_set1_pd(lx0), vx1 = _mm_set1_pd(lx1);
    const __m128d vy0 = _mm_set1_pd(ly0), vy1 = _mm_set1_pd(ly1), r2 = _mm_set1_pd(r2_);
    __m128d failing = zero;
    for_each_step<2, kFixedCorners>(corner_count, [&](std::size_t i) {
      const __m128d cx = _mm_loadu_pd(kx.data() + i), cy = _mm_loadu_pd(ky.data() + i);
      __m128d dx = _mm_max_pd(_mm_max_pd(_mm_sub_pd(vx0, cx), zero), _mm_sub_pd(cx, vx1));
      __m128d dy = _mm_max_pd(_mm_max_pd(_mm_sub_pd(vy0, cy), zero), _mm_sub_pd(cy, vy1));
      failing =
          _mm_or_pd(failing, _mm_cmpge_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), r2));
    });
    const bool fail = _mm_movemask_pd(failing) != 0;
    std::uint64_t inside = 0;
    for_each_step<2, kFixedDisks>(n, [&](std::size_t i) {
      const __m128d kx2 = _mm_loadu_pd(fx.data() + i), ky2 = _mm_loadu_pd(fy.data() + i);
      const __m128d fx2 = _mm_max_pd(_mm_andnot_pd(sign, _mm_sub_pd(vx0, kx2)),
                                     _mm_andnot_pd(sign, _mm_sub_pd(vx1, kx2)));
      const __m128d fy2 = _mm_max_pd(_mm_andnot_pd(sign, _mm_sub_pd(vy0, ky2)),
                                     _mm_andnot_pd(sign, _mm_sub_pd(vy1, ky2)));
      const __m128d f2 = _mm_add_pd(_mm_mul_pd(fx2, fx2), _mm_mul_pd(fy2, fy2));
      inside |= std::uint64_t(_mm_movemask_pd(_mm_cmplt_pd(f2, r2))) << i;
    });
    return !fail && (inside & ((std::uint64_t(1) << n) - 1)) == 0;
  }
#endif
};

class GridSifter : CellIndex {  // CellIndex: the grid
 public:
  GridSifter(std::span<const Sample> samples, double r, Domain domain, const SiftOptions& options)
      : options_(options),
        domain_(domain),
        rng_(options.seed),
        r_(r),
        r2_(r * r),
        samples_(samples) {
    reach2_ = 4 * r2_ * (1 - kCoverMargin);
    judge_.neighbourhood().r_ = r;
    judge_.neighbourhood().r2_ = r2_;
    // Slightly enlarged, so that a disk left out of N is certainly more than r(1 + margin)
    // from any o inside D_p ∪ D_q.
    gather2_ = 4 * r2_ * (1 + kPairGather);
    cell_ = r / std::sqrt(2.0) * (1 - kCellShrink);
    inv_side_ = 1 / cell_;
    columns_ = static_cast<std::size_t>(domain_.width * inv_side_) + 1;
    inv_columns_ = 1.0 / double(columns_);
    rows_ = static_cast<std::size_t>(domain_.height * inv_side_) + 1;
    strip_rows_ = static_cast<std::size_t>(std::ceil(kSweepStrip * r * inv_side_));
    // The most cells a scan can meet: 6 r (1 + 1e-6) wide for a pair, 4 r for partners.
    const std::size_t pair_side = static_cast<std::size_t>(kPairCells * r * inv_side_) + 3;
    const std::size_t partner_side = static_cast<std::size_t>(kPartnerCells * r * inv_side_) + 3;
    judge_.near().reserve(pair_side * pair_side);
    partner_storage_.resize(2 * partner_side * partner_side);
    for (Neighbours* nb : {&nb_u_, &nb_v_}) {
      nb->x.resize(partner_side * partner_side);
      nb->y.resize(partner_side * partner_side);
    }
    nb_u_.cell.resize(partner_side * partner_side);
    nb_v_.cell.resize(partner_side * partner_side);
    nb_take_.resize(partner_side * partner_side);
    partner_list_.resize(partner_side * partner_side);
    pair_i_.resize(partner_side * partner_side * partner_side * partner_side / 2 + 1);
    pair_j_.resize(pair_i_.size());
    cand_x_.resize(2 * pair_i_.size());
    cand_y_.resize(2 * pair_i_.size());
    key_.resize(64);
    pa_.resize(64 * 64);
    pb_.resize(64 * 64);
    cand_skip_.resize(2 * 64 * 64);
    if (cand_x_.size() < cand_skip_.size()) {
      cand_x_.resize(cand_skip_.size());
      cand_y_.resize(cand_skip_.size());
    }
    priv_x_.resize(cand_x_.size());
    near_fx_.resize(partner_side * partner_side + 8);
    near_fy_.resize(partner_side * partner_side + 8);
    priv_y_.resize(cand_x_.size());
    // update_private's box: a, b and c lie within 3 r, and 2 r (1 + 1e-5) around them.
    const std::size_t update_side = static_cast<std::size_t>(kUpdateCells * r * inv_side_) + 3;
    update_hits_.resize(update_side * update_side);
    inv_r_ = 1 / r;
    // A little more than try_pair's N (4 r^2 (1 + 1e-6)), so that the neighbours of p and q
    // hold all of N whatever the rounding (see try_pair); further disks do not reach D_w.
    pc_reach2_ = 4 * r2_ * (1 + kNeighbourReach);
  }

  // Fills the grid; false when the grid would be too large for the input or two samples share
  // a cell (a conflict, which the triangulation path handles).
  bool build() {
    const double cells = double(columns_) * double(rows_);
    if (cells > 64.0 * double(samples_.size()) + 4096 || cells >= double(kNoIndex)) return false;
    grid_.assign(columns_ * rows_, Slot{});
    const std::span<const Sample> input = samples_.input();
    for (std::size_t i = 0; i < input.size(); ++i) {
      Slot& s = grid_[cell_of(input[i].x, input[i].y)];
      if (s.index != kNoIndex) return false;
      s = {input[i].x, input[i].y, static_cast<std::uint32_t>(i), 1, 0};
    }
    const std::size_t strips = (rows_ + strip_rows_ - 1) / strip_rows_;
    words_per_column_ = (strip_rows_ + 63) / 64;
    row_word_.resize(rows_);
    row_bit_.resize(rows_);
    for (std::size_t cy = 0; cy < rows_; ++cy) {
      const std::size_t strip = cy / strip_rows_, in = cy - strip * strip_rows_;
      row_word_[cy] = static_cast<std::uint32_t>(strip * columns_ * words_per_column_ + in / 64);
      row_bit_[cy] = static_cast<std::uint8_t>(in % 64);
    }
    dirty_bits_.assign(strips * columns_ * words_per_column_, 0);
    next_bits_.assign(dirty_bits_.size(), 0);
    for (std::size_t i = 0; i < input.size(); ++i) {
      mark(dirty_bits_, cell_of(input[i].x, input[i].y));
    }
    alive_.reserve(input.size() + input.size() / 2 + 1);
    alive_.assign(samples_.size(), 1);
    return true;
  }

  void accelerator_counts(SiftStats& stats) const {
    stats.corner_cache_lookups = cache_.lookups();
    stats.corner_cache_hits = cache_.hits();
    stats.neighbour_list_lookups = cache_.list_lookups();
    stats.neighbour_list_hits = cache_.list_hits();
    stats.near_list_gathers = judge_.near().gathers();
    stats.near_list_overflows = judge_.near().overflows();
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
      if (options_.order == PairOrder::sweep) {
        // Only the cells marked in either set can have a flag set.
        std::size_t word = 0;
        for (std::size_t y0 = 0; y0 < rows_; y0 += strip_rows_) {
          for (std::size_t cx = 0; cx < columns_; ++cx) {
            for (std::size_t w = 0; w < words_per_column_; ++w, ++word) {
              for (std::uint64_t bits = dirty_bits_[word] | next_bits_[word]; bits != 0;
                   bits &= bits - 1) {
                const std::size_t cy =
                    y0 + w * 64 + static_cast<std::size_t>(std::countr_zero(bits));
                Slot& slot = grid_[cy * columns_ + cx];
                slot.dirty = slot.next_dirty;
                slot.next_dirty = 0;
              }
            }
          }
        }
        dirty_bits_.swap(next_bits_);
        std::fill(next_bits_.begin(), next_bits_.end(), 0);
      } else {
        for (Slot& slot : grid_) {
          slot.dirty = slot.next_dirty;
          slot.next_dirty = 0;
        }
      }
    }
    if (options_.validate_triangulation) stats.triangulation_valid = grid_valid();
    std::vector<Sample> out;
    out.reserve(static_cast<std::size_t>(std::count(alive_.begin(), alive_.end(), 1)));
    advise_huge_pages(out.data(), out.capacity() * sizeof(Sample));
    const std::span<const Sample> input = samples_.input(), added = samples_.added();
    for (std::size_t i = 0; i < input.size(); ++i) {
      if (alive_[i]) out.push_back(input[i]);
    }
    for (std::size_t i = 0; i < added.size(); ++i) {
      if (alive_[input.size() + i]) out.push_back(added[i]);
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
  using Disk = GridNeighbourhood::Disk;

  // The sweep's cells in bit sets (dirty_bits_: Slot::dirty may be set, next_bits_:
  // Slot::next_dirty may be), a word per 64 rows of a strip's column, in sweep order.
  void mark(std::vector<std::uint64_t>& bits, std::size_t cell) {
    const auto [cx, cy] = column_row(cell);
    bits[row_word_[cy] + cx * words_per_column_] |= std::uint64_t(1) << row_bit_[cy];
  }
  // A cell's column and row, without a division (the estimate is off by one at most).
  std::pair<std::size_t, std::size_t> column_row(std::size_t cell) const {
    std::size_t cy = static_cast<std::size_t>(double(cell) * inv_columns_);
    if (cy * columns_ > cell) --cy;
    if ((cy + 1) * columns_ <= cell) ++cy;
    return {cell - cy * columns_, cy};
  }

  bool grid_valid() const {
    std::size_t alive = 0, occupied = 0;
    const bool in_own_cell = every_live(samples_.size(), alive_, alive, [this](std::size_t i) {
      const Slot& s = grid_[cell_of(samples_[i].x, samples_[i].y)];
      return s.index == i && s.x == samples_[i].x && s.y == samples_[i].y;
    });
    if (!in_own_cell) return false;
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
    Slot* taken = out + n;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (take(out[i])) taken[kept++] = out[i];
    }
    partners_ = std::span<const Slot>(taken, kept);
  }

  // u's neighbours within 2 r (1 + 2e-6), relative and in units of r, into nb_u_ (in cell (ucx,
  // ucy)), and the sweep's partners of u among them, in grid order, into partners_ (indices
  // into nb_u_): those within 2 r, clean or later in the sweep (strips of strip_rows_ rows
  // bottom to top, each swept column by column from left to right, each column bottom to top).
  // `listed`: u's neighbours' cells as a gather found them (remember_neighbours), when no
  // replacement has come near u since; else nullptr.
  void sweep_partners(const Slot& u, std::size_t ucx, std::size_t ucy, const std::uint32_t* listed,
                      std::size_t listed_count) {
    const std::size_t strip0 = ucy / strip_rows_ * strip_rows_, strip1 = strip0 + strip_rows_;
    std::uint8_t* take = nb_take_.data();
    const double near2 = reach2_;
    const std::size_t columns = columns_;
    // Later in the sweep: a later strip, or the same strip and a later column, or the same
    // column and a later row: iff cx + 1 > after.
    const auto after_in_row = [&](std::size_t cy) -> std::size_t {
      return cy >= strip1 ? 0 : cy < strip0 ? columns + 1 : cy > ucy ? ucx : ucx + 1;
    };
    if (listed != nullptr) {
      neighbours_from_list(u, listed, listed_count, nb_u_,
                           [&](std::size_t m, std::uint32_t cell, const Slot& s, double d2) {
                             const auto [cx, cy] = column_row(cell);
                             take[m] = (d2 < near2) & (!s.dirty | (cx + 1 > after_in_row(cy)));
                           });
    } else {
      gather_neighbours(
          u, nb_u_, after_in_row,
          [&](std::size_t m, std::size_t after, std::size_t cx, std::size_t, const Slot& s,
              double d2) { take[m] = (d2 < near2) & (!s.dirty | (cx + 1 > after)); });
    }
    const std::size_t m = nb_u_.count;
    std::uint32_t* out = partner_list_.data();
    std::size_t n = 0;
    for (std::size_t i = 0; i < m; ++i) {
      out[n] = static_cast<std::uint32_t>(i);
      n += take[i];
    }
    partner_count_ = n;
  }

  // --- private corners ---------------------------------------------------------------------
  //
  // A crossing of two circles of w's neighbours that lies in D_w, in the domain, and strictly
  // inside no other disk is covered by w alone: it lies in the void of every pair (w, v), and
  // the full path finds it among that void's corners (both circles are in N, or one is v's).
  // Two of these points of a pair's void, or one and the other centre, 2 r apart reject the
  // pair as the full path would (at its corners, before it draws a random number), so the
  // output stays the same. They reject about 19 pairs in 20, from a few per sample, cached for
  // the samples the sweep is passing (16 columns of the strip). The tolerances are stricter
  // than in_void's, and nearly tangent circles, whose crossings are ill-conditioned, are left
  // out. (Crossings with w's own circle are never private in a maximal sample: the others
  // cover that circle.)
  static constexpr int kMaxPrivate = PrivateCornerCache::kMaxPrivate;
  static constexpr std::uint16_t kNotListed = PrivateCornerCache::kNotListed;
  static constexpr double kFar = 1e9;  // in units of r
  // 2 r, in units of r, with room for the rounding of the corners' floats.
  static constexpr float kApart = 4 * (1 + kApartFloatMargin);
  using PrivateCorners = PrivateCornerCache::Entry;
  // Two doubles, for the loops the compiler does not vectorize by itself.
  using Pair = double __attribute__((vector_size(16)));
  using Mask = std::int64_t __attribute__((vector_size(16)));
  // A sample's neighbours within 2 r (1 + 2e-6), relative, in units of r; the kFixedNeighbours
  // entries after count hold a point far from every disk (so that loops may take two at a time,
  // or a fixed number; see far_after).
  struct Neighbours {
    std::vector<double> x, y;
    std::vector<std::uint32_t> cell;
    std::size_t count = 0;
  };

  // Ends nb after `count` neighbours: far points up to kFixedNeighbours and beyond count.
  static void far_after(Neighbours& nb, std::size_t count) {
    for (std::size_t k = 0; k < kFixedNeighbours; ++k) {
      nb.x[count + k] = kFar;
      nb.y[count + k] = kFar;
    }
    nb.count = count;
  }
  static constexpr std::size_t kFixedNeighbours = 10;

  // The private corners of the sample at (wx, wy), from its neighbours.
  void compute_private(double wx, double wy, const Neighbours& nb, PrivateCorners& e) {
    const std::size_t n = nb.count;
    const double* nx = nb.x.data();
    const double* ny = nb.y.data();
    // Uncovered: |x - k|^2 >= r^2 (1 + margin) for every k but the two circles through x (for
    // which it is r^2 up to rounding, below the bound): at most two under it. (The margin
    // only has to exceed the rounding: a crossing left out only rejects fewer pairs here.)
    constexpr double kInside = 1 - kInsideCrossingMargin;  // a crossing well inside D_w
    constexpr double kTangent = 4 * (1 - kTangentMargin);
    // Branch-free throughout: the outcomes are random. The pairs of circles that cross ...
    std::uint16_t* pi = pair_i_.data();
    std::uint16_t* pj = pair_j_.data();
    std::size_t pairs = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Pair xi = {nx[i], nx[i]}, yi = {ny[i], ny[i]};
      for (std::size_t j = i + 1; j < n; j += 2) {  // two at a time
        Pair xj, yj;
        std::memcpy(&xj, nx + j, sizeof xj);
        std::memcpy(&yj, ny + j, sizeof yj);
        const Pair ex = xj - xi, ey = yj - yi, d2 = ex * ex + ey * ey;
        const Mask cross = (d2 < kTangent) & (d2 >= 0.25);
        pi[pairs] = static_cast<std::uint16_t>(i);
        pj[pairs] = static_cast<std::uint16_t>(j);
        pairs -= cross[0];
        pi[pairs] = static_cast<std::uint16_t>(i);
        pj[pairs] = static_cast<std::uint16_t>(j + 1);
        pairs -= cross[1];
      }
    }
    // ... their crossings well inside D_w ...
    double* cx = cand_x_.data();
    double* cy = cand_y_.data();
    std::size_t cands = 0;
    std::size_t k = 0;
#if defined(__SSE2__)
    // Two pairs at a time (the square roots and divisions dominate).
    for (; k + 1 < pairs; k += 2) {
      const Crossings c = crossings_of(nx, ny, pi[k], pj[k], pi[k + 1], pj[k + 1], 1.0);
      const double *x0 = c.x0, *y0 = c.y0, *x1 = c.x1, *y1 = c.y1;
      for (int l = 0; l < 2; ++l) {
        cx[cands] = x0[l];
        cy[cands] = y0[l];
        cands += x0[l] * x0[l] + y0[l] * y0[l] <= kInside;
        cx[cands] = x1[l];
        cy[cands] = y1[l];
        cands += x1[l] * x1[l] + y1[l] * y1[l] <= kInside;
      }
    }
#endif
    for (; k < pairs; ++k) {
      Crossings c;
      crossing_scalar(nx, ny, pi[k], pj[k], 1.0, c, 0);
      const double x0 = c.x0[0], y0 = c.y0[0], x1 = c.x1[0], y1 = c.y1[0];
      cx[cands] = x0;
      cy[cands] = y0;
      cands += x0 * x0 + y0 * y0 <= kInside;
      cx[cands] = x1;
      cy[cands] = y1;
      cands += x1 * x1 + y1 * y1 <= kInside;
    }
    // ... that no other disk covers, in the domain.
    // (Branch-free too; the first kMaxPrivate of them are kept.)
    std::size_t count = 0;
    const double width = domain_.width, height = domain_.height;
    const double r = r_;
    float* px = priv_x_.data();
    float* py = priv_y_.data();
#if defined(__SSE2__)
    // In floats, four neighbours at a time. Positions are within 4 r, in units of r, so the
    // floats' errors in a d^2 near 1 stay below 2e-6, and kClearFloat's margin is 1e-5: a
    // crossing counted uncovered is more than r from every disk but its two, which are
    // counted (the doubles' test, in the other branch, keeps a few more near-misses).
    float* fx = near_fx_.data();
    float* fy = near_fy_.data();
    const std::size_t n4 = std::max<std::size_t>(8, (n + 3) / 4 * 4);
    for (std::size_t i = 0; i < n4; ++i) {  // n4 < n + kFixedNeighbours: far points after n
      fx[i] = static_cast<float>(nx[i]);
      fy[i] = static_cast<float>(ny[i]);
    }
    constexpr float kClearFloat = 1 + kClearFloatMargin;
    const __m128 clear = _mm_set1_ps(kClearFloat);
    for (std::size_t c = 0; c < cands; ++c) {
      const double x = cx[c], y = cy[c];
      const __m128 vx = _mm_set1_ps(static_cast<float>(x)), vy = _mm_set1_ps(static_cast<float>(y));
      __m128i under = _mm_setzero_si128();
      const auto four = [&](std::size_t i) {
        const __m128 dx = _mm_sub_ps(vx, _mm_loadu_ps(fx + i));
        const __m128 dy = _mm_sub_ps(vy, _mm_loadu_ps(fy + i));
        const __m128 d2 = _mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy));
        under = _mm_sub_epi32(under, _mm_castps_si128(_mm_cmplt_ps(d2, clear)));
      };
      for_each_step<4, 8>(n, four);  // 98% of samples have 8 neighbours or fewer
      under = _mm_add_epi32(under, _mm_shuffle_epi32(under, _MM_SHUFFLE(1, 0, 3, 2)));
      under = _mm_add_epi32(under, _mm_shuffle_epi32(under, _MM_SHUFFLE(2, 3, 0, 1)));
      const double gx = wx + x * r, gy = wy + y * r;  // in the domain (Domain::contains)
      const bool in = (gx >= 0) & (gy >= 0) & (gx <= width) & (gy <= height);
      px[count] = static_cast<float>(x);
      py[count] = static_cast<float>(y);
      count += (_mm_cvtsi128_si32(under) <= 2) & in;
    }
#else
    constexpr double kClear = 1 + kClearDoubleMargin;
    for (std::size_t c = 0; c < cands; ++c) {
      const double x = cx[c], y = cy[c];
      // Two neighbours at a time (the lists end with a far sentinel, see Neighbours).
      const Pair vx = {x, x}, vy = {y, y};
      Mask under = {0, 0};
      const auto two = [&](std::size_t i) {
        Pair kx, ky;
        std::memcpy(&kx, nx + i, sizeof kx);
        std::memcpy(&ky, ny + i, sizeof ky);
        const Pair dx = vx - kx, dy = vy - ky;
        under -= dx * dx + dy * dy < kClear;
      };
      for_each_step<2, kFixedNeighbours>(n, two);     // far points after n
      const double gx = wx + x * r, gy = wy + y * r;  // in the domain (Domain::contains)
      const bool in = (gx >= 0) & (gy >= 0) & (gx <= width) & (gy <= height);
      px[count] = static_cast<float>(x);
      py[count] = static_cast<float>(y);
      count += (under[0] + under[1] <= 2) & in;
    }
#endif
    count = std::min<std::size_t>(count, kMaxPrivate);
    std::memcpy(e.x, px, count * sizeof(float));
    std::memcpy(e.y, py, count * sizeof(float));
    e.count = static_cast<std::uint16_t>(count);
    e.complete = 1;
  }

  static std::size_t pc_slot(std::size_t cx, std::size_t cy) {
    return PrivateCornerCache::slot(cx, cy);
  }

  // Keeps the cells of the neighbours nb just gathered for the sample of entry e (in `slot`),
  // so that visiting it later needs no scan while no replacement comes near it.
  void remember_neighbours(std::size_t slot, const Neighbours& nb, PrivateCorners& e) {
    cache_.remember(slot, nb.cell.data(), nb.count, e);
  }

  // The neighbours of w from the cells remember_neighbours kept (and update_private kept up to
  // date): the same entries in the same order as a gather would find, from the same slots,
  // so to the same bits. each(m, cell, slot, d2) is called for every one.
  template <class Each>
  void neighbours_from_list(const Slot& w, const std::uint32_t* list, std::size_t count,
                            Neighbours& nb, Each&& each) {
    double* nx = nb.x.data();
    double* ny = nb.y.data();
    std::uint32_t* cells = nb.cell.data();
    const double wx = w.x, wy = w.y, inv_r = inv_r_;
    for (std::size_t m = 0; m < count; ++m) {
      const std::uint32_t cell = list[m];
      const Slot& s = grid_[cell];
      const double dx = s.x - wx, dy = s.y - wy, d2 = dx * dx + dy * dy;
      nx[m] = dx * inv_r;
      ny[m] = dy * inv_r;
      cells[m] = cell;
      each(m, cell, s, d2);
    }
    far_after(nb, count);
  }
  void neighbours_from_list(const Slot& w, const std::uint32_t* list, std::size_t count,
                            Neighbours& nb) {
    neighbours_from_list(w, list, count, nb,
                         [](std::size_t, std::uint32_t, const Slot&, double) {});
  }

  // The neighbours of w (which is not in the grid's empty cells) into nb. For the sweep's
  // partners, row(cy) is computed once a row and each(m, row(cy), cx, cy, slot, d2) is called
  // for every cell scanned, m being the place its entry has (kept or not).
  void gather_neighbours(const Slot& w, Neighbours& nb) {
    gather_neighbours(
        w, nb, [](std::size_t) { return 0; },
        [](std::size_t, int, std::size_t, std::size_t, const Slot&, double) {});
  }
  template <class Row, class Each>
  void gather_neighbours(const Slot& w, Neighbours& nb, Row&& row_of_cells, Each&& each) {
    const double reach = 2 * r_ * (1 + kNeighbourScan);  // covers pc_reach2_
    const std::size_t cx0 = column_of(w.x - reach), cx1 = column_of(w.x + reach);
    const std::size_t cy0 = row_of(w.y - reach), cy1 = row_of(w.y + reach);
    double* nx = nb.x.data();
    double* ny = nb.y.data();
    std::uint32_t* cells = nb.cell.data();
    // In locals: the stores below could alias the members.
    const double wx = w.x, wy = w.y, inv_r = inv_r_, reach2 = pc_reach2_;
    const std::uint32_t self = w.index;
    const Slot* grid = grid_.data();
    const std::size_t columns = columns_;
    std::size_t m = 0;
    for (std::size_t cy = cy0; cy <= cy1; ++cy) {
      const auto per_row = row_of_cells(cy);
      const Slot* row = grid + cy * columns;
      for (std::size_t cx = cx0; cx <= cx1; ++cx) {
        const Slot& s = row[cx];
        const double dx = s.x - wx, dy = s.y - wy, d2 = dx * dx + dy * dy;
        nx[m] = dx * inv_r;
        ny[m] = dy * inv_r;
        cells[m] = static_cast<std::uint32_t>(cy * columns + cx);
        each(m, per_row, cx, cy, s, d2);
        m += (d2 < reach2) & (s.index != self);
      }
    }
    far_after(nb, m);
  }

  // After the replacement of a and b by c: forgets the private corners of a's and b's cells,
  // and keeps of every sample's within 2 r of one of them those still private (not on a's or
  // b's circle, not covered by c); its remembered neighbours become those a gather would find
  // now: without a's and b's cells, with c's in cell order if c is near enough.
  void update_private(const Vec& a, const Vec& b, const Vec& c) {
    const std::uint32_t cell_a = static_cast<std::uint32_t>(cell_of(a.x, a.y));
    const std::uint32_t cell_b = static_cast<std::uint32_t>(cell_of(b.x, b.y));
    const std::uint32_t cell_c = static_cast<std::uint32_t>(cell_of(c.x, c.y));
    for (const Vec& gone : {a, b}) {
      const std::size_t cx = column_of(gone.x), cy = row_of(gone.y);
      PrivateCorners& e = cache_.entry(pc_slot(cx, cy));
      if (e.cell == cy * columns_ + cx) e.cell = kNoIndex;
    }
    const double reach = 2 * r_ * (1 + kNeighbourBox), reach2 = reach * reach;
    const std::size_t cx0 = column_of(std::min({a.x, b.x, c.x}) - reach);
    const std::size_t cx1 = column_of(std::max({a.x, b.x, c.x}) + reach);
    const std::size_t cy0 = row_of(std::min({a.y, b.y, c.y}) - reach);
    const std::size_t cy1 = row_of(std::max({a.y, b.y, c.y}) + reach);
    constexpr float kNear =
        1 + kNearFloatMargin;  // on or inside a circle, with room for the floats
    // The cells' cache entries, without a branch per cell (a third of them are occupied).
    const std::size_t box = (cx1 - cx0 + 1) * (cy1 - cy0 + 1);
    if (update_hits_.size() < box) update_hits_.resize(box);
    std::uint16_t* hits = update_hits_.data();
    std::size_t found = 0;
    for (std::size_t cy = cy0; cy <= cy1; ++cy) {
      for (std::size_t cx = cx0; cx <= cx1; ++cx) {
        const std::size_t slot = pc_slot(cx, cy);
        hits[found] = static_cast<std::uint16_t>(slot);
        found += cache_.entry(slot).cell == cy * columns_ + cx;
      }
    }
    for (std::size_t k = 0; k < found; ++k) {
      const std::size_t slot = hits[k];
      PrivateCorners& e = cache_.entry(slot);
      const Slot& w = grid_[e.cell];
      const Vec rel[3] = {{(a.x - w.x) * inv_r_, (a.y - w.y) * inv_r_},
                          {(b.x - w.x) * inv_r_, (b.y - w.y) * inv_r_},
                          {(c.x - w.x) * inv_r_, (c.y - w.y) * inv_r_}};
      bool near = false;
      for (const Vec& q : rel) near |= q.x * q.x + q.y * q.y < reach2 * inv_r_ * inv_r_;
      if (!near) continue;
      std::uint16_t kept = 0;
      for (std::uint16_t i = 0; i < e.count; ++i) {
        bool off = true;
        for (const Vec& q : rel) {
          const float dx = e.x[i] - static_cast<float>(q.x);
          const float dy = e.y[i] - static_cast<float>(q.y);
          off &= dx * dx + dy * dy >= kNear;
        }
        e.x[kept] = e.x[i];
        e.y[kept] = e.y[i];
        kept += off;
      }
      e.count = kept;
      e.complete = 0;
      if (e.listed != kNotListed) {
        std::uint32_t* list = cache_.listed(slot);
        std::size_t m = 0;
        for (std::size_t i = 0; i < e.listed; ++i) {
          list[m] = list[i];
          m += (list[i] != cell_a) & (list[i] != cell_b);
        }
        // As gather_neighbours tests it (c's slot holds c's coordinates).
        const double dx = c.x - w.x, dy = c.y - w.y;
        if (dx * dx + dy * dy < pc_reach2_) {
          if (m == PrivateCornerCache::kMaxListed) {
            e.listed = kNotListed;
            continue;
          }
          std::size_t at = m;
          while (at > 0 && list[at - 1] > cell_c) {
            list[at] = list[at - 1];
            --at;
          }
          list[at] = cell_c;
          ++m;
        }
        e.listed = static_cast<std::uint16_t>(m);
      }
    }
  }

  // Whether one of u's private corners is 2 r from v's centre.
  bool far_from_centre(const Slot& u, const PrivateCorners& pu, const Slot& v) const {
    const float dx = static_cast<float>((v.x - u.x) * inv_r_);
    const float dy = static_cast<float>((v.y - u.y) * inv_r_);
    // Four at a time, over all kMaxPrivate slots (those past count are finite floats: the
    // cache starts zeroed), masked to count.
    return any_far<kMaxPrivate>(pu.x, pu.y, pu.count, dx, dy, kApart);
  }

  // Whether a private corner of u and one of v are 2 r apart.
  bool corners_apart(const Slot& u, const PrivateCorners& pu, const Slot& v,
                     const PrivateCorners& pv) const {
    const float dx = static_cast<float>((v.x - u.x) * inv_r_);
    const float dy = static_cast<float>((v.y - u.y) * inv_r_);
    return any_apart<kMaxPrivate>(pu.x, pu.y, pu.count, pv.x, pv.y, pv.count, dx, dy, kApart);
  }

  // Whether the private corners reject (u, v), u's in pu_ (from the cache entry eu, with its
  // neighbours in nb_u_), v's in cell vcell: computed, or completed, only when needed.
  bool private_rejects(const Slot& u, PrivateCorners& eu, std::size_t uslot, const Slot& v,
                       std::uint32_t vcell) {
    if (far_from_centre(u, pu_, v)) return true;
    const auto [vcx, vcy] = column_row(vcell);
    const std::size_t vslot = pc_slot(vcx, vcy);
    PrivateCorners* ev = &cache_.entry(vslot);
    if (!cache_.holds(vslot, vcell)) {
      gather_neighbours(v, nb_v_);
      ev->cell = vcell;
      compute_private(v.x, v.y, nb_v_, *ev);
      remember_neighbours(vslot, nb_v_, *ev);
    }
    if (far_from_centre(v, *ev, u) || corners_apart(u, pu_, v, *ev)) return true;
    if (!pu_.complete) {
      compute_private(u.x, u.y, nb_u_, pu_);
      if (eu.cell == pu_.cell) {
        remember_neighbours(uslot, nb_u_, pu_);
        eu = pu_;
      }
      if (far_from_centre(u, pu_, v) || corners_apart(u, pu_, v, *ev)) return true;
    }
    if (!ev->complete) {
      if (ev->listed != kNotListed) {
        neighbours_from_list(v, cache_.listed(vslot), ev->listed, nb_v_);
      } else {
        gather_neighbours(v, nb_v_);
        remember_neighbours(vslot, nb_v_, *ev);
      }
      compute_private(v.x, v.y, nb_v_, *ev);
      if (far_from_centre(v, *ev, u) || corners_apart(u, pu_, v, *ev)) return true;
    }
    return false;
  }

  void report(double fraction, const SiftStats& stats) {
    if (progress_.enabled()) progress_.report(fraction, stats.passes);
  }

  void count(Outcome outcome, SiftStats& stats) {
    ++stats.pairs_tried;
    if (outcome == Outcome::replaced) ++stats.pairs_replaced;
  }

  // One sweep: every dirty sample in sweep order, with its partners that are clean or come
  // later in the sweep (a pair of two dirty samples is tried once, from the first).
  // Not inlined into run(): there GCC compiles the sweep's loops a third slower.
  __attribute__((noinline)) void sweep_pass(SiftStats& stats) {
    const std::size_t strips = (rows_ + strip_rows_ - 1) / strip_rows_;
    std::size_t visited = 0;
    for (std::size_t strip = 0; strip < strips; ++strip) {
      const std::size_t y0 = strip * strip_rows_;
      for (std::size_t cx = 0; cx < columns_; ++cx) {
        // The marked cells of the column, bottom to top.
        for (std::size_t w = 0; w < words_per_column_; ++w) {
          const std::size_t word = (strip * columns_ + cx) * words_per_column_ + w;
          // From the word itself each time: a replacement may mark a cell above.
          for (std::uint64_t above = ~std::uint64_t(0); (dirty_bits_[word] & above) != 0;) {
            const int bit = std::countr_zero(dirty_bits_[word] & above);
            above = bit == 63 ? 0 : ~std::uint64_t(0) << (bit + 1);
            const std::size_t cy = y0 + w * 64 + static_cast<std::size_t>(bit);
            const Slot su = grid_[cy * columns_ + cx];
            const std::uint32_t u = su.index;
            if (u == kNoIndex || !su.dirty) continue;
            if (options_.progress && (++visited & 4095) == 0) {
              report(double(cy * columns_ + cx) / double(grid_.size()), stats);
            }
            const std::uint32_t ucell = static_cast<std::uint32_t>(cy * columns_ + cx);
            const std::size_t uslot = pc_slot(cx, cy);
            PrivateCorners& eu = cache_.entry(uslot);
            const bool listed = cache_.lists(uslot, ucell);
            sweep_partners(su, cx, cy, listed ? cache_.listed(uslot) : nullptr, eu.listed);
            if (partner_count_ == 0) continue;
            if (!cache_.holds(uslot, ucell)) {
              eu.cell = ucell;
              compute_private(su.x, su.y, nb_u_, eu);
            }
            if (!listed) remember_neighbours(uslot, nb_u_, eu);  // just gathered
            pu_ = eu;
            // Only a replacement changes the grid, and it removes u: the partners stay valid.
            for (std::size_t i = 0; i < partner_count_; ++i) {
              const std::uint32_t vcell = nb_u_.cell[partner_list_[i]];
              const Slot v = grid_[vcell];
              if (options_.early_rejections && private_rejects(su, eu, uslot, v, vcell)) {
                ++stats.pairs_tried;
                continue;
              }
              // u's neighbours and v's (when its cache entry remembers them) hold N.
              const auto [vcx, vcy] = column_row(vcell);
              const std::size_t vslot = pc_slot(vcx, vcy);
              const PrivateCorners& ev = cache_.entry(vslot);
              const bool v_listed = cache_.lists(vslot, vcell);
              const Outcome outcome = v_listed ? try_pair(su, v, nb_u_.cell.data(), nb_u_.count,
                                                          cache_.listed(vslot), ev.listed)
                                               : try_pair(su, v);
              count(outcome, stats);
              if (outcome == Outcome::replaced) {
                const Sample& o = samples_.back();
                update_private({su.x, su.y}, {v.x, v.y}, {o.x, o.y});
              }
              if (outcome != Outcome::kept) break;
            }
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

  // The pair is judged by judge_ (sift_judge.hpp); what is the grid's own is how N is found
  // (try_pair) and find_corners_all, the vector form of PairJudge::find_corners.

  // find_corners' corners, the same set of them, without its early rejections (few pairs get
  // here that the corners reject: the private corners rejected them). The same crossings are
  // computed, each from the same two circles in the same order (so to the same bits), and
  // kept when in the void; which ones are kept, and whether two of them are too far apart,
  // does not depend on the order they are tried in, and neither do the convex hull, the box or
  // the judge that use them.
  bool find_corners_all() {
    NearDisks<Disk>& near = judge_.near();
    GridNeighbourhood& nb = judge_.neighbourhood();
    CornerSet& corners_found = judge_.corners();
    const Vec p0{judge_.p().x, judge_.p().y};  // q is at -p0
    const std::size_t n = near.size();
    nb.soa = n + 2 <= 64;
    if (!nb.soa) return judge_.find_corners();  // the coverage masks below have 64 bits
    // find_corners' angular order, and its first pairs, picked before its sort.
    const auto [first, last, below_pi, above_pi] = judge_.axis_ends();
    // The circles: N's (0 to n - 1), p's (n) and q's (n + 1), and a far point after them.
    double* X = nb.fx.data();
    double* Y = nb.fy.data();
    for (std::size_t i = 0; i < n; ++i) {
      X[i] = near[i].x;
      Y[i] = near[i].y;
    }
    X[n] = p0.x;
    Y[n] = p0.y;
    X[n + 1] = -p0.x;
    Y[n + 1] = -p0.y;
    X[n + 2] = Y[n + 2] = 1e100;
    X[n + 3] = Y[n + 3] = 1e100;
    // The ordered pairs of circles find_corners crosses: every two of N in sorted order (the
    // key: angle, then cell), the wrapping pair (last, first) the other way round (and for
    // two disks both ways), the two pairs it starts with, then p with q and each of p and q
    // with each disk of N.
    // The key as one integer, compared without a branch (the angles are >= 0, and + 0 makes a
    // -0 a 0, so their bits are in the same order).
    std::uint64_t* key = key_.data();
    for (std::size_t i = 0; i < n; ++i) {
      key[i] =
          std::uint64_t(std::bit_cast<std::uint32_t>(near[i].angle + 0.0f)) << 32 | near[i].index;
    }
    std::size_t s0 = 0, s1 = 0;  // the first and last in sorted order
    for (std::size_t i = 1; i < n; ++i) {
      s0 = key[i] < key[s0] ? i : s0;
      s1 = key[i] > key[s1] ? i : s1;
    }
    std::uint8_t* A = pa_.data();
    std::uint8_t* B = pb_.data();
    std::size_t m = 0;
    auto push = [&](std::size_t a, std::size_t b) {
      A[m] = static_cast<std::uint8_t>(a);
      B[m] = static_cast<std::uint8_t>(b);
      ++m;
    };
    if (n >= 2) push(last, first);
    if (below_pi != n && above_pi != n && n >= 3) push(below_pi, above_pi);
    const std::size_t wrap = n >= 3 ? (std::min(s0, s1) << 8 | std::max(s0, s1)) : ~std::size_t(0);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const bool order = (key[i] < key[j]) != ((i << 8 | j) == wrap);
        // (A select without a branch: the order is random.)
        const std::size_t lead = j ^ ((i ^ j) & (std::size_t(0) - order));
        push(lead, i ^ j ^ lead);
      }
    }
    push(n, n + 1);
    for (std::size_t i = 0; i < n; ++i) {
      push(n, i);
      push(n + 1, i);
    }
    // The pairs that cross (branch-free: the outcomes are random) ...
    const double four_r2 = 4 * r2_;
    std::size_t crossing = 0;
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t a = A[k], b = B[k];
      const double ex = X[b] - X[a], ey = Y[b] - Y[a], d2 = ex * ex + ey * ey;
      A[crossing] = static_cast<std::uint8_t>(a);
      B[crossing] = static_cast<std::uint8_t>(b);
      crossing += (d2 < four_r2) & (d2 != 0);
    }
    // ... their crossings, as add_crossings computes them, two pairs at a time ...
    double* cx = cand_x_.data();
    double* cy = cand_y_.data();
    std::uint64_t* skip = cand_skip_.data();
    std::size_t cands = 0;
    auto emit = [&](double x, double y, std::size_t a, std::size_t b) {
      cx[cands] = x;
      cy[cands] = y;
      skip[cands] = (std::uint64_t(1) << a) | (std::uint64_t(1) << b);
      ++cands;
    };
    std::size_t k = 0;
#if defined(__SSE2__)
    for (; k + 1 < crossing; k += 2) {
      const std::size_t a0 = A[k], b0 = B[k], a1 = A[k + 1], b1 = B[k + 1];
      const Crossings c = crossings_of(X, Y, a0, b0, a1, b1, r2_);
      const double *x0 = c.x0, *y0 = c.y0, *x1 = c.x1, *y1 = c.y1;
      emit(x0[0], y0[0], a0, b0);
      emit(x1[0], y1[0], a0, b0);
      emit(x0[1], y0[1], a1, b1);
      emit(x1[1], y1[1], a1, b1);
    }
#endif
    for (; k < crossing; ++k) {
      const std::size_t a = A[k], b = B[k];
      Crossings c;
      crossing_scalar(X, Y, a, b, r2_, c, 0);
      emit(c.x0[0], c.y0[0], a, b);
      emit(c.x1[0], c.y1[0], a, b);
    }
    // ... in the domain and D_p ∪ D_q (in_void's first tests) ...
    const double tolerance = judge_.tolerance();
    const double bx0 = judge_.dom_x0() - tolerance, bx1 = judge_.dom_x1() + tolerance;
    const double by0 = judge_.dom_y0() - tolerance, by1 = judge_.dom_y1() + tolerance;
    const double outer = r2_ * (1 + kInsideTolerance);
    const double pxc = p0.x, pyc = p0.y;
    std::size_t kept = 0;
    for (std::size_t c = 0; c < cands; ++c) {
      const double x = cx[c], y = cy[c];
      const double px = x - pxc, py = y - pyc, qx = x + pxc, qy = y + pyc;
      const bool in = !(x < bx0) & !(x > bx1) & !(y < by0) & !(y > by1) &
                      !((px * px + py * py > outer) & (qx * qx + qy * qy > outer));
      cx[kept] = x;
      cy[kept] = y;
      skip[kept] = skip[c];
      kept += in;
    }
    // ... and strictly inside no disk of N but theirs (two disks at a time, to the far point).
    const double inner = r2_ * (1 - kInsideTolerance);
    const std::uint64_t own = n == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << n) - 1;
    std::size_t corners = 0;  // those in the void, compacted in place
    for (std::size_t c = 0; c < kept; ++c) {
      std::uint64_t covered = 0;
#if defined(__SSE2__)
      const __m128d inner2 = _mm_set1_pd(inner);
      const __m128d vx = _mm_set1_pd(cx[c]), vy = _mm_set1_pd(cy[c]);
      for (std::size_t i = 0; i < n; i += 2) {
        const __m128d dx = _mm_sub_pd(vx, _mm_loadu_pd(X + i));
        const __m128d dy = _mm_sub_pd(vy, _mm_loadu_pd(Y + i));
        const __m128d d2 = _mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy));
        covered |= std::uint64_t(_mm_movemask_pd(_mm_cmplt_pd(d2, inner2))) << i;
      }
#else
      const Pair vx = {cx[c], cx[c]}, vy = {cy[c], cy[c]};
      for (std::size_t i = 0; i < n; i += 2) {
        Pair kx, ky;
        std::memcpy(&kx, X + i, sizeof kx);
        std::memcpy(&ky, Y + i, sizeof ky);
        const Pair dx = vx - kx, dy = vy - ky;
        const Mask under = dx * dx + dy * dy < inner;
        covered |= (std::uint64_t(under[0] & 1) | (std::uint64_t(under[1] & 1) << 1)) << i;
      }
#endif
      cx[corners] = cx[c];
      cy[corners] = cy[c];
      corners += (covered & own & ~skip[c]) == 0;
    }
    // Whether two of them, or one and p's or q's centre, are too far apart (add_corner's
    // test, for every pair at once: p and q follow the corners, and p again as padding).
    cx[corners] = cx[corners + 2] = p0.x;
    cy[corners] = cy[corners + 2] = p0.y;
    cx[corners + 1] = -p0.x;
    cy[corners + 1] = -p0.y;
    if (pairs_apart(cx, cy, corners, reach2_)) return false;
    for (std::size_t c = 0; c < corners; ++c) corners_found.push(cx[c], cy[c]);
    // The centres are in the void (try_pair checked the conflicts): corners too, which the
    // border's are tested against.
    corners_found.push(p0.x, p0.y);
    corners_found.push(-p0.x, -p0.y);
    return !judge_.reaches_border() || judge_.add_border_corners();
  }

  // `list_p`, `list_q`: when given, the cells of p's and of q's neighbours within
  // sqrt(pc_reach2_), each in cell order (see remember_neighbours).
  Outcome try_pair(const Slot sp, const Slot sq, const std::uint32_t* list_p = nullptr,
                   std::size_t count_p = 0, const std::uint32_t* list_q = nullptr,
                   std::size_t count_q = 0) {
    const std::uint32_t p = sp.index, q = sq.index;
    const std::size_t cell_p = cell_of(sp.x, sp.y), cell_q = cell_of(sq.x, sq.y);
    const Vec origin{0.5 * (sp.x + sq.x), 0.5 * (sp.y + sq.y)};
    const Vec p0{sp.x - origin.x, sp.y - origin.y};  // q is at -p0
    judge_.start_symmetric(domain_, origin, p0, r_, kInsideTolerance * r_);
    // N, and a conflict check of p and q on the way (the void argument needs their centres
    // uncovered).
    // Branch-free: about a third of the cells are occupied, at random.
    bool conflict = false;
    {
      NearDisks<Disk>& near = judge_.near();
      near.clear();
      const auto visit = [&](std::size_t cell) {
        const Slot& s = grid_[cell];
        const double x = s.x - origin.x, y = s.y - origin.y;
        const double px = x - p0.x, py = y - p0.y, qx = x + p0.x, qy = y + p0.y;
        const double dp = px * px + py * py, dq = qx * qx + qy * qy;
        const bool take = ((dp < gather2_) | (dq < gather2_)) & (cell != cell_p) & (cell != cell_q);
        near.offer({x, y, static_cast<std::uint32_t>(cell), 0}, take);
        conflict |= take & ((dp < r2_) | (dq < r2_));
      };
      // From p's and q's neighbours: every disk of N is one (pc_reach2_ exceeds gather2_ by
      // more than any rounding), in a bit set of the cells around them, read in cell order:
      // the scan's disks, in the scan's order, from the same slots, so to the same bits.
      bool listed = list_p != nullptr;
      if (listed) {
        const double box_reach = 2 * r_ * (1 + kNeighbourBox);
        const std::size_t bx0 = column_of(std::min(sp.x, sq.x) - box_reach);
        const std::size_t by0 = row_of(std::min(sp.y, sq.y) - box_reach);
        std::uint64_t bits[4] = {0, 0, 0, 0};  // 16 columns by 16 rows (N needs 11 by 11)
        bool fits = true;
        for (const auto& [list, count] : {std::pair{list_p, count_p}, std::pair{list_q, count_q}}) {
          for (std::size_t i = 0; i < count; ++i) {
            const auto [cx, cy] = column_row(list[i]);
            const std::size_t dx = cx - bx0, dy = cy - by0;
            fits &= (dx < 16) & (dy < 16);
            const std::size_t bit = (dy & 15) * 16 + (dx & 15);
            bits[bit >> 6] |= std::uint64_t(1) << (bit & 63);
          }
        }
        listed = fits;
        if (fits) {
          for (std::size_t w = 0; w < 4; ++w) {
            for (std::uint64_t word = bits[w]; word != 0; word &= word - 1) {
              const std::size_t bit = w * 64 + static_cast<std::size_t>(std::countr_zero(word));
              visit((by0 + (bit >> 4)) * columns_ + bx0 + (bit & 15));
            }
          }
        }
      }
      if (!listed) {  // otherwise, a scan of the cells the two disks of radius 2 r reach
        const double reach = 2 * r_ * (1 + kPairScan), reach2 = reach * reach,
                     slack = kPairScan * r_;
        const std::size_t cy0 = row_of(std::min(sp.y, sq.y) - reach);
        const std::size_t cy1 = row_of(std::max(sp.y, sq.y) + reach);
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
          for (std::size_t cx = cx0; cx <= cx1; ++cx) visit(cy * columns_ + cx);
        }
      }
      // Sized for every cell a scan can meet: N always fits.
      DCHECK(!near.overflow());
    }
    if (conflict) return Outcome::kept;
    if (!find_corners_all()) return Outcome::kept;
    GridNeighbourhood& nb = judge_.neighbourhood();
    if (nb.vectorized()) {
      // judge and square_survives' vector loops test all corners.
      nb.corners_soa(judge_.corners(), p0);
    } else {
      judge_.corner_hull();
    }
    Vec o{};
    if (!judge_.resample(rng_, options_.placement, o)) return Outcome::kept;
    // The new point's cell is empty once p and q are gone (o is more than r from the others).
    const std::size_t cell = cell_of(o.x, o.y);
    DCHECK(domain_.contains(o.x, o.y));
    DCHECK_LT(cell, grid_.size());
    const std::uint32_t there = grid_[cell].index;
    if (there != kNoIndex && there != p && there != q) return Outcome::kept;
    grid_[cell_p] = Slot{};
    grid_[cell_q] = Slot{};
    alive_[p] = alive_[q] = 0;
    for (const Disk& k : judge_.near()) {
      Slot& s = grid_[k.index];
      if (!s.next_dirty) mark(next_bits_, k.index);
      s.next_dirty = 1;
    }
    const std::uint32_t index = static_cast<std::uint32_t>(samples_.size());
    samples_.push_back({o.x, o.y, r_});
    grid_[cell] = {o.x, o.y, index, 1, 1};
    mark(dirty_bits_, cell);
    mark(next_bits_, cell);
    alive_.push_back(1);
    return Outcome::replaced;
  }

  const SiftOptions& options_;
  Domain domain_;
  Rng rng_;
  double r_, r2_, reach2_ = 0, gather2_ = 0;
  double cell_ = 0;
  std::size_t strip_rows_ = 1;
  // The grid is scanned a few rows at a time, 40 kB apart at a million points: in huge pages,
  // a scan misses the TLB far less, and filling them faults once per 2 MiB.
  SampleStore samples_;
  detail::HugeVector<Slot> grid_;
  std::vector<std::uint8_t> alive_;
  std::vector<std::uint64_t> dirty_bits_, next_bits_;  // see mark()
  std::vector<std::uint32_t> row_word_;                // a row's first word in the bit sets
  std::vector<std::uint8_t> row_bit_;                  // ... and its bit
  std::size_t words_per_column_ = 1;
  double inv_columns_ = 1;
  std::vector<Slot> partner_storage_;
  std::span<const Slot> partners_;           // partners(), for the sorted orders
  std::vector<std::uint8_t> nb_take_;        // sweep_partners' scratch
  std::vector<std::uint32_t> partner_list_;  // the sweep's partners, indices into nb_u_
  std::size_t partner_count_ = 0;
  double inv_r_ = 0, pc_reach2_ = 0;
  Neighbours nb_u_, nb_v_;  // u's (sweep_partners) and a partner's (gather_neighbours)
  std::vector<std::uint16_t> pair_i_, pair_j_;  // compute_private's scratch
  std::vector<double> cand_x_, cand_y_;
  std::vector<float> priv_x_, priv_y_;
  std::vector<float> near_fx_, near_fy_;  // compute_private's neighbours, in floats
  PrivateCornerCache cache_;
  std::vector<std::uint16_t> update_hits_;  // update_private's scratch
  PrivateCorners pu_;
  std::vector<PairKey> pairs_;
  PassProgress progress_{options_.progress};

  // Scratch of one pair.
  PairJudge<GridNeighbourhood> judge_;
  std::vector<std::uint8_t> pa_, pb_;           // find_corners_all: the pairs of circles
  std::vector<std::uint64_t> cand_skip_, key_;  // ... and each crossing's two circles
};

}  // namespace

bool sift_on_grid(std::span<const Sample> samples, double r, Domain domain,
                  const SiftOptions& options, std::vector<Sample>& out, SiftStats& stats) {
  GridSifter grid(samples, r, domain, options);
  if (!grid.build()) return false;
  out = grid.run(stats);
  stats.method = SiftMethod::grid;
  grid.accelerator_counts(stats);
  return true;
}

}  // namespace stipple::sift_detail
