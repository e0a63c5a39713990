// Sifting samples of any radii on per-block sample lists, without a triangulation (sift.cpp
// picks this path when the radii span at most a factor of 64).

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "huge_page_allocator.hpp"
#include "sift_common.hpp"
#include "sift_corners.hpp"
#include "sift_geometry.hpp"
#include "sift_judge.hpp"
#include "sift_passes.hpp"
#include "sift_search.hpp"

namespace stipple::sift_detail {
namespace {

struct BlockEntry {
  double x, y, r;
  std::uint32_t index;
};

// What the sweep's strips share (see VarSifter::sweep_passes): the samples with their flags,
// the block lists and the radius bounds.
struct BlockState {
  // In huge pages, reserved once for every pass (a fault per 4 KiB page costs microseconds in
  // a virtual machine, and a reallocation copies and faults again).
  detail::HugeVector<Sample> samples;
  std::vector<std::uint8_t> alive;
  std::vector<std::uint8_t> now, next;  // dirty in this pass, in the next one
  std::vector<std::uint8_t> checked;    // input samples checked for redundancy (sweep)
  std::vector<std::uint32_t> deferred;  // 0, or 1 + the order of a deferred visit (this pass)
  std::vector<double> static_super;     // superblock bounds for the whole pass (strips)
  std::vector<std::vector<BlockEntry>> blocks;
  std::vector<double> block_r, super_r, field_max, field_min;
};

// Superblock bounds are read across strips (another strip may be raising one): relaxed
// atomic accesses, whose values only ever prune (see scan_inside).
double load_relaxed(const double& x) {
  return std::atomic_ref<double>(const_cast<double&>(x)).load(std::memory_order_relaxed);
}
void store_relaxed(double& x, double v) {
  std::atomic_ref<double>(x).store(v, std::memory_order_relaxed);
}

// --- variable radii: blocks of sample lists instead of the triangulation ---------------------
//
// The same exact judgement as the grid path (sift_judge.hpp), for disks of any radii, with
// N = {k : D_k meets D_p or D_q} and r(o) = field.radius(o). Neither conflict-freeness nor
// uncovered centres are assumed; a pair whose void has no corner at all is kept.
// Samples live in per-block lists (block side at least 2 r_min), each block with the largest
// radius in it, so that a scan visits only the blocks whose disks can reach the query.
// Redundant samples, whose own disk misses their power cell (their disk is covered by the
// others': this includes CGAL's hidden vertices), are dropped before they are in any pair (at
// the start, or in the sweep when first visited or partnered) and whenever a new disk covers
// a centre.

// The blocks' neighbourhood for the shared judge (sift_judge.hpp): a radius per disk, the
// field's radius at o, and its bounds over a square, from the blocks' bounds first.
struct BlockNeighbourhood {
  struct Disk {  // relative to the pair's midpoint
    double x, y, r, r2;
    std::uint32_t index;
    float angle;
  };
  static constexpr bool kEndsFirstFound = false;
  static constexpr bool kPowerCells = false;
  static constexpr bool kVectorLoops = false;

  const SizingField* field = nullptr;
  const std::vector<double>* field_max = nullptr;  // per block
  const std::vector<double>* field_min = nullptr;
  CellIndex blocks;
  Domain domain;

  double r(const Disk& k) const { return k.r; }
  double r2(const Disk& k) const { return k.r2; }
  double radius_at(double x, double y) const { return field->radius(x, y); }
  bool crossings(double ax, double ay, double ra, double ra2, double bx, double by, double rb,
                 double rb2, Vec (&x)[2]) const {
    return circle_crossings({ax, ay}, ra, ra2, {bx, by}, rb, rb2, x);
  }
  bool square_reaches(double x0, double y0, double x1, double y1, double far2) const {
    // Cheaper bounds from the blocks first, often enough.
    const double loose = field_bound(x0, y0, x1, y1);
    if (far2 >= loose * loose) return false;
    const double low = field_low(x0, y0, x1, y1);
    if (far2 < low * low) return true;
    const Box clamped{std::max(x0, 0.0), std::max(y0, 0.0), std::min(x1, domain.width),
                      std::min(y1, domain.height)};
    const double rmax = field->radius_range(clamped).max;
    return far2 < rmax * rmax;
  }

  // An upper bound of the field's radius over the box (global coordinates).
  [[gnu::always_inline]] double field_bound(double x0, double y0, double x1, double y1) const {
    const std::size_t cx0 = blocks.column_of(x0), cx1 = blocks.column_of(x1);
    const std::size_t cy0 = blocks.row_of(y0), cy1 = blocks.row_of(y1);
    double r = 0;
    for (std::size_t cy = cy0; cy <= cy1; ++cy) {
      for (std::size_t cx = cx0; cx <= cx1; ++cx) {
        r = std::max(r, (*field_max)[cy * blocks.columns_ + cx]);
      }
    }
    return r;
  }
  // A lower bound of the field's radius over the box ∩ domain (global coordinates).
  double field_low(double x0, double y0, double x1, double y1) const {
    const std::size_t cx0 = blocks.column_of(x0), cx1 = blocks.column_of(x1);
    const std::size_t cy0 = blocks.row_of(y0), cy1 = blocks.row_of(y1);
    double r = std::numeric_limits<double>::infinity();
    for (std::size_t cy = cy0; cy <= cy1; ++cy) {
      for (std::size_t cx = cx0; cx <= cx1; ++cx) {
        r = std::min(r, (*field_min)[cy * blocks.columns_ + cx]);
      }
    }
    return r;
  }
};

class VarSifter : CellIndex {  // CellIndex: the blocks
 public:
  VarSifter(std::span<const Sample> input, const SizingField& field, const SiftOptions& options)
      : field_(field), options_(options), domain_(field.domain()), pair_seed_(options.seed) {
    // A replacement turns two samples into one: the samples made so far and the live ones
    // number at most n, and the strips of a phase reserve ranges of indices of at most their
    // guard rows' live samples + 1 each (sweep_phase): no reallocation, ever.
    samples_.reserve(2 * input.size() + kMaxStrips + 1);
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
      const double cells = std::ceil(domain_.width / block_ + kCellCountRound) *
                           std::ceil(domain_.height / block_ + kCellCountRound);
      if (cells <= 4 * n + 4096) break;
      block_ *= 2;
      if (block_ > 16 * rmin) return false;
    }
    inv_side_ = 1 / block_;
    columns_ = static_cast<std::size_t>(domain_.width * inv_side_) + 1;
    rows_ = static_cast<std::size_t>(domain_.height * inv_side_) + 1;
    hi_ = sweep_hi_ = rows_;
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
    // Rows side by side (each writes its own entries; the field is read only).
    tbb::parallel_for(std::size_t(0), rows_, [&](std::size_t cy) {
      for (std::size_t cx = 0; cx < columns_; ++cx) {
        const Box box{double(cx) * block_, double(cy) * block_,
                      std::min(domain_.width, double(cx + 1) * block_),
                      std::min(domain_.height, double(cy + 1) * block_)};
        const RadiusRange range = field_.radius_range(box);
        field_max_[cy * columns_ + cx] = range.max;
        field_min_[cy * columns_ + cx] = range.min;
      }
    });
    alive_.reserve(samples_.capacity());
    alive_.assign(samples_.size(), 1);
    // The block lists row by row, side by side: each block gets its samples in index order, as
    // insert() one after the other would give, and the superblock bounds follow. The lists are
    // allocated first, on this thread: with the command's one heap arena (app/memory_policy),
    // threads allocating at once wait for each other, each allocation in new memory faulting
    // in a page while holding the arena's lock (a tenth of camera.png's sift when side by side).
    std::vector<std::uint32_t> row_start(rows_ + 1, 0), order(samples_.size());
    {
      std::vector<std::uint32_t> count(blocks_.size(), 0);
      for (const Sample& s : samples_) {
        ++row_start[row_of(s.y) + 1];
        ++count[cell_of(s.x, s.y)];
      }
      for (std::size_t b = 0; b < blocks_.size(); ++b) {
        if (count[b]) blocks_[b].reserve(count[b]);
      }
    }
    for (std::size_t cy = 0; cy < rows_; ++cy) row_start[cy + 1] += row_start[cy];
    {
      std::vector<std::uint32_t> at(row_start.begin(), row_start.end() - 1);
      for (std::uint32_t i = 0; i < samples_.size(); ++i) order[at[row_of(samples_[i].y)]++] = i;
    }
    tbb::parallel_for(std::size_t(0), rows_, [&](std::size_t cy) {
      for (std::uint32_t k = row_start[cy]; k < row_start[cy + 1]; ++k) {
        const std::uint32_t i = order[k];
        const Sample& s = samples_[i];
        const std::size_t b = cy * columns_ + column_of(s.x);
        blocks_[b].push_back({s.x, s.y, s.r, i});
        block_r_[b] = std::max(block_r_[b], s.r);
      }
    });
    for (std::size_t cy = 0; cy < rows_; ++cy) {
      for (std::size_t cx = 0; cx < columns_; ++cx) {
        double& sr = super_r_[(cy / kSuper) * scolumns_ + cx / kSuper];
        sr = std::max(sr, block_r_[cy * columns_ + cx]);
      }
    }
    judge_.neighbourhood() = {&field_, &field_max_, &field_min_, *this, domain_};
    return true;
  }

  std::vector<Sample> run(SiftStats& stats) {
    stats = {};
    stats.points_in = samples_.size();
    if (options_.order == PairOrder::sweep) {
      // The sweep checks each input sample for redundancy before its first pair (visit).
      state_->checked.assign(samples_.size(), 0);
      sweep_passes(stats);
    } else {
      // Redundant input samples: only a sample whose centre another disk covers can be one.
      // Which samples are covered and redundant before any drop is found side by side; a
      // drop only uncovers centres and enlarges power cells, so the samples in index order
      // that are still covered and redundant are dropped exactly as a loop over all of them
      // would.
      std::vector<std::uint8_t> maybe(samples_.size(), 0);
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, samples_.size(), 1024),
                        [&](const tbb::blocked_range<std::size_t>& range) {
                          CellScratch scratch;
                          for (std::size_t i = range.begin(); i != range.end(); ++i) {
                            const auto u = static_cast<std::uint32_t>(i);
                            maybe[i] = centre_covered(u) && redundant(u, scratch);
                          }
                        });
      for (std::uint32_t i = 0; i < samples_.size(); ++i) {
        if (maybe[i] && alive_[i] && centre_covered(i) && redundant(i, cell_)) drop(i);
      }
      sorted_passes(stats);
    }
    stats.hidden_dropped = dropped_;
    if (options_.validate_triangulation) stats.triangulation_valid = blocks_valid();
    return survivors(samples_, samples_.size(), alive_, options_, stats,
                     static_cast<std::size_t>(std::count(alive_.begin(), alive_.end(), 1)));
  }

 private:
  // Sweep order: the blocks in strips of kSweepStrip r_max rows, bottom to top, each swept
  // column by column; every dirty sample u met is tried with its partners that are clean or
  // come later (a pair of two dirty samples in one block: from the smaller index). The pair's
  // neighbours are filtered from one scan per u, shared by all of u's partners (only a
  // replacement changes the blocks, and it removes u).
  //
  // Strips. An input of more than a few thousand samples is cut at seams (rows of blocks,
  // chosen from the input alone, never from the number of threads) into horizontal strips,
  // each swept as above by a copy of this sifter, with random numbers of its own and new
  // samples numbered in a range of its own. A pass sweeps the even strips side by side, then
  // the odd ones. A strip's copy visits the samples of its own rows but may read and change
  // the blocks up to the middle of each neighbouring strip (its guard rows [lo_, hi_)): the
  // strips of one phase are at least a strip apart, so their guard rows never overlap and
  // the neighbours they reach into are idle meanwhile. A sample whose scans (its partners',
  // its candidates', the redundancy checks of the candidates) would read a block beyond the
  // guard rows, or could depend on the radius bound of a superblock beyond them, is deferred
  // instead (scan_inside: only large disks near a guard edge), and the deferred samples are
  // visited one after the other at the end of the pass. So the copies never race, and every
  // pass gives the same output whatever the threads and however they are scheduled. Pairs of
  // a pass are tried once: in the order even strips (each in its sweep order), odd strips,
  // then the deferred samples in the order they were deferred.
  std::size_t sweep_position(double x, double y) const {
    const std::size_t cx = column_of(x), cy = row_of(y) - sweep_lo_, strip = cy / strip_rows_;
    return (strip * columns_ + cx) * strip_rows_ + (cy - strip * strip_rows_);
  }

  // Whether the dirty sample v (not deferred) at (x, y) was visited before the sample at sweep
  // `position` of this copy's rows: a sample of a neighbouring strip was when this is the
  // second phase (the strips of one phase never reach each other's rows).
  bool visited_before(double x, double y, std::uint32_t v, std::size_t position,
                      std::uint32_t u) const {
    const std::size_t cy = row_of(y);
    if (cy < sweep_lo_ || cy >= sweep_hi_) return second_phase_;
    const std::size_t pv = sweep_position(x, y);
    return pv < position || (pv == position && v < u);
  }

  void sweep_passes(SiftStats& stats) {
    strip_rows_ = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::ceil(kSweepStrip * field_.global_range().max / block_)));
    BlockState& st = *state_;
    st.now.assign(samples_.size(), 1);
    st.deferred.assign(samples_.size(), 0);
    while (true) {
      st.next.assign(samples_.size(), 0);
      const std::size_t tried = stats.pairs_tried;
      ++stats.passes;
      const std::vector<std::size_t> seams = choose_seams();
      stats.regions = std::max(stats.regions, seams.size() + 1);
      if (seams.empty()) {
        sweep_rows(stats);
      } else {
        sweep_strips(seams, stats);
      }
      if (stats.pairs_tried == tried) {
        --stats.passes;
        break;
      }
      st.now.swap(st.next);
      st.now.resize(samples_.size(), 0);
      st.deferred.assign(samples_.size(), 0);
    }
  }

  // The seams (rows of blocks, multiples of kSuper, increasing) that cut the sweep into
  // strips of about equal numbers of samples, each moved within a few superblock rows to
  // where the radii are smallest (fewer deferred samples) as far as every strip keeps its
  // least height; none when fewer than three strips would do (two would sweep one after the
  // other).
  std::vector<std::size_t> choose_seams() const {
    std::vector<std::size_t> per_row(rows_, 0);
    std::vector<double> row_r(rows_, 0);
    std::size_t total = 0;
    for (std::size_t cy = 0; cy < rows_; ++cy) {
      for (std::size_t cx = 0; cx < columns_; ++cx) {
        const std::size_t b = cy * columns_ + cx;
        per_row[cy] += blocks_[b].size();
        row_r[cy] = std::max({row_r[cy], field_max_[b], block_r_[b]});
      }
      total += per_row[cy];
    }
    // A strip is at least kMinStripRadii largest radii tall (so that its guard rows reach
    // half of that into its neighbours) and two superblocks (so that its middle is a
    // superblock row), and holds kMinStripSamples samples.
    const std::size_t min_rows =
        std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil(kMinStripRadii * rmax_ /
                                                                    (double(kSuper) * block_)))) *
        kSuper;
    std::size_t k = std::min({kMaxStrips, total / kMinStripSamples, rows_ / min_rows});
    if (k < 3) return {};
    // As many strips in each phase, an even number.
    if (k > 4) k = k / 4 * 4;
    std::vector<std::size_t> below(rows_ + 1, 0);  // samples in the rows below each row
    for (std::size_t cy = 0; cy < rows_; ++cy) below[cy + 1] = below[cy] + per_row[cy];
    const std::size_t span = std::max<std::size_t>(
        kSuper, (rows_ / (8 * k)) / kSuper * kSuper);  // how far a seam may move
    const std::size_t look = 2 * kSuper;               // rows each side whose radii count
    std::vector<std::size_t> seams;
    for (std::size_t j = 1; j < k; ++j) {
      const std::size_t target = total * j / k;
      std::size_t at =
          std::size_t(std::lower_bound(below.begin(), below.end(), target) - below.begin());
      at = std::min(rows_, (at + kSuper / 2) / kSuper * kSuper);
      std::size_t best = at;
      double best_r = std::numeric_limits<double>::infinity();
      const std::size_t from = at > span ? at - span : 0;
      for (std::size_t c = from; c <= std::min(rows_, at + span); c += kSuper) {
        double r = 0;
        for (std::size_t cy = c > look ? c - look : 0; cy < std::min(rows_, c + look); ++cy) {
          r = std::max(r, row_r[cy]);
        }
        const std::size_t off = c > at ? c - at : at - c,
                          best_off = best > at ? best - at : at - best;
        if (r < best_r || (r == best_r && off < best_off)) best_r = r, best = c;
      }
      // Room for this strip and for the ones above (k <= rows_ / min_rows: there is).
      best = best / kSuper * kSuper;  // rows_ need not be a multiple
      const std::size_t previous = seams.empty() ? 0 : seams.back();
      const std::size_t highest = (rows_ - (k - j) * min_rows) / kSuper * kSuper;
      seams.push_back(std::clamp(best, previous + min_rows, highest));
    }
    return seams;
  }

  struct Strip {
    std::size_t index, lo, hi, guard_lo, guard_hi;  // rows of blocks (guard: may touch)
  };

  // Pass `stats.passes` over the strips between `seams`: the even ones side by side, the odd
  // ones side by side, then their deferred samples.
  void sweep_strips(const std::vector<std::size_t>& seams, SiftStats& stats) {
    BlockState& st = *state_;
    const std::size_t k = seams.size() + 1;
    std::vector<std::size_t> lo(k, 0), hi(k, rows_), mid(k);
    for (std::size_t j = 0; j + 1 < k; ++j) hi[j] = lo[j + 1] = seams[j];
    for (std::size_t j = 0; j < k; ++j) mid[j] = lo[j] + (hi[j] - lo[j]) / (2 * kSuper) * kSuper;
    // Each superblock's bound for the whole pass: its samples' radii and the field's.
    st.static_super.assign(super_r_.size(), 0);
    for (std::size_t cy = 0; cy < rows_; ++cy) {
      for (std::size_t cx = 0; cx < columns_; ++cx) {
        double& s = st.static_super[(cy / kSuper) * scolumns_ + cx / kSuper];
        s = std::max(s, field_max_[cy * columns_ + cx]);
      }
    }
    for (std::size_t i = 0; i < super_r_.size(); ++i) {
      st.static_super[i] = std::max(st.static_super[i], super_r_[i]);
    }
    std::vector<std::uint32_t> deferred;  // in the order they are visited
    for (std::size_t phase = 0; phase < 2; ++phase) {
      std::vector<Strip> strips;
      for (std::size_t j = phase; j < k; j += 2) {
        strips.push_back(
            {j, lo[j], hi[j], j == 0 ? 0 : mid[j - 1], j + 1 == k ? rows_ : mid[j + 1]});
      }
      sweep_phase(strips, phase == 1, stats, deferred);
    }
    // The deferred samples, with every block in reach.
    for (const std::uint32_t u : deferred) {
      if (alive_[u] && st.now[u]) visit(u, 0, stats);
    }
  }

  // One phase of sweep_strips: `strips` side by side (their guard rows do not overlap), then
  // their new samples moved next to each other in strip order, their deferred samples ranked
  // after those of `deferred` and appended to it.
  void sweep_phase(const std::vector<Strip>& strips, bool second, SiftStats& stats,
                   std::vector<std::uint32_t>& deferred) {
    BlockState& st = *state_;
    const std::size_t k = strips.size();
    // New samples: a range of indices a strip. A replacement removes two samples of the guard
    // rows and adds one there, so a strip makes fewer than its guard rows have samples.
    std::vector<std::uint32_t> base(k), cap(k, 1);
    for (std::size_t j = 0; j < k; ++j) {
      for (std::size_t b = strips[j].guard_lo * columns_; b < strips[j].guard_hi * columns_; ++b) {
        cap[j] += static_cast<std::uint32_t>(blocks_[b].size());
      }
    }
    std::size_t size = samples_.size();
    for (std::size_t j = 0; j < k; ++j) {
      base[j] = static_cast<std::uint32_t>(size);
      size += cap[j];
    }
    if (size >= kNoIndex) throw std::length_error("sift: too many samples");
    const std::size_t old_size = samples_.size();
    samples_.resize(size);
    alive_.resize(size, 0);
    st.now.resize(size, 1);
    st.next.resize(size, 0);
    st.deferred.resize(size, 0);
    std::vector<VarSifter> copies;
    copies.reserve(k);
    std::vector<SiftStats> strip_stats(k);
    const std::size_t gathers = judge_.near().gathers(), overflows = judge_.near().overflows();
    for (std::size_t j = 0; j < k; ++j) {
      VarSifter& r = copies.emplace_back(*this);
      r.lo_ = strips[j].guard_lo;
      r.hi_ = strips[j].guard_hi;
      r.sweep_lo_ = strips[j].lo;
      r.sweep_hi_ = strips[j].hi;
      r.second_phase_ = second;
      r.guarded_ = true;
      // The first strip of each phase reports, for half of the pass.
      r.report_ = j == 0;
      r.progress_from_ = second ? 0.5 : 0;
      r.progress_span_ = 0.5;
      r.slot_next_ = base[j];
      r.slot_end_ = base[j] + cap[j];
      r.pair_seed_ =
          Rng::derive(options_.seed, (std::uint64_t(stats.passes) << 8) + strips[j].index).next();
      r.dropped_ = 0;
      r.deferred_list_.clear();
      strip_stats[j].passes = stats.passes;
    }
    // The strips from a queue, the costliest first as the last pass measured them (the first
    // pass in strip order): a thread takes the next when it is done, so that a phase ends
    // about when its work would, shared evenly. Which thread sweeps a strip changes nothing.
    std::vector<double>& cost = strip_cost_[phase_of(second)];
    cost.resize(k, 0);
    std::vector<std::size_t> queue(k);
    std::iota(queue.begin(), queue.end(), std::size_t(0));
    std::stable_sort(queue.begin(), queue.end(),
                     [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
    std::atomic<std::size_t> next{0};
    const std::size_t workers =
        std::min<std::size_t>(k, std::size_t(tbb::this_task_arena::max_concurrency()));
    tbb::parallel_for(
        std::size_t(0), workers,
        [&](std::size_t) {
          for (std::size_t t; (t = next++) < k;) {
            const std::size_t j = queue[t];
            const auto start = std::chrono::steady_clock::now();
            copies[j].sweep_rows(strip_stats[j]);
            cost[j] =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          }
        },
        tbb::simple_partitioner());
    progress_.raise_to(copies[0].progress_);
    visited_ = copies[0].visited_;  // the reports go on every 4096 visits of the first strips
    // The strips' new samples, moved next to each other in strip order.
    std::uint32_t to = static_cast<std::uint32_t>(old_size);
    std::uint32_t order = static_cast<std::uint32_t>(deferred.size());
    for (std::size_t j = 0; j < k; ++j) {
      stats.pairs_tried += strip_stats[j].pairs_tried;
      stats.pairs_replaced += strip_stats[j].pairs_replaced;
      judge_.near().add_counts_since(copies[j].judge_.near(), gathers, overflows);
      dropped_ += copies[j].dropped_;
      const std::uint32_t used = copies[j].slot_next_ - base[j];
      for (std::uint32_t i = 0; i < used; ++i) move_sample(base[j] + i, to + i);
      for (std::uint32_t u : copies[j].deferred_list_) {
        if (u >= base[j] && u < base[j] + cap[j]) u = u - base[j] + to;
        st.deferred[u] = ++order;
        deferred.push_back(u);
      }
      to += used;
    }
    samples_.resize(to);
    alive_.resize(to);
    st.now.resize(to);
    st.next.resize(to);
    st.deferred.resize(to);
  }

  // Moves new sample `from` to index `to` (<= from) with its flags and its block entry.
  void move_sample(std::uint32_t from, std::uint32_t to) {
    if (from == to) return;
    BlockState& st = *state_;
    samples_[to] = samples_[from];
    alive_[to] = alive_[from];
    st.now[to] = st.now[from];
    st.next[to] = st.next[from];
    st.deferred[to] = st.deferred[from];
    alive_[from] = 0;
    if (!alive_[to]) return;
    for (Entry& e : blocks_[cell_of(samples_[to].x, samples_[to].y)]) {
      if (e.index == from) e.index = to;
    }
  }

  // One sweep of the rows [sweep_lo_, sweep_hi_) of blocks.
  void sweep_rows(SiftStats& stats) {
    const std::vector<std::uint8_t>& now = state_->now;
    const std::size_t strips = (sweep_hi_ - sweep_lo_ + strip_rows_ - 1) / strip_rows_;
    const double blocks = double((sweep_hi_ - sweep_lo_) * columns_);
    for (std::size_t strip = 0; strip < strips; ++strip) {
      const std::size_t y0 = sweep_lo_ + strip * strip_rows_,
                        y1 = std::min(sweep_hi_, y0 + strip_rows_);
      for (std::size_t cx = 0; cx < columns_; ++cx) {
        for (std::size_t cy = y0; cy < y1; ++cy) {
          const std::vector<Entry>& list = blocks_[cy * columns_ + cx];
          if (list.empty()) continue;
          visit_.clear();
          for (const Entry& e : list) visit_.push_back(e.index);
          const std::size_t position = (strip * columns_ + cx) * strip_rows_ + (cy - y0);
          for (const std::uint32_t u : visit_) {
            if (!alive_[u] || !now[u]) continue;
            if (report_ && progress_.enabled() && (++visited_ & 4095) == 0) {
              const double done = double((cy - sweep_lo_) * columns_ + cx) / blocks;
              progress_.report(progress_from_ + progress_span_ * done, stats.passes);
            }
            visit(u, position, stats);
          }
        }
      }
    }
  }

  // Redundant input samples (their disks covered by the others', CGAL's hidden vertices among
  // them) are dropped before they are in any pair: each when its first visit or the visit of
  // a sample it is a partner of checks it (only a sample whose centre another disk covers can
  // be redundant). A new sample needs no check: its centre is outside every disk of its N,
  // and a sample whose centre a new disk covers is checked then (try_pair).
  bool unchecked(std::uint32_t i) const {
    const std::vector<std::uint8_t>& checked = state_->checked;
    return i < checked.size() && !checked[i];
  }
  bool drop_if_redundant(std::uint32_t i, bool centre_covered) {
    state_->checked[i] = 1;
    if (!centre_covered || !redundant(i, cell_)) return false;
    drop(i);
    return true;
  }

  void defer(std::uint32_t u) {
    state_->deferred[u] = 1;
    deferred_list_.push_back(u);
  }

  // Whether y is within reach of a scan from a sample near an edge of this strip's guard rows
  // (then its scans are checked with scan_inside).
  bool near_seam(double y) const {
    const double reach = 6 * rmax_ * (1 + kSeamReach) + 2 * super_ + 2 * block_;
    return (lo_ > 0 && y - double(lo_) * block_ < reach) ||
           (hi_ < rows_ && double(hi_) * block_ - y < reach);
  }

  // Tries the dirty sample u (at sweep `position`) with its partners.
  void visit(std::uint32_t u, std::size_t position, SiftStats& stats) {
    BlockState& st = *state_;
    const Sample su = samples_[u];
    const bool check = guarded_ && near_seam(su.y);
    if (check && !scan_inside(su.x, su.y, su.r)) return defer(u);
    const std::uint32_t rank = st.deferred[u];
    partners_.clear();
    double reach = su.r;   // N holds the disks meeting D_u too
    bool covered = false;  // u's centre, by another disk
    scan(su.x, su.y, su.r, [&](const Entry& e) {
      const std::uint32_t v = e.index;
      if (v == u) return;
      const double dx = e.x - su.x, dy = e.y - su.y, rr = e.r + su.r;
      const double d2 = dx * dx + dy * dy;
      covered |= d2 < e.r * e.r;
      if (d2 >= rr * rr) return;
      if (st.now[v]) {  // visited before u in this pass: the pair was tried then
        if (rank != 0) {
          if (st.deferred[v] == 0 || st.deferred[v] < rank) return;
        } else if (st.deferred[v] == 0 && visited_before(e.x, e.y, v, position, u)) {
          return;
        }
      }
      partners_.push_back(v);
      reach = std::max(reach, std::sqrt(d2) + e.r);
    });
    if (unchecked(u) && drop_if_redundant(u, covered)) return;
    if (partners_.empty()) return;
    // Every disk meeting D_u or D_v lies within reach + its radius of u
    // (reach >= r_u, and >= |u - v| + r_v for every partner v).
    reach *= 1 + kBlockReach;
    if (check && !scan_inside(su.x, su.y, reach)) return defer(u);
    cands_.clear();
    // A replacement checks the candidates its disk covers for redundancy: scans of (e, r_e),
    // each inside the one of (u, far) when |u - e| + r_e <= far (its window, and every
    // superblock in reach of it, lie within those of u's scan).
    double far = 0;
    scan(su.x, su.y, reach, [&](const Entry& e) {
      const double dx = e.x - su.x, dy = e.y - su.y, rr = (reach + e.r) * (1 + kBlockReach);
      const double d2 = dx * dx + dy * dy;
      if (d2 < rr * rr) {
        cands_.push_back(e);
        if (check) far = std::max(far, std::sqrt(d2) + e.r);
      }
    });
    if (check && !scan_inside(su.x, su.y, far)) return defer(u);
    // The partners not checked yet, from the candidates (they hold every disk that can cover
    // a partner's centre or meet its disk; the redundancy scans are inside u's).
    for (std::size_t i = 0; i < partners_.size(); ++i) {
      const std::uint32_t v = partners_[i];
      if (!unchecked(v)) continue;
      const Sample& sv = samples_[v];
      bool covered_v = false;
      for (const Entry& e : cands_) {
        const double dx = e.x - sv.x, dy = e.y - sv.y;
        covered_v |= (dx * dx + dy * dy < e.r * e.r) & (e.index != v);
      }
      if (!drop_if_redundant(v, covered_v)) continue;
      partners_.erase(partners_.begin() + std::ptrdiff_t(i--));
      std::erase_if(cands_, [v](const Entry& e) { return e.index == v; });
    }
    for (const std::uint32_t v : partners_) {
      ++stats.pairs_tried;
      if (try_pair(u, v, st.next, &cands_)) {
        ++stats.pairs_replaced;
        break;
      }
    }
  }

  // Whether scan(x, y, reach) reads only blocks of the rows [lo_, hi_), and no superblock
  // outside them is in its reach, now or later in this pass: every superblock is taken at
  // the most its bound can reach in this pass (a replacement made after this check raises the
  // bounds of its own superblocks, before the redundancy checks scan).
  bool scan_inside(double x, double y, double reach) const {
    const std::vector<double>& fixed = state_->static_super;
    bool outside = false;
    const double window = scan_window(
        x, y, reach, [&](std::size_t i) { return fixed[i]; }, outside);
    return !outside && row_of(y - window) >= lo_ && row_of(y + window) < hi_;
  }

  // A new sample: in this strip's range of indices, or appended.
  std::uint32_t add_sample(const Sample& s, std::vector<std::uint8_t>& dirty) {
    if (slot_next_ < slot_end_) {
      const std::uint32_t i = slot_next_++;
      samples_[i] = s;
      alive_[i] = 1;
      dirty[i] = 1;  // and now[i] is 1 already
      return i;
    }
    if (guarded_) throw std::logic_error("sift: a strip made more samples than it had");
    const std::uint32_t i = static_cast<std::uint32_t>(samples_.size());
    samples_.push_back(s);
    alive_.push_back(1);
    dirty.push_back(1);
    if (&dirty == &state_->next) {  // a sweep: dirty in this pass too
      state_->now.push_back(1);
      state_->deferred.push_back(0);
    }
    return i;
  }

  void sorted_passes(SiftStats& stats) {
    sift_detail::sorted_passes(
        options_, kSweepStrip * field_.global_range().max, domain_.width, samples_.size(), stats,
        [this](const std::vector<std::uint8_t>& dirty, std::vector<PairKey>& pairs) {
          collect_pairs(dirty, pairs);
        },
        [this] { return std::span<const Sample>(samples_.data(), samples_.size()); },
        [this](std::uint32_t i) { return alive_[i] != 0; },
        [this](std::uint32_t u, std::uint32_t v, std::vector<std::uint8_t>& dirty) {
          return try_pair(u, v, dirty) ? Outcome::replaced : Outcome::kept;
        });
  }

  using Entry = BlockEntry;
  using Disk = BlockNeighbourhood::Disk;

  // A strip about to touch blocks beyond its guard rows: scan_inside and near_seam keep this from
  // happening; checked all the same, as it would be a race.
  [[noreturn]] static void outside() {
    throw std::logic_error("sift: a strip reached beyond its guard rows");
  }

  void insert(std::uint32_t i) {
    const Sample& s = samples_[i];
    if (guarded_ && (row_of(s.y) < lo_ || row_of(s.y) >= hi_)) outside();
    const std::size_t b = cell_of(s.x, s.y);
    blocks_[b].push_back({s.x, s.y, s.r, i});
    block_r_[b] = std::max(block_r_[b], s.r);
    // A bound only ever raised: erasing leaves it valid.
    double& sr = super_r_[(row_of(s.y) / kSuper) * scolumns_ + column_of(s.x) / kSuper];
    if (s.r > load_relaxed(sr)) store_relaxed(sr, s.r);
  }

  void erase(std::uint32_t i) {
    const Sample& s = samples_[i];
    if (guarded_ && (row_of(s.y) < lo_ || row_of(s.y) >= hi_)) outside();
    const std::size_t b = cell_of(s.x, s.y);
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
  // The half-width of the blocks scan(x, y, reach) reads: reach plus the largest bound among
  // the superblocks whose disks can reach the query (a disk meeting it lies in a superblock at
  // distance < reach + r <= reach + its bound), bound(i) being superblock i's. `outside` is set
  // when a superblock outside this copy's rows is among them.
  template <class Bound>
  double scan_window(double x, double y, double reach, Bound&& bound, bool& outside) const {
    const std::size_t slo = lo_ / kSuper, shi = (hi_ + kSuper - 1) / kSuper;
    double local = 0;
    const double far = reach + rmax_;
    const double sx0 = std::max(0.0, (x - far) * inv_super_), sx1 = (x + far) * inv_super_;
    const double sy0 = std::max(0.0, (y - far) * inv_super_), sy1 = (y + far) * inv_super_;
    const std::size_t ax0 = static_cast<std::size_t>(sx0),
                      ax1 = std::min(scolumns_ - 1, static_cast<std::size_t>(std::max(0.0, sx1)));
    const std::size_t ay0 = static_cast<std::size_t>(sy0),
                      ay1 = std::min(srows_ - 1, static_cast<std::size_t>(std::max(0.0, sy1)));
    for (std::size_t sy = std::min(ay0, srows_ - 1); sy <= ay1; ++sy) {
      const bool other = sy < slo || sy >= shi;
      const double by0 = double(sy) * super_, by1 = by0 + super_;
      const double dy = std::max({0.0, by0 - y, y - by1});
      for (std::size_t sx = std::min(ax0, scolumns_ - 1); sx <= ax1; ++sx) {
        const double r = bound(sy * scolumns_ + sx);
        if (r <= local && !other) continue;  // any superblock outside in reach counts
        const double bx0 = double(sx) * super_, bx1 = bx0 + super_;
        const double dx = std::max({0.0, bx0 - x, x - bx1});
        const double limit = (reach + r) * (1 + kBlockReach) + kBlockSlack * super_;
        if (dx * dx + dy * dy < limit * limit) {
          outside |= other;
          local = std::max(local, r);
        }
      }
    }
    return (reach + local) * (1 + kBlockReach) + kBlockSlack * block_;
  }

  template <class Visit>
  void scan(double x, double y, double reach, Visit&& visit) const {
    bool beyond = false;
    const double far = scan_window(
        x, y, reach, [&](std::size_t i) { return load_relaxed(super_r_[i]); }, beyond);
    const std::size_t cx0 = column_of(x - far), cx1 = column_of(x + far);
    const std::size_t cy0 = row_of(y - far), cy1 = row_of(y + far);
    if (guarded_ && (beyond || cy0 < lo_ || cy1 >= hi_)) outside();
    // A block is skipped when it lies beyond reach + its largest radius (with the margins:
    // only pruning, a little more or less of it changes no visit's outcome). Its distance
    // from (x, y) on each axis, per column from a table.
    constexpr std::size_t kColumns = 64;
    double column_dx2[kColumns];
    const std::size_t span = cx1 - cx0 + 1;
    const bool tabled = span <= kColumns;
    auto dx2_of = [&](std::size_t cx) {
      const double bx0 = double(cx) * block_, bx1 = bx0 + block_;
      const double dx = std::max({0.0, bx0 - x, x - bx1});
      return dx * dx;
    };
    if (tabled) {
      for (std::size_t c = 0; c < span; ++c) column_dx2[c] = dx2_of(cx0 + c);
    }
    const double grow = 1 + kBlockReach, base = reach * grow + kBlockSlack * block_;
    for (std::size_t cy = cy0; cy <= cy1; ++cy) {
      const double by0 = double(cy) * block_, by1 = by0 + block_;
      const double dy = std::max({0.0, by0 - y, y - by1}), dy2 = dy * dy;
      const std::vector<Entry>* row = blocks_.data() + cy * columns_;
      const double* row_r = block_r_.data() + cy * columns_;
      for (std::size_t cx = cx0; cx <= cx1; ++cx) {
        const std::vector<Entry>& list = row[cx];
        if (list.empty()) continue;
        const double limit = base + row_r[cx] * grow;
        if ((tabled ? column_dx2[cx - cx0] : dx2_of(cx)) + dy2 >= limit * limit) continue;
        for (const Entry& e : list) visit(e);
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
  struct CellScratch {
    std::vector<Vec> poly, clip_out;
    std::vector<double> side;
    std::vector<Entry> meeting;
  };
  bool redundant(std::uint32_t i, CellScratch& scratch) const {
    std::vector<Vec>& poly = scratch.poly;
    const Sample& s = samples_[i];
    const double r = s.r, slack = kRedundantClip * r * r;
    poly.clear();
    const double x0 = std::max(-s.x, -r), x1 = std::min(domain_.width - s.x, r);
    const double y0 = std::max(-s.y, -r), y1 = std::min(domain_.height - s.y, r);
    if (!(x0 < x1 && y0 < y1)) return false;
    std::vector<Entry>& meeting = scratch.meeting;
    meeting.clear();
    scan(s.x, s.y, r, [&](const Entry& e) {
      if (e.index == i) return;
      const double dx = e.x - s.x, dy = e.y - s.y, d2 = dx * dx + dy * dy;
      if (d2 < (r + e.r) * (r + e.r)) meeting.push_back(e);
    });
    // A point of D_i ∩ domain that no other disk covers lies in i's cell (there pow_i < 0 <=
    // pow_j): then i is not redundant, without the clipping. Most samples with a covered
    // centre have such a point at 0.9 r_i in one of 8 directions.
    constexpr double kAxis = 0.9, kDiagonal = 0.9 * 0.70710678118654752;
    static constexpr double kProbes[8][2] = {{kAxis, 0},
                                             {-kAxis, 0},
                                             {0, kAxis},
                                             {0, -kAxis},
                                             {kDiagonal, kDiagonal},
                                             {-kDiagonal, kDiagonal},
                                             {kDiagonal, -kDiagonal},
                                             {-kDiagonal, -kDiagonal}};
    for (const auto& probe : kProbes) {
      const double px = probe[0] * r, py = probe[1] * r;          // relative to x_i
      if (!(px > x0 && px < x1 && py > y0 && py < y1)) continue;  // in the domain
      bool covered = false;
      for (const Entry& e : meeting) {
        const double dx = s.x + px - e.x, dy = s.y + py - e.y;
        covered |= dx * dx + dy * dy < e.r * e.r;
      }
      if (!covered) return false;
    }
    poly = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    for (const Entry& e : meeting) {
      const double dx = e.x - s.x, dy = e.y - s.y, d2 = dx * dx + dy * dy;
      // pow_i(y) <= pow_j(y), y relative to x_i: 2 d.y <= |d|^2 - r_j^2 + r_i^2.
      clip_convex(poly, 2 * dx, 2 * dy, d2 - e.r * e.r + r * r + slack, scratch.side,
                  scratch.clip_out);
      if (poly.empty()) return true;
    }
    // Distance from x_i (the origin) to the convex polygon.
    const std::size_t m = poly.size();
    bool inside = true;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < m; ++a) {
      const Vec& u = poly[a];
      const Vec& v = poly[a + 1 == m ? 0 : a + 1];
      const double ex = v.x - u.x, ey = v.y - u.y;
      if (ex * (-u.y) - ey * (-u.x) < 0) inside = false;
      const double l2 = ex * ex + ey * ey;
      const double t = l2 > 0 ? std::clamp(-(u.x * ex + u.y * ey) / l2, 0.0, 1.0) : 0.0;
      const double px = u.x + t * ex, py = u.y + t * ey;
      best = std::min(best, px * px + py * py);
    }
    return !inside && best > r * r * (1 + kRedundantMiss);
  }

  bool blocks_valid() const {
    std::size_t alive = 0, listed = 0;
    const bool each_once = every_live(samples_.size(), alive_, alive, [this](std::size_t i) {
      std::size_t found = 0;
      for (const Entry& e : blocks_[cell_of(samples_[i].x, samples_[i].y)]) {
        found += e.index == i && e.r == samples_[i].r;
      }
      return found == 1;
    });
    if (!each_once) return false;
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
  // judge_ (sift_judge.hpp) judges it; here, how N is found and the blocks updated.

 public:
  // The path and its counters into stats.
  void describe(SiftStats& stats) const {
    stats.method = SiftMethod::blocks;
    stats.near_list_gathers = judge_.near().gathers();
    stats.near_list_overflows = judge_.near().overflows();
  }

 private:
  // Tries to replace p and q; `candidates`, when given, holds every live disk that can meet
  // D_p or D_q (else they are found by a scan).
  bool try_pair(std::uint32_t p, std::uint32_t q, std::vector<std::uint8_t>& dirty,
                const std::vector<Entry>* candidates = nullptr) {
    DCHECK(alive_[p] && alive_[q]);
    DCHECK_NE(p, q);
    const Sample& sp = samples_[p];
    const Sample& sq = samples_[q];
    // o lies in D_p ∪ D_q: the field's largest radius there bounds r(o).
    const double r_max = judge_.neighbourhood().field_bound(
        std::min(sp.x - sp.r, sq.x - sq.r), std::min(sp.y - sp.r, sq.y - sq.r),
        std::max(sp.x + sp.r, sq.x + sq.r), std::max(sp.y + sp.r, sq.y + sq.r));
    judge_.start(domain_, sp, sq, kInsideTolerance * (sp.r + sq.r), r_max);
    const Vec origin = judge_.origin();
    const PairDisk dp = judge_.p(), dq = judge_.q();
    // N: the disks meeting D_p or D_q, slightly enlarged, so that a disk left out is certainly
    // more than r_i (1 + margin) from any o in D_p ∪ D_q.
    const double reach =
        0.5 * std::sqrt((sp.x - sq.x) * (sp.x - sq.x) + (sp.y - sq.y) * (sp.y - sq.y)) +
        std::max(sp.r, sq.r);
    NearDisks<Disk>& near = judge_.near();
    // Without branches on the (random) outcome: every entry is written, the count advances
    // only for the taken ones.
    auto take = [&](const Entry& e) {
      const double x = e.x - origin.x, y = e.y - origin.y;
      const double px = x - dp.x, py = y - dp.y, qx = x - dq.x, qy = y - dq.y;
      const double rp = (e.r + sp.r) * (1 + kBlockReach), rq = (e.r + sq.r) * (1 + kBlockReach);
      near.offer({x, y, e.r, e.r * e.r, e.index, 0},
                 ((px * px + py * py < rp * rp) | (qx * qx + qy * qy < rq * rq)) & (e.index != p) &
                     (e.index != q));
    };
    do {  // again with room for twice as many when N overflowed
      if (near.overflow()) near.reserve(2 * near.capacity());
      near.clear();
      if (candidates) {
        for (const Entry& e : *candidates) take(e);
      } else {
        scan(origin.x, origin.y, reach, take);
      }
    } while (near.overflow());
    // The field's largest radius where o may lie, often well below r_max: pairs whose corners
    // no disk of it holds (most of those the search would fail on) end early, and the search
    // is cut to it.
    auto bound = [this](double x0, double y0, double x1, double y1) {
      return field_.radius_range(Box{x0, y0, x1, y1}).max;
    };
    if (!judge_.find_corners(bound) || judge_.corners().empty()) return false;
    judge_.corner_hull();
    if (!judge_.all_corners_fit(bound)) return false;
    Vec o{};
    Rng rng = Rng::derive(pair_seed_, (std::uint64_t(p) << 32) | q);
    if (!judge_.resample(rng, options_.placement, o)) return false;
    erase(p);
    erase(q);
    alive_[p] = alive_[q] = 0;
    for (const Disk& k : near) dirty[k.index] = 1;
    DCHECK(domain_.contains(o.x, o.y));
    const double r = field_.radius(o.x, o.y);
    const std::uint32_t index = add_sample({o.x, o.y, r}, dirty);
    insert(index);
    // A centre the new disk covers may have become redundant.
    for (const Disk& k : near) {
      const double dx = k.x + origin.x - o.x, dy = k.y + origin.y - o.y;
      if (dx * dx + dy * dy < r * r && alive_[k.index] && redundant(k.index, cell_)) drop(k.index);
    }
    return true;
  }

  const SizingField& field_;
  const SiftOptions& options_;
  Domain domain_;
  // Each pair's search draws from a stream of its own, derived from this and the pair: so a
  // pair judged sooner or later, or a pair rejected before its search, changes no other.
  std::uint64_t pair_seed_;
  // Shared by the copies that sweep the strips: a copy binds these references to the same
  // state and has scratch, random numbers and counters of its own.
  std::shared_ptr<BlockState> state_ = std::make_shared<BlockState>();
  detail::HugeVector<Sample>& samples_ = state_->samples;
  std::vector<std::uint8_t>& alive_ = state_->alive;
  std::size_t dropped_ = 0;
  double rmax_ = 0, block_ = 1;
  std::vector<std::vector<Entry>>& blocks_ = state_->blocks;
  std::vector<double>& block_r_ = state_->block_r;
  // Superblocks of kSuper x kSuper blocks, each with a bound on the radii ever in it.
  static constexpr std::size_t kSuper = 4;
  double super_ = 1, inv_super_ = 1;
  std::size_t scolumns_ = 0, srows_ = 0;
  std::vector<double>& super_r_ = state_->super_r;
  std::vector<double>& field_max_ = state_->field_max;  // per block
  std::vector<double>& field_min_ = state_->field_min;
  std::size_t strip_rows_ = 1;  // of blocks, for the sweep
  // The rows of blocks this copy sweeps, the rows it may touch, whether its scans are
  // confined to those, whether it sweeps the second phase of a pass, whether and for which
  // part of the pass it reports progress, its range of new indices, its deferred samples
  // (sweep_strips).
  std::size_t sweep_lo_ = 0, sweep_hi_ = 0, lo_ = 0, hi_ = 0;
  bool guarded_ = false, second_phase_ = false, report_ = true;
  double progress_from_ = 0, progress_span_ = 1;
  std::uint32_t slot_next_ = 0, slot_end_ = 0;
  std::vector<std::uint32_t> deferred_list_;
  std::size_t visited_ = 0;
  PassProgress progress_{options_.progress};
  // At most kMaxStrips strips of at least kMinStripSamples samples and kMinStripRadii
  // largest radii each (choose_seams).
  static constexpr std::size_t kMaxStrips = 8;
  // The seconds each strip of each phase took in the last pass (sweep_phase's schedule).
  std::vector<double> strip_cost_[2];
  static std::size_t phase_of(bool second) { return second ? 1 : 0; }
  static constexpr std::size_t kMinStripSamples = 2048;
  static constexpr double kMinStripRadii = 6;
  std::vector<std::uint32_t> visit_, partners_;
  std::vector<Entry> cands_;

  // Scratch.
  CellScratch cell_;
  PairJudge<BlockNeighbourhood> judge_;
};

}  // namespace

bool sift_on_blocks(std::span<const Sample> samples, const SizingField& field,
                    const SiftOptions& options, std::vector<Sample>& out, SiftStats& stats) {
  VarSifter blocks(samples, field, options);
  if (!blocks.build()) return false;
  out = blocks.run(stats);
  blocks.describe(stats);
  return true;
}

}  // namespace stipple::sift_detail
