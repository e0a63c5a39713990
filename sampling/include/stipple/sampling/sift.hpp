#pragma once
// Sifting (Ebeida et al., "Sifted Disks", Eurographics 2013): replace pairs of neighboring
// samples by one random sample while the set stays conflict-free and maximal, until no pair
// can be replaced.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "stipple/sampling/sizing_field.hpp"
#include "stipple/sampling/types.hpp"

namespace stipple {

/// In which order candidate pairs are tried (it changes the final density; bench/ measures).
enum class PairOrder {
  shortest_first,  // shortest regular-triangulation edges first
  random,          // a random permutation of the edges
  sweep,           // edges in the order of their midpoints' x
};

struct SiftOptions {
  std::uint64_t seed = 1;
  PairOrder order = PairOrder::random;
  ProgressCallback progress;
};

struct SiftStats {
  std::size_t points_in = 0;
  std::size_t points_out = 0;
  std::size_t pairs_tried = 0;
  std::size_t pairs_replaced = 0;
  std::size_t hidden_dropped = 0;  // redundant samples (empty power cell) dropped outright
  std::size_t passes = 0;
};

/// Sifts `samples` over `field.domain()`.
/// Preconditions: the samples lie in the domain, are conflict-free and cover it (callers that
/// accept foreign input check first with checks.hpp); r_i is the sample's own radius.
/// Guarantees (tests/sampling/sift_test.cpp): the output is conflict-free and maximal, lies in
/// the domain, has no more points than the input, every new point o has r = field.radius(o),
/// and the same input, field and options give the same output.
std::vector<Sample> sift(std::span<const Sample> samples, const SizingField& field,
                         const SiftOptions& options = {}, SiftStats* stats = nullptr);

}  // namespace stipple
