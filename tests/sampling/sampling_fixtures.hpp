#pragma once
// Sizing fields and domains the sampling property tests (and the sifting tests) share.

#include <cmath>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "stipple/sampling/random.hpp"
#include "stipple/sampling/sizing_field.hpp"

namespace stipple::test {

struct FieldCase {
  std::string name;
  std::shared_ptr<SizingField> field;
};

/// GoogleTest prints a case by its name (instead of its bytes).
inline void PrintTo(const FieldCase& c, std::ostream* os) { *os << c.name; }

/// Constant radii over domains of awkward shapes: smaller than r, thin strips, non-integer.
inline std::vector<FieldCase> constant_cases() {
  auto make = [](std::string name, double w, double h, double r) {
    return FieldCase{std::move(name), std::make_shared<ConstantSizing>(Domain{w, h}, r)};
  };
  return {
      make("square_r1", 20, 20, 1),
      make("non_integer", 13.7, 9.31, 0.83),
      make("smaller_than_r", 0.4, 0.3, 1),
      make("barely_larger_than_r", 1.3, 1.1, 1),
      make("thin_strip_h", 40, 0.25, 1),
      make("thin_strip_v", 0.6, 30, 1),
      make("large_radius", 50, 35, 7.5),
      make("tiny_radius", 1, 1, 0.05),
  };
}

/// A grid field from a function of the cell center.
template <class F>
std::shared_ptr<SizingField> grid_field(int columns, int rows, double cell, F&& radius_at) {
  std::vector<float> radii(std::size_t(columns) * rows);
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      radii[std::size_t(j) * columns + i] =
          static_cast<float>(radius_at((i + 0.5) * cell, (j + 0.5) * cell, i, j));
    }
  }
  return std::make_shared<GridSizing>(columns, rows, cell, cell, std::move(radii));
}

/// Variable fields: smooth gradient, a sharp 1-to-10 step, per-pixel random noise, and the
/// paper's r = rmin (1 + 9 g^2) on a synthetic photo-like image.
inline std::vector<FieldCase> variable_cases() {
  const double rmin = std::sqrt(2.0);
  std::vector<FieldCase> cases;
  cases.push_back({"gradient", grid_field(64, 48, 1.0, [&](double x, double, int, int) {
                     return rmin * (1 + 4 * x / 64);
                   })});
  cases.push_back({"step_1_to_10", grid_field(60, 40, 1.0, [&](double x, double, int, int) {
                     return x < 30 ? rmin : 10 * rmin;
                   })});
  Rng noise(99);
  cases.push_back({"pixel_noise", grid_field(50, 50, 1.0, [&](double, double, int, int) {
                     return rmin * (1 + 9 * noise.uniform() * noise.uniform());
                   })});
  cases.push_back({"photo_like", grid_field(80, 60, 1.0, [&](double x, double y, int, int) {
                     const double g =
                         0.5 + 0.5 * std::sin(x / 7) * std::cos(y / 5) * std::exp(-x / 200);
                     return rmin * (1 + 9 * g * g);
                   })});
  cases.push_back({"coarse_cells", grid_field(12, 9, 3.7, [&](double x, double y, int i, int j) {
                     return 0.8 + 0.4 * ((i + j) % 3);
                   })});
  return cases;
}

}  // namespace stipple::test
