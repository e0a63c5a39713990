#pragma once
// What the three sifters (sift.cpp: the CGAL triangulation, sift_grid.cpp: constant radius,
// sift_blocks.cpp: variable radii) have in common: their vocabulary (indices, points, the
// outcome of a pair), the input's validation and the entry points sift() picks from. The
// shared algorithm lives in sift_geometry.hpp, sift_corners.hpp, sift_search.hpp and
// sift_passes.hpp; the tolerances in sift_tolerances.hpp. Internal to the sampling library.

#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "sift_tolerances.hpp"
#include "stipple/sampling/check.hpp"
#include "stipple/sampling/sift.hpp"

namespace stipple::sift_detail {

constexpr std::uint32_t kNoIndex = std::numeric_limits<std::uint32_t>::max();

// The tolerances, named and ordered in one place (sift_tolerances.hpp).
using namespace tol;

struct Vec {
  double x = 0, y = 0;
};

enum class Outcome { kept, replaced, removed };

// For SiftOptions::validate_triangulation: whether holds(i) for every live sample i of the
// first `size` (alive[i] nonzero), with the number of live samples in `live`.
template <class Alive, class Holds>
bool every_live(std::size_t size, const Alive& alive, std::size_t& live, Holds&& holds) {
  live = 0;
  for (std::size_t i = 0; i < size; ++i) {
    if (!alive[i]) continue;
    ++live;
    if (!holds(i)) return false;
  }
  return true;
}

inline void validate(std::span<const Sample> samples, const Domain& domain) {
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    if (!(std::isfinite(s.r) && s.r > 0)) {
      throw InvalidArgument("sift: sample " + std::to_string(i) +
                            " has a radius that is not finite and > 0");
    }
    if (!(std::isfinite(s.x) && std::isfinite(s.y) && domain.contains(s.x, s.y))) {
      throw InvalidArgument("sift: sample " + std::to_string(i) + " lies outside the domain");
    }
  }
  if (samples.size() >= kNoIndex / 2) throw InvalidArgument("sift: too many samples");
}

// Sifts constant-radius samples on a grid (sift_grid.cpp); false, with `samples` untouched,
// when the grid does not fit them (too sparse for its size, or two samples in one cell).
bool sift_on_grid(std::span<const Sample> samples, double r, Domain domain,
                  const SiftOptions& options, std::vector<Sample>& out, SiftStats& stats);

// Sifts samples of any radii on per-block lists (sift_blocks.cpp); false when the radii span
// too wide a range for one block size.
bool sift_on_blocks(std::span<const Sample> samples, const SizingField& field,
                    const SiftOptions& options, std::vector<Sample>& out, SiftStats& stats);

}  // namespace stipple::sift_detail
