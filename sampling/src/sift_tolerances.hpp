#pragma once
// Every tolerance of the sifters, named once, with the order they must keep as static_asserts.
// Internal to the sampling library.
//
// Three kinds, from tightest to loosest:
//  1. Judging margins (relative to r^2): a replacement is accepted only with this much room
//     on each side of every inequality, so that the exact checks of the tests, which run in
//     floating point too, agree. They are the only ones that decide which o is valid.
//  2. Search growths (relative to a reach): a scan for the disks that can matter looks a
//     little farther than the geometry needs, so that rounding never leaves a relevant disk
//     out. Each must dominate the judging margins, and a scan that must contain another
//     scan's disks must grow more than that scan.
//  3. Float margins: the single-precision pre-filters of the grid path decide only what a
//     double test would decide anyway; their margin must exceed the floats' rounding.
// Changing any value changes outputs: the golden digests (tests/sampling/data/) guard them.

#include <limits>

namespace stipple::sift_detail::tol {

// --- 1. judging margins (relative, in r^2) ---------------------------------------------------
inline constexpr double kCoverMargin = 1e-9;      // corner c covered: |c - o|^2 < r_o^2 (1 - m)
inline constexpr double kConflictMargin = 1e-9;   // no conflict: |x_i - o|^2 >= r_i^2 (1 + m)
inline constexpr double kInsideTolerance = 1e-9;  // point-in-polygon of arc points (x radius)

// --- geometry guards (not margins: they only avoid a division by zero) -----------------------
inline constexpr double kDegenerateSide = 1e-9;  // quadtree side for a zero-size box (x coords)
inline constexpr double kDegenerateDistance2 = 1e-24;  // o on a centre: |x_k - o|^2 <= this r^2
inline constexpr double kCellCountRound = 1e-9;  // ceil(width / block + this): exact divisions

// --- 2. search growths (relative to a reach) -------------------------------------------------
// Grid path (constant r). N = disks within 2 r of p or q: 4 r^2 (1 + kPairGather).
inline constexpr double kPairGather = 1e-6;
// try_pair's scan for N, in units of 2 r, with an absolute row slack of kPairScan r.
inline constexpr double kPairScan = 1e-6;
// A sample's remembered neighbours reach 4 r^2 (1 + kNeighbourReach): they must hold N.
inline constexpr double kNeighbourReach = 4e-6;
// gather_neighbours' scan box, in units of 2 r: it must hold the remembered neighbours.
inline constexpr double kNeighbourScan = 3e-6;
// The bit-set box of the remembered neighbours and update_private's box, in units of 2 r.
inline constexpr double kNeighbourBox = 1e-5;
// Storage for the scans' cells: 6 r (pair) and 4 r (partners) wide, in units of r.
inline constexpr double kPairCells = 6.00001, kPartnerCells = 4.00001;
// ... and update_private's box: 2 r (1 + kNeighbourBox) around three points within 3 r.
inline constexpr double kUpdateCells = 7.0001;
// The grid's cell side, r / sqrt(2) (1 - this): two samples in one cell are in conflict.
inline constexpr double kCellShrink = 1e-9;

// Block path (any radii). A disk meets D_u when |x - u| < (reach + r) (1 + kBlockReach), plus
// an absolute kBlockSlack of a block's (or superblock's) side for the boxes' bounds.
inline constexpr double kBlockReach = 1e-6;
inline constexpr double kBlockSlack = 1e-9;
// How far from a seam a sample's scans can reach, in units of 6 r_max.
inline constexpr double kSeamReach = 1e-5;
// Redundancy test: the power cell's clip slack (x r^2) and the disk's miss margin (x r^2).
inline constexpr double kRedundantClip = 1e-7;
inline constexpr double kRedundantMiss = 1e-6;

// --- 3. float margins (grid path's single-precision pre-filters, positions in units of r) ----
inline constexpr float kApartFloatMargin = 1e-5f;      // two corners 2 r apart: d^2 >= 4 (1 + this)
inline constexpr float kClearFloatMargin = 1e-5f;      // crossing uncovered: d^2 >= 1 + this
inline constexpr float kNearFloatMargin = 1e-4f;       // on or inside a circle: d^2 <= 1 + this
inline constexpr double kClearDoubleMargin = 1e-8;     // the same test in doubles (no SSE2)
inline constexpr double kInsideCrossingMargin = 1e-6;  // a crossing well inside D_w: d^2 < 1 - this
inline constexpr double kTangentMargin = 1e-6;         // circles that cross: d^2 < 4 (1 - this)

// The floats' rounding of a d^2 near 1 for positions within 4 r (see compute_private).
inline constexpr float kFloatD2Error = 2e-6f;

// --- the order they must keep -----------------------------------------------------------------
static_assert(kCoverMargin > 0 && kConflictMargin > 0 && kInsideTolerance > 0);
// Every growth dominates the judging margins by orders of magnitude: a disk left out of a scan
// is farther than r (1 + kConflictMargin) from every candidate o.
static_assert(kPairGather > 100 * kConflictMargin && kPairGather > 100 * kCoverMargin);
static_assert(kBlockReach > 100 * kConflictMargin && kBlockReach > 100 * kCoverMargin);
static_assert(kBlockSlack >= kConflictMargin);
// The scan for N covers N: (1 + kPairScan)^2 >= 1 + kPairGather.
static_assert((1 + kPairScan) * (1 + kPairScan) >= 1 + kPairGather);
// Remembered neighbours hold N with room for their own rounding.
static_assert(kNeighbourReach >= 2 * kPairGather);
// gather_neighbours' box holds the remembered neighbours: (1 + scan)^2 >= 1 + reach.
static_assert((1 + kNeighbourScan) * (1 + kNeighbourScan) >= 1 + kNeighbourReach);
// The bit-set and update boxes hold what gather_neighbours finds.
static_assert(kNeighbourBox > kNeighbourScan && kNeighbourBox > kPairScan);
static_assert(kPairCells > 6 * (1 + kPairScan) && kPartnerCells > 4 * (1 + kPairScan));
static_assert(kUpdateCells > 7 * (1 + kNeighbourBox));
static_assert(kSeamReach > kBlockReach);
static_assert(kRedundantMiss > kRedundantClip);
// The float pre-filters' margins exceed the floats' rounding (five times for the clear test).
static_assert(double(kClearFloatMargin) >= 4.99 * double(kFloatD2Error));
static_assert(double(kApartFloatMargin) >= 4.99 * double(kFloatD2Error));
static_assert(kNearFloatMargin > kClearFloatMargin && kNearFloatMargin > kApartFloatMargin);
static_assert(kFloatD2Error > 8 * std::numeric_limits<float>::epsilon());
// The double test's margin exceeds the doubles' rounding, and the float test is looser.
static_assert(kClearDoubleMargin > 1e4 * std::numeric_limits<double>::epsilon());
static_assert(kClearFloatMargin > kClearDoubleMargin);
// The pre-filters' own margins stay far above the judging margins (they only reject sooner).
static_assert(kInsideCrossingMargin > 100 * kCoverMargin && kTangentMargin > 100 * kCoverMargin);

}  // namespace stipple::sift_detail::tol
