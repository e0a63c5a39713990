#include "stipple/sampling/sizing_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace stipple {

namespace {

bool positive_finite(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

ConstantSizing::ConstantSizing(Domain domain, double r) : domain_(domain), r_(r) {
  if (!positive_finite(domain.width) || !positive_finite(domain.height)) {
    throw InvalidArgument("domain width and height must be finite and positive");
  }
  if (!positive_finite(r)) throw InvalidArgument("radius must be finite and positive");
}

GridSizing::GridSizing(int columns, int rows, double cell_width, double cell_height,
                       std::vector<float> radii)
    : columns_(columns), rows_(rows), cell_width_(cell_width), cell_height_(cell_height) {
  if (columns <= 0 || rows <= 0) throw InvalidArgument("sizing grid must have cells");
  if (!positive_finite(cell_width) || !positive_finite(cell_height)) {
    throw InvalidArgument("sizing grid cells must have a finite positive size");
  }
  if (radii.size() != std::size_t(columns) * std::size_t(rows)) {
    throw InvalidArgument("sizing grid has " + std::to_string(radii.size()) +
                          " radii for " + std::to_string(columns) + " x " +
                          std::to_string(rows) + " cells");
  }
  // A power of two has an exact inverse.
  const auto exact_inverse = [](double v) {
    int exponent = 0;
    return std::frexp(v, &exponent) == 0.5 ? 1 / v : 0.0;
  };
  inverse_width_ = exact_inverse(cell_width);
  inverse_height_ = exact_inverse(cell_height);
  const double cell_area = cell_width * cell_height;
  for (float r : radii) {
    if (!positive_finite(r)) throw InvalidArgument("sizing radius must be finite and positive");
    inverse_square_integral_ += cell_area / (double(r) * double(r));
  }
  levels_.push_back({columns, rows});
  min_levels_.push_back(radii);
  max_levels_.push_back(std::move(radii));
  // Level k+1 cell (i, j) covers level k cells (2i..2i+1, 2j..2j+1).
  while (levels_.back().columns > 1 || levels_.back().rows > 1) {
    const Level fine = levels_.back();
    const Level coarse{(fine.columns + 1) / 2, (fine.rows + 1) / 2};
    const auto& fmin = min_levels_.back();
    const auto& fmax = max_levels_.back();
    std::vector<float> cmin(std::size_t(coarse.columns) * coarse.rows);
    std::vector<float> cmax(cmin.size());
    for (int j = 0; j < coarse.rows; ++j) {
      for (int i = 0; i < coarse.columns; ++i) {
        float lo = std::numeric_limits<float>::infinity();
        float hi = 0;
        for (int dj = 0; dj < 2; ++dj) {
          for (int di = 0; di < 2; ++di) {
            const int fi = 2 * i + di, fj = 2 * j + dj;
            if (fi >= fine.columns || fj >= fine.rows) continue;
            const std::size_t k = std::size_t(fj) * fine.columns + fi;
            lo = std::min(lo, fmin[k]);
            hi = std::max(hi, fmax[k]);
          }
        }
        cmin[std::size_t(j) * coarse.columns + i] = lo;
        cmax[std::size_t(j) * coarse.columns + i] = hi;
      }
    }
    levels_.push_back(coarse);
    min_levels_.push_back(std::move(cmin));
    max_levels_.push_back(std::move(cmax));
  }
}

RadiusRange GridSizing::global_range() const {
  return {min_levels_.back()[0], max_levels_.back()[0]};
}

RadiusRange GridSizing::large_range(int i0, int i1, int j0, int j1) const {
  RadiusRange out{std::numeric_limits<double>::infinity(), 0};
  // Start at the finest level whose nodes meet the box in at most 2 x 2 of them.
  int level = 0;
  while ((i1 >> level) - (i0 >> level) > 1 || (j1 >> level) - (j0 >> level) > 1) ++level;
  for (int j = j0 >> level; j <= j1 >> level; ++j) {
    for (int i = i0 >> level; i <= i1 >> level; ++i) {
      range_recursive(level, i, j, i0, i1, j0, j1, out);
    }
  }
  return out;
}

void GridSizing::range_recursive(int level, int i, int j, int i0, int i1, int j0, int j1,
                                 RadiusRange& out) const {
  // Node (level, i, j) covers base cells [i << level, ((i + 1) << level) - 1] (same for j).
  const int lo_i = i << level, hi_i = ((i + 1) << level) - 1;
  const int lo_j = j << level, hi_j = ((j + 1) << level) - 1;
  if (hi_i < i0 || lo_i > i1 || hi_j < j0 || lo_j > j1) return;
  const std::size_t k = std::size_t(j) * levels_[level].columns + i;
  if (level == 0 || (lo_i >= i0 && hi_i <= i1 && lo_j >= j0 && hi_j <= j1)) {
    out.min = std::min(out.min, double(min_levels_[level][k]));
    out.max = std::max(out.max, double(max_levels_[level][k]));
    return;
  }
  // Skip the work when this node cannot change the answer.
  if (min_levels_[level][k] >= out.min && max_levels_[level][k] <= out.max) return;
  const Level& fine = levels_[level - 1];
  for (int dj = 0; dj < 2; ++dj) {
    for (int di = 0; di < 2; ++di) {
      const int fi = 2 * i + di, fj = 2 * j + dj;
      if (fi < fine.columns && fj < fine.rows) {
        range_recursive(level - 1, fi, fj, i0, i1, j0, j1, out);
      }
    }
  }
}

}  // namespace stipple
