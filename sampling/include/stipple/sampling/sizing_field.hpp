#pragma once
// The sizing field r(x): the disk radius wanted at each point of the domain.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "stipple/sampling/types.hpp"

namespace stipple {

struct RadiusRange {
  double min = 0;
  double max = 0;
};

/// r(x) over a domain. Guarantees of every implementation:
///  - radius(x, y) is finite and > 0 at every point of the closed domain;
///  - radius_range(box) is the exact minimum and maximum of r over box ∩ domain (the sampler
///    discards squares with it, so a loose bound costs speed and a wrong one costs maximality);
///  - global_range() == radius_range(whole domain).
class SizingField {
 public:
  virtual ~SizingField() = default;
  virtual Domain domain() const = 0;
  virtual double radius(double x, double y) const = 0;
  /// Precondition: box intersects the closed domain.
  virtual RadiusRange radius_range(const Box& box) const = 0;
  virtual RadiusRange global_range() const = 0;
  /// The integral of 1 / r^2 over the domain: a sample has about 0.7 times this many points.
  virtual double inverse_square_integral() const = 0;
};

/// The same r everywhere.
class ConstantSizing final : public SizingField {
 public:
  /// Throws InvalidArgument unless the domain sides and r are finite and > 0.
  ConstantSizing(Domain domain, double r);
  Domain domain() const override { return domain_; }
  double radius(double, double) const override { return r_; }
  RadiusRange radius_range(const Box&) const override { return {r_, r_}; }
  RadiusRange global_range() const override { return {r_, r_}; }
  double inverse_square_integral() const override { return domain_.area() / (r_ * r_); }

 private:
  Domain domain_;
  double r_;
};

/// Radii constant per cell of a `columns` x `rows` grid of cells of `cell_width` x
/// `cell_height` (as the paper's per-pixel sizing). The domain is the union of the cells.
/// Cell (i, j) holds the points with i*cw <= x < (i+1)*cw and j*ch <= y < (j+1)*ch; the last
/// column and row also hold the domain's right and bottom border. Range queries are exact, from
/// a min/max pyramid (r has no Lipschitz bound at cell borders, so none is assumed).
class GridSizing final : public SizingField {
 public:
  /// `radii` is row-major, columns * rows values. Throws InvalidArgument on a size mismatch,
  /// non-positive or non-finite sizes, or a radius that is not finite and > 0.
  GridSizing(int columns, int rows, double cell_width, double cell_height,
             std::vector<float> radii);

  Domain domain() const override { return {columns_ * cell_width_, rows_ * cell_height_}; }
  // Inline (the class is final): the samplers call these per dart and per square.
  double radius(double x, double y) const override {
    return min_levels_[0][std::size_t(row_of(y)) * columns_ + column_of(x)];
  }
  RadiusRange radius_range(const Box& box) const override {
    // Cells are half-open on the right and bottom, so a box edge exactly on a cell border
    // touches the cell to its right/bottom: floor() of both ends gives exactly the cells met.
    const int i0 = column_of(box.x0), i1 = column_of(box.x1);
    const int j0 = row_of(box.y0), j1 = row_of(box.y1);
    if ((i1 - i0 + 1) * (j1 - j0 + 1) > 16) return large_range(i0, i1, j0, j1);
    // A small box (the samplers ask about squares of a cell or less): its cells directly.
    RadiusRange out{std::numeric_limits<double>::infinity(), 0};
    const auto& base = min_levels_[0];
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const double r = base[std::size_t(j) * columns_ + i];
        out.min = std::min(out.min, r);
        out.max = std::max(out.max, r);
      }
    }
    return out;
  }
  RadiusRange global_range() const override;
  double inverse_square_integral() const override { return inverse_square_integral_; }

  int columns() const { return columns_; }
  int rows() const { return rows_; }
  double cell_width() const { return cell_width_; }
  double cell_height() const { return cell_height_; }
  float cell_radius(int i, int j) const { return min_levels_[0][std::size_t(j) * columns_ + i]; }
  /// The cell of a coordinate, clamped to the grid: floor(x / cell width), as a product when
  /// the width is a power of two (then x * (1 / w) is x / w exactly, and a division is slow).
  int column_of(double x) const {
    // floor() then clamping, with truncation: the two agree from 0 up, and below 0 is 0.
    const double c = inverse_width_ ? x * inverse_width_ : x / cell_width_;
    if (!(c >= 0)) return 0;
    return c >= columns_ ? columns_ - 1 : static_cast<int>(c);
  }
  int row_of(double y) const {
    const double c = inverse_height_ ? y * inverse_height_ : y / cell_height_;
    if (!(c >= 0)) return 0;
    return c >= rows_ ? rows_ - 1 : static_cast<int>(c);
  }

 private:
  struct Level {
    int columns, rows;
  };
  RadiusRange large_range(int i0, int i1, int j0, int j1) const;
  void range_recursive(int level, int i, int j, int i0, int i1, int j0, int j1,
                       RadiusRange& out) const;

  int columns_, rows_;
  double cell_width_, cell_height_;
  double inverse_width_ = 0, inverse_height_ = 0;  // 1 / size when exact, else 0
  std::vector<Level> levels_;
  std::vector<std::vector<float>> min_levels_, max_levels_;  // [0] is the grid itself
  double inverse_square_integral_ = 0;
};

}  // namespace stipple
