#include "stipple/sampling/maximal_poisson_disk_sample.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "stipple/sampling/random.hpp"

namespace stipple {

double estimate_sample_count(const SizingField& field) {
  return 0.70 * field.inverse_square_integral();
}

namespace {

constexpr std::int32_t empty_cell = -1;    // no sample, not known to be covered
constexpr std::int32_t covered_cell = -2;  // no sample, inside one disk

/// One pass of the flat quadtree: squares of side `side`, given by their top-left corners.
struct Square {
  double x, y;
};

class Sampler {
 public:
  Sampler(const SizingField& field, const MpsOptions& options)
      : field_(field),
        options_(options),
        domain_(field.domain()),
        rmin_(field.global_range().min),
        rmax_(field.global_range().max),
        cell_(rmin_ / std::sqrt(2.0)),
        rng_(options.seed) {
    const double nx = std::ceil(domain_.width / cell_);
    const double ny = std::ceil(domain_.height / cell_);
    if (!(nx * ny < double(std::numeric_limits<std::int32_t>::max()))) {
      throw InvalidArgument("the background grid would have " + std::to_string(nx * ny) +
                            " cells; the smallest radius is too small for this domain");
    }
    columns_ = std::max(1, static_cast<int>(nx));
    rows_ = std::max(1, static_cast<int>(ny));
    cells_.assign(std::size_t(columns_) * rows_, empty_cell);
    samples_.reserve(static_cast<std::size_t>(estimate_sample_count(field) * 1.05) + 16);
  }

  std::vector<Sample> run() {
    first_pass();
    refine_passes();
    // Row-major cell order: deterministic and spatially coherent for whatever comes next.
    std::vector<Sample> out;
    out.reserve(samples_.size());
    for (std::int32_t state : cells_) {
      if (state >= 0) out.push_back(samples_[std::size_t(state)]);
    }
    if (options_.progress) options_.progress(1.0);
    return out;
  }

 private:
  // Cell index of a coordinate, clamped to the grid.
  int column_of(double x) const {
    const double c = std::floor(x / cell_);
    return c < 0 ? 0 : (c >= columns_ ? columns_ - 1 : static_cast<int>(c));
  }
  int row_of(double y) const {
    const double c = std::floor(y / cell_);
    return c < 0 ? 0 : (c >= rows_ ? rows_ - 1 : static_cast<int>(c));
  }

  /// True when (x, y) with radius r conflicts with an existing sample (smaller-disk
  /// criterion: |x - s| < min(r, r_s) <= r, so only samples within r matter).
  bool conflicts(double x, double y, double r) const {
    const int i0 = column_of(x - r), i1 = column_of(x + r);
    const int j0 = row_of(y - r), j1 = row_of(y + r);
    for (int j = j0; j <= j1; ++j) {
      const std::int32_t* row = &cells_[std::size_t(j) * columns_];
      for (int i = i0; i <= i1; ++i) {
        const std::int32_t state = row[i];
        if (state < 0) continue;
        const Sample& s = samples_[std::size_t(state)];
        const double dx = s.x - x, dy = s.y - y;
        const double m = std::min(r, s.r);
        if (dx * dx + dy * dy < m * m) return true;
      }
    }
    return false;
  }

  /// True when one disk strictly contains the whole box [x0, x1] x [y0, y1].
  bool covered(double x0, double y0, double x1, double y1) const {
    const double reach = rmax_ == rmin_ ? rmax_
                                        : field_.radius_range({std::max(0.0, x0 - rmax_),
                                                               std::max(0.0, y0 - rmax_),
                                                               std::min(domain_.width, x1 + rmax_),
                                                               std::min(domain_.height,
                                                                        y1 + rmax_)})
                                              .max;
    const int i0 = column_of(x0 - reach), i1 = column_of(x1 + reach);
    const int j0 = row_of(y0 - reach), j1 = row_of(y1 + reach);
    for (int j = j0; j <= j1; ++j) {
      const std::int32_t* row = &cells_[std::size_t(j) * columns_];
      for (int i = i0; i <= i1; ++i) {
        const std::int32_t state = row[i];
        if (state < 0) continue;
        const Sample& s = samples_[std::size_t(state)];
        // The farthest point of the box from s is a corner.
        const double dx = std::max(std::abs(s.x - x0), std::abs(s.x - x1));
        const double dy = std::max(std::abs(s.y - y0), std::abs(s.y - y1));
        if (dx * dx + dy * dy < s.r * s.r) return true;
      }
    }
    return false;
  }

  void accept(double x, double y, double r, int column, int row) {
    const std::size_t cell = std::size_t(row) * columns_ + column;
    assert(cells_[cell] < 0);
    cells_[cell] = static_cast<std::int32_t>(samples_.size());
    samples_.push_back({x, y, r});
  }

  /// Marks the empty cells that the new disk covers entirely, so that darts skip them.
  void mark_covered_cells(const Sample& s) {
    const int i0 = column_of(s.x - s.r), i1 = column_of(s.x + s.r);
    const int j0 = row_of(s.y - s.r), j1 = row_of(s.y + s.r);
    const double r2 = s.r * s.r;
    for (int j = j0; j <= j1; ++j) {
      const double cy0 = j * cell_, cy1 = std::min(cy0 + cell_, domain_.height);
      const double dy = std::max(std::abs(s.y - cy0), std::abs(s.y - cy1));
      if (dy * dy >= r2) continue;
      std::int32_t* row = &cells_[std::size_t(j) * columns_];
      for (int i = i0; i <= i1; ++i) {
        if (row[i] != empty_cell) continue;
        const double cx0 = i * cell_, cx1 = std::min(cx0 + cell_, domain_.width);
        const double dx = std::max(std::abs(s.x - cx0), std::abs(s.x - cx1));
        if (dx * dx + dy * dy < r2) row[i] = covered_cell;
      }
    }
  }

  void report(double done) {
    if (options_.progress) options_.progress(std::min(0.99, done));
  }

  /// Dart throwing into the background grid's cells.
  void first_pass() {
    std::vector<std::uint32_t> active(cells_.size());
    for (std::size_t k = 0; k < active.size(); ++k) active[k] = static_cast<std::uint32_t>(k);
    const double expected = std::max(1.0, estimate_sample_count(field_));
    const std::uint64_t darts =
        static_cast<std::uint64_t>(options_.darts_per_square * double(active.size())) + 1;
    for (std::uint64_t dart = 0; dart < darts && !active.empty(); ++dart) {
      const std::size_t k = rng_.below(active.size());
      const std::uint32_t cell = active[k];
      if (cells_[cell] != empty_cell) {  // covered or taken since it was listed
        active[k] = active.back();
        active.pop_back();
        continue;
      }
      const int column = static_cast<int>(cell % std::uint32_t(columns_));
      const int row = static_cast<int>(cell / std::uint32_t(columns_));
      const double x0 = column * cell_, y0 = row * cell_;
      const double x = x0 + rng_.uniform() * (std::min(x0 + cell_, domain_.width) - x0);
      const double y = y0 + rng_.uniform() * (std::min(y0 + cell_, domain_.height) - y0);
      const double r = field_.radius(x, y);
      if (conflicts(x, y, r)) continue;
      accept(x, y, r, column, row);
      mark_covered_cells(samples_.back());
      active[k] = active.back();
      active.pop_back();
      if ((samples_.size() & 0xFFFF) == 0) report(0.9 * double(samples_.size()) / expected);
    }
    squares_.clear();
    squares_.reserve(active.size());
    for (std::uint32_t cell : active) {
      if (cells_[cell] != empty_cell) continue;
      const int column = static_cast<int>(cell % std::uint32_t(columns_));
      const int row = static_cast<int>(cell / std::uint32_t(columns_));
      squares_.push_back({column * cell_, row * cell_});
    }
    // Keep the pass order independent of the dart history's swaps: row-major.
    std::sort(squares_.begin(), squares_.end(), [](const Square& a, const Square& b) {
      return a.y != b.y ? a.y < b.y : a.x < b.x;
    });
    side_ = cell_;
  }

  /// Split every square into four, drop children outside the domain or inside one disk, then
  /// throw darts into the survivors; repeat until no square is left.
  void refine_passes() {
    std::vector<Square> children;
    const double expected = std::max(1.0, estimate_sample_count(field_));
    for (int level = 1; !squares_.empty(); ++level) {
      if (level > 60) {
        throw std::logic_error("maximal_poisson_disk_sample: refinement did not terminate (" +
                               std::to_string(squares_.size()) + " squares left)");
      }
      const double half = side_ / 2;
      children.clear();
      for (const Square& q : squares_) {
        for (int c = 0; c < 4; ++c) {
          const double x0 = q.x + (c & 1) * half, y0 = q.y + (c >> 1) * half;
          if (x0 >= domain_.width || y0 >= domain_.height) continue;
          const double x1 = std::min(x0 + half, domain_.width);
          const double y1 = std::min(y0 + half, domain_.height);
          if (!covered(x0, y0, x1, y1)) children.push_back({x0, y0});
        }
      }
      squares_.swap(children);
      side_ = half;
      const std::uint64_t darts =
          static_cast<std::uint64_t>(options_.darts_per_square * double(squares_.size())) + 1;
      for (std::uint64_t dart = 0; dart < darts && !squares_.empty(); ++dart) {
        const std::size_t k = rng_.below(squares_.size());
        const Square q = squares_[k];
        const double x = q.x + rng_.uniform() * (std::min(q.x + side_, domain_.width) - q.x);
        const double y = q.y + rng_.uniform() * (std::min(q.y + side_, domain_.height) - q.y);
        const double r = field_.radius(x, y);
        if (conflicts(x, y, r)) continue;
        accept(x, y, r, column_of(x), row_of(y));
        squares_[k] = squares_.back();
        squares_.pop_back();
      }
      report(0.9 * double(samples_.size()) / expected + 0.01 * level);
    }
  }

  const SizingField& field_;
  const MpsOptions& options_;
  Domain domain_;
  double rmin_, rmax_;
  double cell_;  // background grid cell side: rmin / sqrt(2), so a cell holds one sample
  int columns_ = 0, rows_ = 0;
  Rng rng_;
  std::vector<std::int32_t> cells_;  // sample index, empty_cell or covered_cell
  std::vector<Sample> samples_;      // in acceptance order
  std::vector<Square> squares_;
  double side_ = 0;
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
  return Sampler(field, options).run();
}

}  // namespace stipple
