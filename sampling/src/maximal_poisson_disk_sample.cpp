#include "stipple/sampling/maximal_poisson_disk_sample.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <utility>
#include <limits>
#include <stdexcept>
#include <string>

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

/// A square of the flat quadtree, by its top-left corner (the side is the pass's).
struct Square {
  double x, y;
};

/// kConstant: the field has one radius, so no radius is stored or looked up per sample.
template <bool kConstant>
class Sampler {
 public:
  Sampler(const SizingField& field, const MpsOptions& options)
      : field_(field),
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
    cells_.assign(std::size_t(columns_) * rows_, Cell{empty_cell, 0});
    if constexpr (!kConstant) {
      radii_.assign(cells_.size(), 0);
      block_columns_ = (columns_ + block_side - 1) / block_side;
      const std::size_t blocks =
          std::size_t(block_columns_) * std::size_t((rows_ + block_side - 1) / block_side);
      block_count_.assign(blocks, 0);
      block_entries_.resize(blocks * block_side * block_side);
      // The smallest radius over each cell, for the "nothing can be added here" test.
      cell_min_radius_.resize(cells_.size());
      for (int j = 0; j < rows_; ++j) {
        for (int i = 0; i < columns_; ++i) {
          cell_min_radius_[std::size_t(j) * columns_ + i] =
              field_.radius_range(clipped_box(i * cell_, j * cell_, cell_)).min;
        }
      }
    }
    expected_ = std::max(1.0, estimate_sample_count(field));
  }

  std::vector<Sample> run() {
    first_pass();
    refine_passes();
    // Row-major cell order: deterministic and spatially coherent for whatever comes next.
    std::vector<Sample> out;
    out.reserve(count_);
    for (std::size_t k = 0; k < cells_.size(); ++k) {
      if (std::isfinite(cells_[k].x)) out.push_back({cells_[k].x, cells_[k].y, radius_of(k)});
    }
    if (options_.progress) options_.progress(1.0);
    return out;
  }

 private:
  double radius_of(std::size_t cell) const {
    if constexpr (kConstant) {
      return rmin_;
    } else {
      return radii_[cell];
    }
  }
  double radius_at(double x, double y) const {
    if constexpr (kConstant) {
      return rmin_;
    } else {
      return field_.radius(x, y);
    }
  }
  // Cell index of a coordinate, clamped to the grid.
  int column_of(double x) const {
    const double c = std::floor(x * inverse_cell_);
    return c < 0 ? 0 : (c >= columns_ ? columns_ - 1 : static_cast<int>(c));
  }
  int row_of(double y) const {
    const double c = std::floor(y * inverse_cell_);
    return c < 0 ? 0 : (c >= rows_ ? rows_ - 1 : static_cast<int>(c));
  }

  Box clipped_box(double x0, double y0, double side) const {
    return {x0, y0, std::min(x0 + side, domain_.width), std::min(y0 + side, domain_.height)};
  }

  /// Calls f(cell index) for every sample in the cells that the square of half-side `reach`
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
          if (std::isfinite(cells_[row + i].x) && f(row + i)) return true;
        }
      }
      return false;
    }
    for (int bj = j0 / block_side; bj <= j1 / block_side; ++bj) {
      for (int bi = i0 / block_side; bi <= i1 / block_side; ++bi) {
        const std::size_t block = std::size_t(bj) * block_columns_ + bi;
        const std::uint32_t* entries = &block_entries_[block * block_side * block_side];
        for (unsigned k = 0; k < block_count_[block]; ++k) {
          if (f(entries[k])) return true;
        }
      }
    }
    return false;
  }

  /// True when (x, y) with radius r conflicts with an existing sample (smaller-disk
  /// criterion: |x - s| < min(r, r_s) <= r, so only samples within r matter).
  bool conflicts(double x, double y, double r) const {
    if constexpr (kConstant) {
      // The hot loop of the uniform case, branch-free over empty cells.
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
    } else {
      return any_sample_near(x, y, r, [&](std::size_t k) {
        const Cell& c = cells_[k];
        const double dx = c.x - x, dy = c.y - y;
        const double m = std::min(r, radii_[k]);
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
  void gather_candidates(double x0, double y0, double side, double rmin_here) {
    candidates_.clear();
    const double cx = std::min(x0 + side / 2, domain_.width);
    const double cy = std::min(y0 + side / 2, domain_.height);
    any_sample_near(cx, cy, rmin_here, [&](std::size_t k) {
      const Cell& c = cells_[k];
      const double dx = c.x - cx, dy = c.y - cy;
      const double m = std::min(radius_of(k), rmin_here);
      if (dx * dx + dy * dy < m * m) candidates_.push_back(k);
      return false;
    });
  }

  /// True when one of candidates_ makes the box [x0, x1] x [y0, y1] unacceptable (see
  /// gather_candidates); rmin_here is a lower bound of r over the box.
  bool blocked_by_candidate(double x0, double y0, double x1, double y1,
                            double rmin_here) const {
    for (std::size_t k : candidates_) {
      const Cell& c = cells_[k];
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
        Cell& c = cells_[row + i];
        if (c.x != empty_cell) continue;
        const double cx0 = i * cell_, cx1 = std::min(cx0 + cell_, domain_.width);
        const double dx = std::max(std::abs(x - cx0), std::abs(x - cx1));
        double m = r;
        if constexpr (!kConstant) m = std::min(r, cell_min_radius_[row + i]);
        if (dx * dx + dy * dy < m * m) c.x = covered_cell;
      }
    }
  }

  void accept(double x, double y, double r) {
    const std::size_t cell = std::size_t(row_of(y)) * columns_ + column_of(x);
    // Two points of one cell are closer than its diagonal rmin: the conflict test has
    // already rejected a second sample in a cell.
    if (std::isfinite(cells_[cell].x)) {
      throw std::logic_error("maximal_poisson_disk_sample: two samples in one cell");
    }
    cells_[cell] = {x, y};
    if constexpr (!kConstant) {
      radii_[cell] = r;
      const std::size_t column = cell % std::size_t(columns_), row = cell / std::size_t(columns_);
      const std::size_t block = (row / block_side) * block_columns_ + column / block_side;
      block_entries_[block * block_side * block_side + block_count_[block]++] =
          static_cast<std::uint32_t>(cell);
    }
    ++count_;
    if ((count_ & 0xFFFF) == 0 && options_.progress) {
      options_.progress(std::min(0.99, 0.95 * double(count_) / expected_));
    }
  }

    /// Fetches the cache lines a conflict test at (x, y) reads, ahead of time.
  void prefetch_around(double x, double y) const {
    const int i = column_of(x - rmax_);
    const int j0 = row_of(y - rmax_), j1 = row_of(y + rmax_);
    for (int j = j0; j <= j1; ++j) __builtin_prefetch(&cells_[std::size_t(j) * columns_ + i]);
  }

  /// A dart of a batch: where it lands and which list entry it was drawn from.
  struct Dart {
    std::size_t entry;
    double x, y;
  };

  /// Throws `darts` darts, each into a uniformly chosen entry of `list` (cells or squares of
  /// side `side`), and removes the entries that got a sample or are known to be covered.
  /// Darts go in batches drawn from the list as it stands at the batch's start, so the cells
  /// they test can be prefetched; a dart into an entry that an earlier dart of its batch took
  /// is rejected like any conflicting dart, so the choice stays uniform over the live list.
  template <class Entry, class Origin, class Dead>
  void throw_darts(std::vector<Entry>& list, std::uint64_t darts, double side, Origin origin,
                   Dead dead, bool mark_blocked) {
    constexpr std::size_t batch_size = 64;
    Dart batch[batch_size];
    std::vector<std::size_t> finished;
    while (darts > 0 && !list.empty()) {
      const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(darts, batch_size));
      darts -= n;
      for (std::size_t b = 0; b < n; ++b) {
        const std::size_t k = rng_.below(list.size());
        const auto [x0, y0] = origin(list[k]);
        const double x = x0 + rng_.uniform() * (std::min(x0 + side, domain_.width) - x0);
        const double y = y0 + rng_.uniform() * (std::min(y0 + side, domain_.height) - y0);
        batch[b] = {k, x, y};
        prefetch_around(x, y);
      }
      finished.clear();
      for (std::size_t b = 0; b < n; ++b) {
        const Dart& d = batch[b];
        if (dead(list[d.entry])) {
          finished.push_back(d.entry);
          continue;
        }
        const double r = radius_at(d.x, d.y);
        if (conflicts(d.x, d.y, r)) continue;
        accept(d.x, d.y, r);
        if (mark_blocked) mark_blocked_cells(d.x, d.y, r);
        finished.push_back(d.entry);
      }
      // Swap-remove from the back so that the indices still to remove stay valid.
      std::sort(finished.begin(), finished.end(), std::greater<>());
      finished.erase(std::unique(finished.begin(), finished.end()), finished.end());
      for (std::size_t k : finished) {
        list[k] = list.back();
        list.pop_back();
      }
    }
  }

  /// Dart throwing into the background grid's cells.
  void first_pass() {
    std::vector<std::uint32_t> active(cells_.size());
    for (std::size_t k = 0; k < active.size(); ++k) active[k] = static_cast<std::uint32_t>(k);
    const std::uint64_t darts =
        static_cast<std::uint64_t>(options_.darts_per_square * double(active.size())) + 1;
    throw_darts(
        active, darts, cell_,
        [this](std::uint32_t cell) {
          return std::pair{double(cell % std::uint32_t(columns_)) * cell_,
                           double(cell / std::uint32_t(columns_)) * cell_};
        },
        [this](std::uint32_t cell) { return cells_[cell].x != empty_cell; }, true);
    // The survivors in row-major order, independent of the order of the list.
    std::size_t live = 0;
    for (const Cell& c : cells_) live += c.x == empty_cell;
    active = {};
    squares_.reserve(live);
    for (std::size_t k = 0; k < cells_.size(); ++k) {
      if (cells_[k].x != empty_cell) continue;
      squares_.push_back({double(k % std::size_t(columns_)) * cell_,
                          double(k / std::size_t(columns_)) * cell_});
    }
    side_ = cell_;
  }

  /// Split every square into four, drop children outside the domain or inside one disk, then
  /// throw darts into the survivors; repeat until no square is left.
  void refine_passes() {
    std::vector<Square> children;
    for (int level = 1; !squares_.empty(); ++level) {
      if (level > 60) {
        throw std::logic_error("maximal_poisson_disk_sample: refinement did not terminate (" +
                               std::to_string(squares_.size()) + " squares left)");
      }
      const double half = side_ / 2;
      children.clear();
      for (const Square& q : squares_) {
        double rmin_here = rmin_;
        if constexpr (!kConstant) rmin_here = field_.radius_range(clipped_box(q.x, q.y, side_)).min;
        gather_candidates(q.x, q.y, side_, rmin_here);
        for (int c = 0; c < 4; ++c) {
          const double x0 = q.x + (c & 1) * half, y0 = q.y + (c >> 1) * half;
          if (x0 >= domain_.width || y0 >= domain_.height) continue;
          const double x1 = std::min(x0 + half, domain_.width);
          const double y1 = std::min(y0 + half, domain_.height);
          if (!blocked_by_candidate(x0, y0, x1, y1, rmin_here)) children.push_back({x0, y0});
        }
      }
      squares_.swap(children);
      side_ = half;
      const std::uint64_t darts =
          static_cast<std::uint64_t>(options_.darts_per_square * double(squares_.size())) + 1;
      throw_darts(
          squares_, darts, side_, [](const Square& q) { return std::pair{q.x, q.y}; },
          [](const Square&) { return false; }, false);
    }
  }

  const SizingField& field_;
  const MpsOptions& options_;
  Domain domain_;
  double rmin_, rmax_;
  double cell_;  // background grid cell side: rmin / sqrt(2), so a cell holds one sample
  double inverse_cell_;
  int columns_ = 0, rows_ = 0;
  Rng rng_;
  std::vector<Cell> cells_;     // row-major; a sample, empty_cell or covered_cell in x
  // Variable fields only: per cell, the sample's radius and the field's smallest radius; per
  // block of block_side^2 cells, its samples (a cell holds one, so a block at most that many).
  static constexpr int block_side = 8;
  std::vector<double> radii_;
  std::vector<double> cell_min_radius_;
  int block_columns_ = 0;
  std::vector<std::uint8_t> block_count_;
  std::vector<std::uint32_t> block_entries_;
  std::vector<Square> squares_;
  std::vector<std::size_t> candidates_;  // scratch of gather_candidates
  double side_ = 0;
  std::size_t count_ = 0;
  double expected_ = 1;
};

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
  if (range.min == range.max) return Sampler<true>(field, options).run();
  return Sampler<false>(field, options).run();
}

}  // namespace stipple
