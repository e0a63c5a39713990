#include "stipple/sampling/maximal_poisson_disk_sample.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <tbb/parallel_for.h>

#include "huge_page_allocator.hpp"
#include "stipple/sampling/checks.hpp"
#include "stipple/sampling/random.hpp"

namespace stipple {

double estimate_sample_count(const SizingField& field) {
  return 0.70 * field.inverse_square_integral();
}

namespace {

/// A background grid cell: its sample's coordinates, or a marker in x. The markers are
/// infinities so that distance tests against an empty cell fail without a branch.
struct Cell {
  double x, y;
};
constexpr double empty_cell = std::numeric_limits<double>::infinity();  // still open
// Nothing can be added anywhere in the cell (see gather_candidates): darts skip it.
constexpr double covered_cell = -std::numeric_limits<double>::infinity();

/// A square of the flat quadtree at level L <= kCompactLevels, inside background cell `cell`:
/// its top-left corner is the cell's corner plus (sx, sy) times the side cell / 2^L.
struct CompactSquare {
  std::uint32_t cell;
  std::uint16_t sx, sy;
};
constexpr int kCompactLevels = 16;  // sx, sy < 2^16
/// A square below kCompactLevels (rare: slivers between nearly touching disks), by its corner.
struct DeepSquare {
  double x, y;
  std::uint32_t cell;
};

/// Sorts 64-bit keys by their high 32 bits, keeping the order of equal high halves (LSD radix
/// sort in as few passes of at most 12 bits as `bound` (> every high half) needs, the bits
/// spread evenly over them: a 24-bit bound takes two passes of 12, not three of 11).
template <class Keys>
void sort_by_high_half(Keys& keys, Keys& scratch, std::uint64_t bound) {
  const int bits = bound > 1 ? std::bit_width(bound - 1) : 0;
  if (bits == 0) return;
  const int passes = (bits + 11) / 12;
  const int digit = (bits + passes - 1) / passes;
  const std::size_t buckets = std::size_t(1) << digit;
  scratch.resize(keys.size());
  std::size_t count[std::size_t(1) << 12];
  for (int pass = 0, shift = 32; pass < passes; ++pass, shift += digit) {
    std::fill(count, count + buckets, 0);
    for (std::uint64_t k : keys) ++count[(k >> shift) & (buckets - 1)];
    std::size_t sum = 0;
    for (std::size_t b = 0; b < buckets; ++b) sum += std::exchange(count[b], sum);
    for (std::uint64_t k : keys) scratch[count[(k >> shift) & (buckets - 1)]++] = k;
    keys.swap(scratch);
  }
}

/// Frees a vector's memory (assigning {} keeps the capacity).
template <class V>
void release(V& v) {
  V().swap(v);
}

/// A uniform number in [0, 1) from a counter: splitmix64's finaliser, 53 bits.
double unit_hash(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

/// kConstant: the field has one radius, so no radius is stored or looked up per sample.
template <bool kConstant>
class Sampler {
 public:
  Sampler(const SizingField& field, const MpsOptions& options)
      : field_(field),
        grid_(dynamic_cast<const GridSizing*>(&field)),
        options_(options),
        domain_(field.domain()),
        rmin_(field.global_range().min),
        rmax_(field.global_range().max),
        // A hair under rmin / sqrt 2, so that a cell's diagonal stays below rmin whatever the
        // rounding of the cell arithmetic: two points of one cell always conflict.
        cell_(rmin_ / std::sqrt(2.0) * (1 - 1e-9)),
        inverse_cell_(1 / cell_),
        rng_(options.seed) {
    const double nx = std::ceil(domain_.width / cell_);
    const double ny = std::ceil(domain_.height / cell_);
    if (!(nx * ny < double(std::numeric_limits<std::int32_t>::max()))) {
      throw InvalidArgument("the background grid would have " + std::to_string(nx * ny) +
                            " cells; the smallest radius is too small for this domain");
    }
    columns_ = std::max(1, static_cast<int>(nx));
    rows_ = std::max(1, static_cast<int>(ny));
    cell_count_ = std::size_t(columns_) * std::size_t(rows_);
    // Rows and columns of cells that a conflict search reaches, plus one for rounding.
    reach_cells_ = static_cast<int>(std::ceil(rmax_ * inverse_cell_)) + 1;
    expected_ = std::max(1.0, estimate_sample_count(field));
    if constexpr (kConstant) {
      cells_.assign(cell_count_, Cell{empty_cell, 0});
    } else {
      slot_.assign(cell_count_, kOpen);
      // The two markers' entries: infinitely far, radius 0, so they never conflict.
      constexpr double inf = std::numeric_limits<double>::infinity();
      samples_.reserve(std::size_t(expected_ * 1.1) + options.fixed.size() + 2);
      samples_.push_back({inf, inf, 0});
      samples_.push_back({inf, inf, 0});
      init_blocks();
      if (grid_) grid_cell_spans();
    }
  }

  std::vector<Sample> run() {
    place_fixed();
    first_pass();
    refine_passes();
    // Nor is any scratch needed for the output.
    release_round_scratch();
    release(squares_);
    if constexpr (!kConstant) {
      release(block_start_);
      release(block_count_);
      release(block_entries_);
    }
    // Row-major cell order: deterministic and spatially coherent for whatever comes next.
    std::vector<Sample> out;
    out.reserve(count_);
    advise_huge_pages(out.data(), count_ * sizeof(Sample));
    if constexpr (kConstant) {
      auto fixed = fixed_cells_.begin();  // sorted: the fixed samples' cells are skipped
      for (std::size_t k = 0; k < cells_.size(); ++k) {
        if (!std::isfinite(cells_[k].x)) continue;
        if (fixed != fixed_cells_.end() && *fixed == k) {
          ++fixed;
          continue;
        }
        out.push_back({cells_[k].x, cells_[k].y, rmin_});
      }
    } else {
      // The fixed samples are the first entries after the markers.
      const std::size_t first_new = 2 + options_.fixed.size();
      for (std::size_t k = 0; k < cell_count_; ++k) {
        if (slot_[k] >= first_new) out.push_back(samples_[slot_[k]]);
      }
    }
    if (options_.progress) options_.progress(1.0);
    return out;
  }

 private:
  // Work is split into chunks of kChunk items, fixed by the item count alone (never by the
  // thread count), and small loops stay on the calling thread.
  static constexpr std::size_t kChunk = 2048;

  /// Calls f(c, begin, end) for the chunks c of [0, n), in parallel; returns the number of
  /// chunks.
  template <class F>
  static std::size_t for_each_chunk(std::size_t n, F&& f, std::size_t chunk = kChunk) {
    if (n < 2 * chunk) {
      f(std::size_t(0), std::size_t(0), n);
      return 1;
    }
    const std::size_t chunks = (n + chunk - 1) / chunk;
    tbb::parallel_for(std::size_t(0), chunks,
                      [&](std::size_t c) { f(c, c * chunk, std::min(n, (c + 1) * chunk)); });
    return chunks;
  }

  /// The sum of f(begin, end) over the chunks of [0, n), computed in parallel.
  template <class F>
  static std::size_t parallel_sum(std::size_t n, F&& f) {
    std::vector<std::size_t> sums(n / kChunk + 1);
    const std::size_t chunks = for_each_chunk(
        n, [&](std::size_t c, std::size_t begin, std::size_t end) { sums[c] = f(begin, end); });
    std::size_t total = 0;
    for (std::size_t c = 0; c < chunks; ++c) total += sums[c];
    return total;
  }

  /// For cell_min_radius of a GridSizing: the field's columns that each grid column's box
  /// meets, and its rows that each grid row's box meets (the range query's cells).
  void grid_cell_spans() {
    field_columns_.resize(std::size_t(columns_));
    for (int i = 0; i < columns_; ++i) {
      const Box box = clipped_box(i * cell_, 0, cell_);
      field_columns_[std::size_t(i)] = {grid_->column_of(box.x0), grid_->column_of(box.x1)};
    }
    field_rows_.resize(std::size_t(rows_));
    for (int j = 0; j < rows_; ++j) {
      const Box box = clipped_box(0, double(j) * cell_, cell_);
      field_rows_[std::size_t(j)] = {grid_->row_of(box.y0), grid_->row_of(box.y1)};
    }
  }

  std::size_t block_of(std::size_t cell) const {
    const std::size_t column = cell % std::size_t(columns_), row = cell / std::size_t(columns_);
    return (row / block_side) * std::size_t(block_columns_) + column / block_side;
  }

  /// Sizes each block's list by what the block can hold: its new samples lie in the block's
  /// box clipped to the domain, each with a radius of at least rb, the field's smallest over
  /// that box, so they are pairwise at least rb apart (smaller-disk criterion) and no two
  /// share a square of side under rb / sqrt 2. So there are at most as many as such squares
  /// that tile the box, plus the fixed samples in the block, and never more than its cells.
  void init_blocks() {
    block_columns_ = (columns_ + block_side - 1) / block_side;
    const int block_rows = (rows_ + block_side - 1) / block_side;
    const std::size_t blocks = std::size_t(block_columns_) * std::size_t(block_rows);
    block_count_.assign(blocks, 0);
    block_start_.assign(blocks + 1, 0);
    for (const Sample& f : options_.fixed) {
      ++block_start_[block_of(std::size_t(row_of(f.y)) * columns_ + column_of(f.x))];
    }
    for_each_chunk(
        std::size_t(block_rows),
        [&](std::size_t, std::size_t begin, std::size_t end) {
          for (std::size_t bj = begin; bj < end; ++bj) {
            const int j0 = int(bj) * block_side, j1 = std::min(rows_, j0 + block_side);
            for (int bi = 0; bi < block_columns_; ++bi) {
              const int i0 = bi * block_side, i1 = std::min(columns_, i0 + block_side);
              // A thousandth of a cell more on each side: a sample whose coordinate rounds
              // into the block's cells may lie a rounding error outside their box.
              const double margin = 1e-3 * cell_;
              const double x0 = std::max(0.0, i0 * cell_ - margin);
              const double y0 = std::max(0.0, j0 * cell_ - margin);
              const Box box = clipped_box(x0, y0, block_side * cell_ + 2 * margin);
              const double side = range_of(box).min / std::sqrt(2.0) * (1 - 1e-9);
              const double across = std::floor((box.x1 - box.x0) / side) + 1;
              const double down = std::floor((box.y1 - box.y0) / side) + 1;
              const double cells = double(i1 - i0) * double(j1 - j0);
              std::uint32_t& n = block_start_[bj * std::size_t(block_columns_) + std::size_t(bi)];
              n = std::uint32_t(std::min(cells, across * down + n));
            }
          }
        },
        16);
    std::uint32_t sum = 0;
    for (std::uint32_t& n : block_start_) sum += std::exchange(n, sum);
    block_entries_.resize(sum);
  }

  void release_round_scratch() {
    release(keys_);
    release(scratch_keys_);
    release(candidates_of_round_);
    release(group_);
    release(group_keys_);
    release(settled_);
    release(chunk_candidates_);
  }

  /// A sample by its reference: a constant field's cell, else its index in samples_.
  const auto& sample(std::size_t k) const {
    if constexpr (kConstant) {
      return cells_[k];
    } else {
      return samples_[k];
    }
  }
  double radius_of(std::size_t k) const {
    if constexpr (kConstant) {
      return rmin_;
    } else {
      return samples_[k].r;
    }
  }
  /// The reference of what cell k holds; an open or covered cell gives one that never
  /// passes a distance test (a constant field's empty cells have an infinite x, a variable
  /// field's markers are entries at infinity of radius 0).
  std::size_t ref_of_cell(std::size_t k) const {
    if constexpr (kConstant) {
      return k;
    } else {
      return slot_[k];
    }
  }
  bool holds_sample(std::size_t k) const {
    if constexpr (kConstant) {
      return std::isfinite(cells_[k].x);
    } else {
      return slot_[k] >= kFirstSample;
    }
  }
  bool is_open(std::size_t k) const {
    if constexpr (kConstant) {
      return cells_[k].x == empty_cell;
    } else {
      return slot_[k] == kOpen;
    }
  }
  /// The field's smallest radius over cell (i, j) clipped to the domain, for the "nothing can
  /// be added here" test: for a GridSizing, the minimum over the field cells the cell's box
  /// meets (what the range query reads), without a query; any other field is asked.
  double cell_min_radius(int i, int j) const {
    if (!grid_) return range_of(clipped_box(i * cell_, double(j) * cell_, cell_)).min;
    const auto [c0, c1] = field_columns_[std::size_t(i)];
    const auto [r0, r1] = field_rows_[std::size_t(j)];
    float m = grid_->cell_radius(c0, r0);
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) m = std::min(m, grid_->cell_radius(c, r));
    }
    return m;
  }
  // The field's range over a box; a GridSizing (every image field) by a direct, inline call.
  RadiusRange range_of(const Box& box) const {
    return grid_ ? grid_->radius_range(box) : field_.radius_range(box);
  }
  double radius_at(double x, double y) const {
    if constexpr (kConstant) {
      return rmin_;
    } else {
      return grid_ ? grid_->radius(x, y) : field_.radius(x, y);
    }
  }
  // Cell index of a coordinate, clamped to the grid.
  int column_of(double x) const {
    // floor() then clamping, with truncation: the two agree from 0 up, and below 0 is 0.
    const double c = x * inverse_cell_;
    return !(c >= 0) ? 0 : (c >= columns_ ? columns_ - 1 : static_cast<int>(c));
  }
  int row_of(double y) const {
    const double c = y * inverse_cell_;
    return !(c >= 0) ? 0 : (c >= rows_ ? rows_ - 1 : static_cast<int>(c));
  }

  Box clipped_box(double x0, double y0, double side) const {
    return {x0, y0, std::min(x0 + side, domain_.width), std::min(y0 + side, domain_.height)};
  }

  // The entries of the dart lists: background cells (first pass), then squares.
  std::pair<double, double> origin(std::uint32_t cell, double) const {
    return {double(cell % std::uint32_t(columns_)) * cell_,
            double(cell / std::uint32_t(columns_)) * cell_};
  }
  std::pair<double, double> origin(const CompactSquare& q, double side) const {
    const auto [x, y] = origin(q.cell, side);
    return {x + q.sx * side, y + q.sy * side};
  }
  static std::pair<double, double> origin(const DeepSquare& q, double) { return {q.x, q.y}; }
  static std::uint32_t cell_of(std::uint32_t cell) { return cell; }
  static std::uint32_t cell_of(const CompactSquare& q) { return q.cell; }
  static std::uint32_t cell_of(const DeepSquare& q) { return q.cell; }
  static CompactSquare child(const CompactSquare& q, int c, double) {
    return {q.cell, std::uint16_t(2 * q.sx + (c & 1)), std::uint16_t(2 * q.sy + (c >> 1))};
  }
  DeepSquare child(const DeepSquare& q, int c, double half) const {
    return {q.x + (c & 1) * half, q.y + (c >> 1) * half, q.cell};
  }
  /// A cell that holds a sample (or was found covered in the first pass) is dead, and so is
  /// every square inside it: the cell's diagonal is below rmin, so its sample conflicts with
  /// every point of it.
  template <class Entry>
  bool dead(const Entry& e) const {
    return !is_open(cell_of(e));
  }

  /// Calls f(reference) for every sample in the cells that the square of half-side `reach`
  /// around (x, y) meets, until f returns true; returns whether it did. A large reach (only a
  /// variable field has one) walks the per-block sample lists instead of every cell.
  template <class F>
  bool any_sample_near(double x, double y, double reach, F&& f) const {
    const int i0 = column_of(x - reach), i1 = column_of(x + reach);
    const int j0 = row_of(y - reach), j1 = row_of(y + reach);
    if (kConstant || reach <= 3 * cell_) {
      for (int j = j0; j <= j1; ++j) {
        const std::size_t row = std::size_t(j) * columns_;
        for (int i = i0; i <= i1; ++i) {
          if (holds_sample(row + i) && f(ref_of_cell(row + i))) return true;
        }
      }
      return false;
    }
    for (int bj = j0 / block_side; bj <= j1 / block_side; ++bj) {
      for (int bi = i0 / block_side; bi <= i1 / block_side; ++bi) {
        const std::size_t block = std::size_t(bj) * block_columns_ + bi;
        const std::uint32_t* entries = &block_entries_[block_start_[block]];
        for (unsigned k = 0; k < block_count_[block]; ++k) {
          if (f(entries[k])) return true;
        }
      }
    }
    return false;
  }

  /// A constant field's reach of r spans at most 4 cells a side (2 r < 3 cells): the 4 x 4
  /// cells from (i, j), shifted in at the far borders, hold every cell of the reach around
  /// (x, y). Loops of a fixed length are predicted where loops of 3 or 4 were not; the
  /// extra cells only add samples that the distance test then judges as it should.
  /// False when the grid is narrower than 4 cells.
  bool window4(double x, double y, double r, int& i, int& j) const {
    if (columns_ < 4 || rows_ < 4) return false;
    i = std::min(column_of(x - r), columns_ - 4);
    j = std::min(row_of(y - r), rows_ - 4);
    return true;
  }

  /// True when (x, y) with radius r conflicts with an existing sample (smaller-disk
  /// criterion: |x - s| < min(r, r_s) <= r, so only samples within r matter).
  bool conflicts(double x, double y, double r) const {
    if constexpr (kConstant) {
      // The hot loop of the uniform case, branch-free over empty cells.
      if (int i0, j0; window4(x, y, r, i0, j0)) {
        bool hit = false;
        for (int j = j0; j < j0 + 4; ++j) {
          const Cell* row = &cells_[std::size_t(j) * columns_ + std::size_t(i0)];
          for (int i = 0; i < 4; ++i) {
            const double dx = row[i].x - x, dy = row[i].y - y;  // infinite for an empty cell
            hit |= dx * dx + dy * dy < r * r;
          }
          if (hit) return true;
        }
        return false;
      }
      const int i0 = column_of(x - r), i1 = column_of(x + r);
      const int j0 = row_of(y - r), j1 = row_of(y + r);
      for (int j = j0; j <= j1; ++j) {
        const std::size_t row = std::size_t(j) * columns_;
        for (int i = i0; i <= i1; ++i) {
          const Cell& c = cells_[row + i];
          const double dx = c.x - x, dy = c.y - y;  // infinite for an empty cell
          if (dx * dx + dy * dy < r * r) return true;
        }
      }
      return false;
    } else if (r <= 3 * cell_) {
      // As above, with the pair's smaller radius: an empty cell has radius 0 (and an
      // infinite x), so it never conflicts, without a branch.
      const int i0 = column_of(x - r), i1 = column_of(x + r);
      const int j0 = row_of(y - r), j1 = row_of(y + r);
      bool hit = false;
      for (int j = j0; j <= j1; ++j) {
        const std::size_t row = std::size_t(j) * columns_;
        for (int i = i0; i <= i1; ++i) {
          const Sample& s = samples_[slot_[row + i]];
          const double dx = s.x - x, dy = s.y - y;
          const double m = std::min(r, s.r);
          hit |= dx * dx + dy * dy < m * m;
        }
        if (hit) return true;
      }
      return false;
    } else {
      return any_sample_near(x, y, r, [&](std::size_t k) {
        const Sample& s = samples_[k];
        const double dx = s.x - x, dy = s.y - y;
        const double m = std::min(r, s.r);
        return dx * dx + dy * dy < m * m;
      });
    }
  }

  /// A square is dropped when one sample s makes every point of it unacceptable: the square
  /// lies strictly inside the disk of radius min(r_s, smallest r over the square) around s,
  /// so each of its points x has |x - s| < min(r(x), r_s). Nothing can be added there, and
  /// every point is covered (by s). This is the smaller-disk criterion's own maximality.
  ///
  /// gather_candidates collects, as cell indices, the samples that can do that for a child of
  /// the square [x0, x0 + side]^2 (children clipped to the domain), given a lower bound
  /// `rmin_here` of r over the square. The square's center clamped to the domain is a point
  /// of every non-empty clipped child, so such a sample lies within min(r_s, rmin_here) of it.
  void gather_candidates(double x0, double y0, double side, double rmin_here,
                         std::vector<std::size_t>& candidates) const {
    candidates.clear();
    const double cx = std::min(x0 + side / 2, domain_.width);
    const double cy = std::min(y0 + side / 2, domain_.height);
    if constexpr (kConstant) {
      // The 4 x 4 window, each sample within reach appended without a branch.
      if (int i0, j0; window4(cx, cy, rmin_here, i0, j0)) {
        std::size_t found[16];
        std::size_t n = 0;
        const double m2 = rmin_here * rmin_here;
        for (int j = j0; j < j0 + 4; ++j) {
          const std::size_t row = std::size_t(j) * columns_ + std::size_t(i0);
          for (std::size_t i = 0; i < 4; ++i) {
            const Cell& c = cells_[row + i];
            const double dx = c.x - cx, dy = c.y - cy;
            found[n] = row + i;
            n += dx * dx + dy * dy < m2;
          }
        }
        candidates.assign(found, found + n);
        return;
      }
    }
    if (kConstant || rmin_here <= 3 * cell_) {
      // Every cell of the reach, without a branch on whether it holds a sample: an empty
      // or covered cell has an infinite x (and radius 0 in a variable field), so it fails
      // the distance test, which is rarely passed and so well predicted.
      const int i0 = column_of(cx - rmin_here), i1 = column_of(cx + rmin_here);
      const int j0 = row_of(cy - rmin_here), j1 = row_of(cy + rmin_here);
      for (int j = j0; j <= j1; ++j) {
        const std::size_t row = std::size_t(j) * columns_;
        for (int i = i0; i <= i1; ++i) {
          const std::size_t k = ref_of_cell(row + i);
          const auto& c = sample(k);
          const double dx = c.x - cx, dy = c.y - cy;
          const double m = std::min(radius_of(k), rmin_here);
          if (dx * dx + dy * dy < m * m) candidates.push_back(k);
        }
      }
      return;
    }
    any_sample_near(cx, cy, rmin_here, [&](std::size_t k) {
      const auto& c = sample(k);
      const double dx = c.x - cx, dy = c.y - cy;
      const double m = std::min(radius_of(k), rmin_here);
      if (dx * dx + dy * dy < m * m) candidates.push_back(k);
      return false;
    });
  }

  /// True when one of `candidates` makes the box [x0, x1] x [y0, y1] unacceptable (see
  /// gather_candidates); rmin_here is a lower bound of r over the box.
  bool blocked_by_candidate(double x0, double y0, double x1, double y1, double rmin_here,
                            const std::vector<std::size_t>& candidates) const {
    for (std::size_t k : candidates) {
      const auto& c = sample(k);
      // The farthest point of the box from the sample is a corner.
      const double dx = std::max(std::abs(c.x - x0), std::abs(c.x - x1));
      const double dy = std::max(std::abs(c.y - y0), std::abs(c.y - y1));
      const double m = std::min(radius_of(k), rmin_here);
      if (dx * dx + dy * dy < m * m) return true;
    }
    return false;
  }

  /// Marks the empty cells where a new sample leaves nothing acceptable (the test of
  /// gather_candidates with the cell's own smallest radius), so that darts skip them.
  void mark_blocked_cells(double x, double y, double r) {
    const int i0 = column_of(x - r), i1 = column_of(x + r);
    const int j0 = row_of(y - r), j1 = row_of(y + r);
    for (int j = j0; j <= j1; ++j) {
      const double cy0 = j * cell_, cy1 = std::min(cy0 + cell_, domain_.height);
      const double dy = std::max(std::abs(y - cy0), std::abs(y - cy1));
      if (dy >= r) continue;
      const std::size_t row = std::size_t(j) * columns_;
      for (int i = i0; i <= i1; ++i) {
        if (!is_open(row + i)) continue;
        const double cx0 = i * cell_, cx1 = std::min(cx0 + cell_, domain_.width);
        const double dx = std::max(std::abs(x - cx0), std::abs(x - cx1));
        double m = r;
        if constexpr (!kConstant) {
          // min(r, cell min) < r only matters inside r, so the cell's minimum is looked up
          // only there (the outcome is the same).
          if (dx * dx + dy * dy < m * m) m = std::min(r, cell_min_radius(i, j));
        }
        if (dx * dx + dy * dy < m * m) {
          if constexpr (kConstant) {
            cells_[row + i].x = covered_cell;
          } else {
            slot_[row + i] = kCovered;
          }
          ++dead_since_compaction_;
        }
      }
    }
  }

  /// Places options.fixed in the grid as samples of their own radii (a constant field's
  /// tests take every radius as rmin, which is right for them: min(r, r_f) = rmin), and
  /// marks the cells they leave nothing acceptable in. They are conflict-free and at least
  /// rmin apart (the caller checked), so each has a cell of its own.
  void place_fixed() {
    for (const Sample& f : options_.fixed) {
      const double r = kConstant ? rmin_ : f.r;
      fixed_cells_.push_back(store(f.x, f.y, r));
      mark_blocked_cells(f.x, f.y, r);
    }
    std::sort(fixed_cells_.begin(), fixed_cells_.end());
  }

  void accept(double x, double y, double r) {
    store(x, y, r);
    ++count_;
    ++dead_since_compaction_;
    if ((count_ & 0xFFFF) == 0 && options_.progress) {
      options_.progress(std::min(0.99, 0.95 * double(count_) / expected_));
    }
  }

  /// Puts a sample in its cell (and a variable field's block list); returns the cell.
  std::size_t store(double x, double y, double r) {
    const std::size_t cell = std::size_t(row_of(y)) * columns_ + column_of(x);
    // Two points of one cell are closer than its diagonal rmin: the conflict test has
    // already rejected a second sample in a cell.
    if (holds_sample(cell)) {
      throw std::logic_error("maximal_poisson_disk_sample: two samples in one cell");
    }
    if constexpr (kConstant) {
      cells_[cell] = {x, y};
    } else {
      const auto k = static_cast<std::uint32_t>(samples_.size());
      samples_.push_back({x, y, r});
      slot_[cell] = k;
      const std::size_t block = block_of(cell);
      if (block_start_[block] + block_count_[block] >= block_start_[block + 1]) {
        throw std::logic_error("maximal_poisson_disk_sample: a block's list is full");
      }
      block_entries_[block_start_[block] + block_count_[block]++] = k;
    }
    return cell;
  }

  /// Fetches the cache lines a conflict test around cell `cell` reads, ahead of time.
  void prefetch_cell(std::uint32_t cell) const {
    const int i = int(cell % std::uint32_t(columns_)), j = int(cell / std::uint32_t(columns_));
    const int i0 = std::max(0, i - 2);
    for (int jj = std::max(0, j - 2); jj <= std::min(rows_ - 1, j + 2); ++jj) {
      if constexpr (kConstant) {
        const Cell* row = &cells_[std::size_t(jj) * columns_ + i0];
        __builtin_prefetch(row);
        __builtin_prefetch(row + 4);
      } else {
        __builtin_prefetch(&slot_[std::size_t(jj) * columns_ + i0]);
      }
    }
  }

  /// A dart that passed the conflict test against the samples of earlier rounds.
  struct Candidate {
    std::uint32_t cell;  // of the entry it was thrown into (the list's order)
    std::uint32_t time;  // its place in the round's draw order, with kClustered
    double x, y, r;
  };
  // In Candidate::time: conflicts with another candidate of its round (draws are < 2^31).
  static constexpr std::uint32_t kClustered = std::uint32_t(1) << 31;

  /// Throws `darts` darts, each into a uniformly chosen entry of `list` (cells or squares of
  /// side `side`, sorted by cell), as if one after the other: a dart is accepted when it
  /// conflicts with no sample accepted before it, and a dart into a dead entry is rejected.
  ///
  /// For speed the darts go in rounds that are processed in the list's (spatial) order, so the
  /// grid is read as a stream rather than at random. That changes nothing in the outcome:
  /// (1) every dart of a round is drawn from the list as it stands at the round's start, as
  /// the sequential process could (entries that die meanwhile only reject darts); (2) a dart
  /// that conflicts with a sample of an earlier round is rejected in any order; (3) among the
  /// rest (the candidates), one that conflicts with no other candidate is accepted in any
  /// order; (4) the candidates that do conflict with one another are settled in draw order,
  /// after the others, which cannot conflict with them. So the accepted set is exactly the
  /// sequential one's for the same draws.
  template <class Entry>
  void throw_darts(detail::HugeVector<Entry>& list, std::uint64_t darts, double side,
                   bool mark_blocked) {
    dead_since_compaction_ = 0;
    while (darts > 0 && !list.empty()) {
      const std::size_t live = list.size();
      const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(
          darts, std::min<std::size_t>(
                     live, std::max<std::size_t>(
                               64, static_cast<std::size_t>(round_fraction_ * double(live))))));
      darts -= n;
      // Draw: the entry in the high half of the key, the draw order in the low half.
      // Where in its entry a dart lands is a hash of its draw number (a counter-based stream
      // of this round's seed), so no table has to follow the darts through the sort.
      keys_.resize(n);
      for (std::size_t t = 0; t < n; ++t) keys_[t] = (rng_.below(live) << 32) | t;
      const std::uint64_t round_seed = rng_.next();
      sort_by_high_half(keys_, scratch_keys_, live);
      // (2) Candidates, in the list's order. The test reads the grid and writes nothing, so
      // chunks of darts go to the threads and their candidates are joined in chunk order:
      // the same list whatever the thread count.
      candidates_of_round_.clear();
      const auto collect = [&](std::size_t begin, std::size_t end, auto& out) {
        constexpr std::size_t ahead = 8;
        for (std::size_t k = begin; k < end; ++k) {
          if (k + ahead < end) prefetch_cell(cell_of(list[keys_[k + ahead] >> 32]));
          const Entry& entry = list[keys_[k] >> 32];
          if (dead(entry)) continue;
          const std::uint32_t t = static_cast<std::uint32_t>(keys_[k]);
          const double u = unit_hash(round_seed + 2 * std::uint64_t(t));
          const double v = unit_hash(round_seed + 2 * std::uint64_t(t) + 1);
          const auto [x0, y0] = origin(entry, side);
          const double x = x0 + u * (std::min(x0 + side, domain_.width) - x0);
          const double y = y0 + v * (std::min(y0 + side, domain_.height) - y0);
          const double r = radius_at(x, y);
          if (conflicts(x, y, r)) continue;
          out.push_back({cell_of(entry), t, x, y, r});
        }
      };
      // Each chunk's candidates go to its own list; one chunk fills the round's directly.
      chunk_candidates_.resize(n / kChunk + 1);
      const std::size_t chunks =
          for_each_chunk(n, [&](std::size_t c, std::size_t begin, std::size_t end) {
            if (end - begin == n) return collect(begin, end, candidates_of_round_);
            chunk_candidates_[c].clear();
            collect(begin, end, chunk_candidates_[c]);
          });
      for (std::size_t c = 0; chunks > 1 && c < chunks; ++c) {
        candidates_of_round_.insert(candidates_of_round_.end(), chunk_candidates_[c].begin(),
                                    chunk_candidates_[c].end());
      }
      // (3) and (4).
      const std::size_t clustered = mark_clustered();
      if (options_.settle_in_draw_order) {
        settle_in_draw_order(mark_blocked);
      } else {
        settle(mark_blocked);
      }
      // Rounds as large as keeps the groups small: a denser round reads the grid more as a
      // stream, but a crowded one links most candidates into groups.
      const double share = candidates_of_round_.empty()
                               ? 0
                               : double(clustered) / double(candidates_of_round_.size());
      if (share > 0.5) round_fraction_ = std::max(1.0 / 1024, round_fraction_ * 0.7);
      if (share < 0.25) round_fraction_ = std::min(0.25, round_fraction_ * 1.4);
      // Drop the dead entries, keeping the order, once there are enough of them.
      if (dead_since_compaction_ * 8 >= live || darts == 0) {
        std::erase_if(list, [&](const Entry& e) { return dead(e); });
        dead_since_compaction_ = 0;
      }
    }
  }

  /// (3) then (4): the free candidates, then each group in draw order.
  void settle(bool mark_blocked) {
    settled_.clear();
    for (std::size_t c = 0; c < candidates_of_round_.size(); ++c) {
      const Candidate& d = candidates_of_round_[c];
      if (d.time & kClustered) {
        settled_.push_back(c);
        continue;
      }
      accept(d.x, d.y, d.r);
      if (mark_blocked) mark_blocked_cells(d.x, d.y, d.r);
    }
    // Each group of candidates linked by conflicts is settled on its own, in draw order;
    // the groups go in spatial order (by their first candidate), so this stays local.
    group_keys_.clear();
    for (std::size_t c : settled_) {
      group_keys_.push_back((std::uint64_t(find_group(std::uint32_t(c))) << 32) | c);
    }
    sort_by_high_half(group_keys_, scratch_keys_, candidates_of_round_.size());
    const auto by_time = [&](std::uint64_t a, std::uint64_t b) {
      return candidates_of_round_[std::uint32_t(a)].time <
             candidates_of_round_[std::uint32_t(b)].time;
    };
    for (std::size_t g = 0; g < group_keys_.size();) {
      std::size_t end = g + 1;
      while (end < group_keys_.size() && group_keys_[end] >> 32 == group_keys_[g] >> 32) ++end;
      std::sort(group_keys_.begin() + std::ptrdiff_t(g), group_keys_.begin() + std::ptrdiff_t(end),
                by_time);
      for (; g < end; ++g) {
        const Candidate& d = candidates_of_round_[std::uint32_t(group_keys_[g])];
        if (conflicts(d.x, d.y, d.r)) continue;
        accept(d.x, d.y, d.r);
        if (mark_blocked) mark_blocked_cells(d.x, d.y, d.r);
      }
    }
  }

  /// The plain sequential process over the round's candidates, for tests (see MpsOptions).
  void settle_in_draw_order(bool mark_blocked) {
    settled_.resize(candidates_of_round_.size());
    for (std::size_t c = 0; c < settled_.size(); ++c) settled_[c] = c;
    std::sort(settled_.begin(), settled_.end(), [&](std::size_t a, std::size_t b) {
      return (candidates_of_round_[a].time & ~kClustered) <
             (candidates_of_round_[b].time & ~kClustered);
    });
    for (std::size_t c : settled_) {
      const Candidate& d = candidates_of_round_[c];
      if (conflicts(d.x, d.y, d.r)) continue;
      accept(d.x, d.y, d.r);
      if (mark_blocked) mark_blocked_cells(d.x, d.y, d.r);
    }
  }

  /// Flags the candidates of the round that conflict with another one; returns how many. The
  /// candidates are sorted by cell, so for each row offset the cells to look at move forward.
  std::size_t mark_clustered() {
    auto& c = candidates_of_round_;
    const std::size_t n = c.size();
    const std::int64_t reach = reach_cells_, columns = columns_;
    window_starts_.assign(std::size_t(2 * reach + 1), 0);
    group_.resize(n);
    for (std::size_t a = 0; a < n; ++a) group_[a] = std::uint32_t(a);
    std::size_t marked = 0;
    for (std::size_t a = 0; a < n; ++a) {
      const std::int64_t key = c[a].cell;
      const std::int64_t row = key / columns;
      // A conflict is closer than min(r_a, r_b) <= r_a: rows beyond a's own reach cannot
      // hold one (their window starts catch up when a later candidate needs them).
      const std::int64_t own =
          kConstant ? reach : std::min(reach, std::int64_t(std::ceil(c[a].r * inverse_cell_)) + 1);
      for (std::int64_t d = -own; d <= own; ++d) {
        if (row + d < 0 || row + d >= rows_) continue;
        const std::int64_t lo = key + d * columns - reach, hi = key + d * columns + reach;
        std::size_t& b = window_starts_[std::size_t(d + reach)];
        while (b < n && std::int64_t(c[b].cell) < lo) ++b;
        for (std::size_t k = std::max(b, a + 1); k < n && std::int64_t(c[k].cell) <= hi; ++k) {
          const double dx = c[k].x - c[a].x, dy = c[k].y - c[a].y;
          const double m = std::min(c[a].r, c[k].r);
          if (dx * dx + dy * dy < m * m) {
            marked += !(c[a].time & kClustered) + !(c[k].time & kClustered);
            c[a].time |= kClustered;
            c[k].time |= kClustered;
            join_groups(std::uint32_t(a), std::uint32_t(k));
          }
        }
      }
    }
    return marked;
  }

  // Union-find over the round's candidates; a group is named by its first candidate.
  std::uint32_t find_group(std::uint32_t a) {
    while (group_[a] != a) a = group_[a] = group_[group_[a]];
    return a;
  }
  void join_groups(std::uint32_t a, std::uint32_t b) {
    a = find_group(a), b = find_group(b);
    if (a != b) group_[std::max(a, b)] = std::min(a, b);
  }

  /// Dart throwing into the background grid's cells.
  void first_pass() {
    // Every cell that the fixed samples left open (with none, every cell).
    detail::HugeVector<std::uint32_t> active;
    if (options_.fixed.empty()) {
      active.resize(cell_count_);
      for (std::size_t k = 0; k < active.size(); ++k) active[k] = static_cast<std::uint32_t>(k);
    } else {
      for (std::size_t k = 0; k < cell_count_; ++k) {
        if (is_open(k)) active.push_back(static_cast<std::uint32_t>(k));
      }
    }
    const std::uint64_t darts =
        static_cast<std::uint64_t>(options_.darts_per_square * double(active.size())) + 1;
    round_fraction_ = 1.0 / 32;
    throw_darts(active, darts, cell_, true);
    // The survivors in row-major order.
    release(active);
    std::size_t live = 0;
    for (std::size_t k = 0; k < cell_count_; ++k) live += is_open(k);
    squares_.reserve(live);
    for (std::size_t k = 0; k < cell_count_; ++k) {
      if (is_open(k)) squares_.push_back({std::uint32_t(k), 0, 0});
    }
  }

  /// Split every square into four, drop children outside the domain or inside one disk, then
  /// throw darts into the survivors; repeat until no square is left.
  template <class Square>
  void refine(detail::HugeVector<Square>& squares, detail::HugeVector<Square>& children,
              int level) {
    const double side = std::ldexp(cell_, -level), half = side / 2;
    // The surviving children of each square as 4 bits, then exactly as many children: the
    // lists are the sampler's largest arrays after the grid. The two lists keep their
    // capacity from level to level (they shrink), so a level faults in no fresh pages for
    // them (the kernel's zeroing of those pages was a tenth of the time at 4M points).
    // The last level's round scratch would sit beside both lists, the peak of the sampler.
    release_round_scratch();
    detail::HugeVector<std::uint8_t> survivors(squares.size());
    // Each square's mask depends on the grid alone (read, not written, here): chunks of
    // squares go to the threads, and the masks are the same whatever the thread count.
    const std::size_t count = parallel_sum(squares.size(), [&](std::size_t begin, std::size_t end) {
      std::vector<std::size_t> candidates;
      std::size_t n = 0;
      for (std::size_t k = begin; k < end; ++k) {
        const Square& q = squares[k];
        const auto [x, y] = origin(q, side);
        double rmin_here = rmin_;
        if constexpr (!kConstant) rmin_here = range_of(clipped_box(x, y, side)).min;
        gather_candidates(x, y, side, rmin_here, candidates);
        unsigned mask = 0;
        for (int c = 0; c < 4; ++c) {
          const auto [x0, y0] = origin(child(q, c, half), half);
          if (x0 >= domain_.width || y0 >= domain_.height) continue;
          const double x1 = std::min(x0 + half, domain_.width);
          const double y1 = std::min(y0 + half, domain_.height);
          if (!blocked_by_candidate(x0, y0, x1, y1, rmin_here, candidates)) mask |= 1u << c;
        }
        survivors[k] = std::uint8_t(mask);
        n += (0x4332322132212110ull >> (4 * mask)) & 0xF;  // popcount of 4 bits, inline
      }
      return n;
    });
    // Each child written in place and kept by advancing over it, without a branch: after
    // the last kept child, the dropped ones land in one spare slot past the end.
    children.resize(count + 1);
    std::size_t at = 0;
    for (std::size_t k = 0; k < squares.size(); ++k) {
      for (int c = 0; c < 4; ++c) {
        children[at] = child(squares[k], c, half);
        at += survivors[k] >> c & 1;
      }
    }
    children.resize(count);
    release(survivors);
    squares.swap(children);
    // The old list's buffer takes the next level's children, which are fewer than these
    // squares once the lists shrink; while they still grow (level 0) it would only idle.
    if (children.capacity() < squares.size()) release(children);
    const std::uint64_t darts =
        static_cast<std::uint64_t>(options_.darts_per_square * double(squares.size())) + 1;
    throw_darts(squares, darts, half, false);
  }

  void refine_passes() {
    detail::HugeVector<CompactSquare> compact_children;
    int level = 0;
    for (; !squares_.empty() && level < kCompactLevels; ++level) {
      refine(squares_, compact_children, level);
    }
    release(compact_children);
    if (squares_.empty()) return;
    detail::HugeVector<DeepSquare> deep, deep_children;
    const double side = std::ldexp(cell_, -level);
    for (const CompactSquare& q : squares_) {
      const auto [x, y] = origin(q, side);
      deep.push_back({x, y, q.cell});
    }
    release(squares_);
    for (; !deep.empty(); ++level) {
      if (level >= 60) {
        throw std::logic_error("maximal_poisson_disk_sample: refinement did not terminate (" +
                               std::to_string(deep.size()) + " squares left)");
      }
      refine(deep, deep_children, level);
    }
  }

  const SizingField& field_;
  const GridSizing* grid_;  // the field, when it is one
  const MpsOptions& options_;
  Domain domain_;
  double rmin_, rmax_;
  double cell_;  // background grid cell side: rmin / sqrt(2), so a cell holds one sample
  double inverse_cell_;
  int columns_ = 0, rows_ = 0;
  int reach_cells_ = 0;
  Rng rng_;
  std::size_t cell_count_ = 0;
  // Constant fields: row-major cells, each a sample, empty_cell or covered_cell in x.
  detail::HugeVector<Cell> cells_;
  // Variable fields: row-major cells, each kOpen, kCovered or its sample's index in samples_
  // (where the two markers' entries come first, then the fixed samples, then the new ones);
  // per block of block_side^2 cells, its samples, in a list as long as the block can hold
  // (see init_blocks).
  static constexpr std::uint32_t kOpen = 0, kCovered = 1, kFirstSample = 2;
  detail::HugeVector<std::uint32_t> slot_;
  detail::HugeVector<Sample> samples_;
  std::vector<std::pair<int, int>> field_columns_, field_rows_;  // see grid_cell_spans
  static constexpr int block_side = 8;
  int block_columns_ = 0;
  std::vector<std::uint32_t> block_start_;  // per block, then the end
  std::vector<std::uint8_t> block_count_;
  detail::HugeVector<std::uint32_t> block_entries_;
  detail::HugeVector<CompactSquare> squares_;
  // Scratch of throw_darts.
  detail::HugeVector<std::uint64_t> keys_, scratch_keys_;
  detail::HugeVector<Candidate> candidates_of_round_;
  std::vector<std::vector<Candidate>> chunk_candidates_;  // per chunk of a parallel round
  std::vector<std::size_t> settled_;
  std::vector<std::size_t> window_starts_;
  detail::HugeVector<std::uint32_t> group_;
  detail::HugeVector<std::uint64_t> group_keys_;
  double round_fraction_ = 1.0 / 32;  // darts of a round per live entry
  std::size_t dead_since_compaction_ = 0;
  std::size_t count_ = 0;                 // samples accepted (the fixed ones not counted)
  std::vector<std::size_t> fixed_cells_;  // constant fields: the fixed samples' cells, sorted
  double expected_ = 1;
};

/// The preconditions of MpsOptions::fixed.
void check_fixed(std::span<const Sample> fixed, const Domain& domain, double rmin) {
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    const Sample& f = fixed[k];
    const std::string which = "fixed sample " + std::to_string(k);
    if (!(std::isfinite(f.x) && std::isfinite(f.y) && domain.contains(f.x, f.y))) {
      throw InvalidArgument(which + " (" + std::to_string(f.x) + ", " + std::to_string(f.y) +
                            ") is outside the domain");
    }
    if (!(std::isfinite(f.r) && f.r >= rmin)) {
      throw InvalidArgument(which + " has radius " + std::to_string(f.r) +
                            ", below the field's smallest radius " + std::to_string(rmin));
    }
  }
  const auto conflicts = find_conflicts(fixed);
  if (!conflicts.empty()) {
    const auto [i, j] = conflicts.front();
    throw InvalidArgument("fixed samples " + std::to_string(i) + " and " + std::to_string(j) +
                          " conflict: closer than the smaller of their radii (" +
                          std::to_string(conflicts.size()) + " such pairs)");
  }
}

}  // namespace

std::vector<Sample> maximal_poisson_disk_sample(const SizingField& field,
                                                const MpsOptions& options) {
  const Domain domain = field.domain();
  if (!(std::isfinite(domain.width) && domain.width > 0 && std::isfinite(domain.height) &&
        domain.height > 0)) {
    throw InvalidArgument("domain width and height must be finite and positive");
  }
  const RadiusRange range = field.global_range();
  if (!(std::isfinite(range.min) && range.min > 0 && std::isfinite(range.max))) {
    throw InvalidArgument("sizing radii must be finite and positive");
  }
  if (!(options.darts_per_square > 0) || !std::isfinite(options.darts_per_square)) {
    throw InvalidArgument("darts per square must be finite and positive");
  }
  const double estimate = estimate_sample_count(field);
  if (options.max_points > 0 && estimate > options.max_points) {
    char message[200];
    std::snprintf(message, sizeof message,
                  "this request makes about %.3g points, more than the limit of %.3g", estimate,
                  options.max_points);
    throw InvalidArgument(message);
  }
  check_fixed(options.fixed, domain, range.min);
  if (range.min == range.max) return Sampler<true>(field, options).run();
  return Sampler<false>(field, options).run();
}

}  // namespace stipple
