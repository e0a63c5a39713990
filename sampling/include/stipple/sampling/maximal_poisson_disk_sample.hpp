#pragma once
// Variable-radius maximal Poisson-disk sampling (MPS) with the smaller-disk criterion, by the
// flat-quadtree method of Ebeida et al. 2012: a background grid whose cells hold at most one
// sample, dart throwing into active cells, then repeated splitting of the active squares into
// four, dropping the children where one sample leaves nothing acceptable (every point x of the
// child has |x - s| < min(r(x), r_s)), until no square is left. So the output is maximal in
// the criterion's own sense, no sample can be added, which implies that the disks cover the
// domain; in a variable field it also fills the places that a large disk covers but where a
// small-radius sample still fits.
//
// Darts go in rounds drawn from the active list as it stands; each round is processed in the
// list's spatial order, so the grid is read as a stream (linear time per point at any size),
// and the darts that conflict with each other are settled in draw order, group by group. The
// outcome is exactly that of throwing the same darts one after the other (a test compares the
// two bit for bit), so the sample is the unbiased one of the sequential process.

#include <cstdint>
#include <span>
#include <vector>

#include "stipple/sampling/sizing_field.hpp"
#include "stipple/sampling/types.hpp"

namespace stipple {

struct MpsOptions {
  std::uint64_t seed = 1;
  /// Darts thrown per active square in each pass (a speed knob; the output stays maximal).
  double darts_per_square = 1.0;
  /// Refuse (InvalidArgument) when the estimated point count exceeds this; 0 means no limit.
  double max_points = 0;
  /// For tests: settle the darts of each round one by one in the order they were drawn (the
  /// plain sequential process) instead of by spatial groups. The output must not change.
  bool settle_in_draw_order = false;
  /// Samples placed before any dart (e.g. another ink's dots), which the output completes to
  /// a maximal sample: each new sample is conflict-free with them, and their disks count as
  /// covering. They are not part of the output. Preconditions (InvalidArgument otherwise):
  /// inside the closed domain, radii finite and >= field.global_range().min, and no two in
  /// conflict (|x_i - x_j| < min(r_i, r_j)). The span must outlive the call.
  std::span<const Sample> fixed;
  ProgressCallback progress;
};

/// Guarantees, each with its own test in tests/sampling/mps_test.cpp (with options.fixed, in
/// tests/sampling/mps_fixed_test.cpp, for the union of the fixed samples and the output):
///  - conflict-free: |x_i - x_j| >= min(r_i, r_j) for every pair i != j;
///  - maximal: every point of the closed domain lies strictly inside some disk,
///    |p - x_i| < r_i (checked exactly with `uncovered_power_vertices`);
///  - inside: every sample lies in the closed domain;
///  - radii: r_i == field.radius(x_i, y_i) for the output, hence within field.global_range();
///  - reproducible: the output depends only on the field, the seed, darts_per_square and the
///    fixed samples (in their order); with none it is the same as before they existed.
/// The output is in row-major order of the background grid's cells (of side about rmin/√2).
/// Throws InvalidArgument when the estimated count (`estimate_sample_count`) exceeds
/// options.max_points, or when options.fixed breaks its preconditions.
std::vector<Sample> maximal_poisson_disk_sample(const SizingField& field,
                                                const MpsOptions& options = {});

/// About how many points an MPS of the field has (0.7 times the integral of 1/r^2).
double estimate_sample_count(const SizingField& field);

}  // namespace stipple
