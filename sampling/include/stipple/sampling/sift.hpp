#pragma once
// Sifting (Ebeida et al., "Sifted Disks", Eurographics 2013): replace pairs of neighboring
// samples by one random sample while the set stays conflict-free and maximal, until no pair
// can be replaced.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "stipple/sampling/sizing_field.hpp"
#include "stipple/sampling/types.hpp"

namespace stipple {

/// In which order candidate pairs are tried (it changes the final density; bench/ measures).
enum class PairOrder {
  shortest_first,  // shortest regular-triangulation edges first
  random,          // a random permutation of the edges
  sweep,           // edges in the order of their midpoints' x, within strips 32 r_max high
                   // taken bottom to top (the same density as one sweep, cache-friendly);
                   // the grid and block paths sweep their cells the same way, trying each
                   // sample met with its partners as they come
};

/// Where, inside the region of valid replacements, the new point o is drawn.
enum class Placement {
  uniform,   // the first valid dart of the flat quadtree: uniform over the valid region (paper)
  max_slack  // of up to 4 valid darts, the one whose disk covers the void corners deepest
};

/// Which of the implementations sifted (see sift()).
enum class SiftMethod {
  grid,          // constant radius: a background grid, one sample per cell
  blocks,        // any radii: per-block sample lists, no triangulation
  triangulation  // fallback: a CGAL regular triangulation
};

struct SiftOptions {
  std::uint64_t seed = 1;
  PairOrder order = PairOrder::sweep;  // the densest in bench_sift's table, spectrum as good
  Placement placement = Placement::uniform;
  /// Runs a validity check of the final neighbour structure (linear time) and stores the answer
  /// in SiftStats::triangulation_valid: CGAL's check of the regular triangulation, or, for
  /// constant-radius input (sifted on a grid, without a triangulation), a check that every
  /// surviving sample sits alone in its own grid cell; on the block path, that every survivor
  /// is listed once in its block and each block's radius bound holds. For tests.
  bool validate_triangulation = false;
  /// For tests: false makes the grid path judge every pair in full, without the early
  /// rejections from cached corners of the samples' voids. Those are exact (they only reject
  /// pairs the full test rejects before drawing a random number), so the output is the same.
  bool early_rejections = true;
  /// For tests: the implementation that must sift (empty: sift() picks, see below), so that
  /// the paths can be compared on one input. Throws InvalidArgument when the forced path
  /// cannot take the input (grid: not one constant radius, or two samples in one grid cell;
  /// blocks: radii spanning more than a factor of 64).
  std::optional<SiftMethod> force_method;
  ProgressCallback progress;
};

struct SiftStats {
  std::size_t points_in = 0;
  std::size_t points_out = 0;
  std::size_t pairs_tried = 0;
  std::size_t pairs_replaced = 0;
  std::size_t hidden_dropped = 0;  // redundant samples (empty power cell) dropped outright
  std::size_t pairs_removed = 0;   // pairs whose void was empty: removed, nothing inserted
  std::size_t passes = 0;
  std::size_t regions = 1;           // most strips a pass of the block path cut the input into
  bool triangulation_valid = false;  // only computed with SiftOptions::validate_triangulation
  // The grid path's accelerators (sift_private_corners.hpp), for measuring them: lookups of
  // the private-corner cache and how many found the sample's corners there; lookups of the
  // remembered neighbour lists and how many found them (the others scanned the grid).
  std::size_t corner_cache_lookups = 0, corner_cache_hits = 0;
  std::size_t neighbour_list_lookups = 0, neighbour_list_hits = 0;
  SiftMethod method = SiftMethod::triangulation;
  // The pairs' lists of N (sift_near.hpp), grid and block paths: gathers into them, and how
  // many overflowed the list's capacity (and gathered again into a larger one), its strips'
  // included.
  std::size_t near_list_gathers = 0, near_list_overflows = 0;
};

/// Sifts `samples` over `field.domain()`.
/// When the field is constant and every sample has its radius, sifting runs on a background
/// grid (no triangulation; about 100 bytes per point); otherwise, when the radii (the input's
/// and the field's) span at most a factor of 64 (block side max(2 r_min, r_max / 4) <=
/// 16 r_min), on per-block sample lists (no triangulation either: SiftMethod::blocks);
/// otherwise on a CGAL regular triangulation. All judge a pair exactly (see sift.cpp);
/// SiftStats::method tells which ran.
/// Preconditions: the samples lie in the domain, are conflict-free and cover it (callers that
/// accept foreign input check first with checks.hpp); r_i is the sample's own radius.
/// Throws InvalidArgument for a sample outside the domain or a radius that is not finite > 0.
/// Guarantees (tests/sampling/sift_test.cpp):
///  - every replacement o satisfies |x_i - o| >= r_i for every remaining x_i (paper eq. 2a),
///    so no conflict is created, and its disk r(o) = field.radius(o) strictly covers the whole
///    void left by the pair, including its parts on the domain border (eq. 2b): a maximal
///    input stays maximal and a conflict-free one stays conflict-free;
///  - the output lies in the closed domain and has no more points than the input; input
///    samples whose power cell is empty (hidden, redundant) are dropped (on the block path:
///    samples whose power cell misses their own disk, found at the start and whenever a new
///    disk covers a sample's centre; counted in SiftStats::hidden_dropped);
///  - the output lists the surviving input samples in their input order, then the new points
///    in the order they were made; the same input, field and options give the same output,
///    whatever the number of threads (the block path cuts an input of more than a few
///    thousand samples into strips where the input alone decides, and sweeps every other
///    strip side by side, see sift_blocks.cpp).
std::vector<Sample> sift(std::span<const Sample> samples, const SizingField& field,
                         const SiftOptions& options = {}, SiftStats* stats = nullptr);

}  // namespace stipple
