#pragma once
// Delaunay refinement for a constant radius r over a rectangle: Chew's first algorithm
// (circumcenter insertion, the "DR" of the Sifted Disks paper) and Ungor's off-centers ("ODR").
// Both produce a maximal, conflict-free sample like MPS does, so sifting can take either.

#include <cstdint>
#include <vector>

#include "stipple/sampling/types.hpp"

namespace stipple {

/// Which bad triangle is refined next. The final density depends on it (the paper: "sample
/// sizes are dependent on the precise specification of the algorithm (e.g. queue ordering)");
/// bench/tables.cpp measures every order.
enum class RefinementOrder {
  fifo,            // first queued, first refined (Triangle's and most textbook queues)
  lifo,            // last queued first (depth-first)
  largest_first,   // largest circumradius first (farthest-point insertion: the sparsest)
  smallest_first,  // smallest circumradius first (the densest)
  random,          // a random key per triangle, from the seed
};

struct DelaunayRefinementOptions {
  /// false: insert circumcenters (Chew 1989). true: insert off-centers (Ungor 2009).
  bool off_centers = false;
  /// Keys of RefinementOrder::random and ties between equal keys.
  std::uint64_t seed = 1;
  RefinementOrder order = RefinementOrder::fifo;
  ProgressCallback progress;
};

/// Refines the Delaunay triangulation of a border seed until every point of the closed domain
/// is within distance < r of a sample.
///
/// Border: every side of length L is first seeded with n + 1 evenly spaced points, corners
/// included, n = min(ceil(L / (sqrt(3) r)), floor(L / r)), so the spacing L / n is in [r, 2r)
/// and at most sqrt(3) r whenever possible (Chew's boundary spacing, the sparse lattice's). Then
/// every point of the boundary is within < r of a seed, so a triangle whose circumcenter lies
/// outside the rectangle never needs refining (the farthest points of the rectangle from the sample
/// are the circumcenters inside it and points of the boundary), and nothing is ever inserted
/// outside. The seed makes a band about r wide along the sides denser than the interior; measure
/// densities with that band excluded (analysis.hpp).
///
/// Refinement: triangles whose circumcenter c lies in the closed domain and whose circumradius
/// is >= r are refined in options.order. DR inserts c. ODR inserts Ungor's off-center: the point
/// on the bisector of the shortest edge pq at which the triangle p q o has circumradius
/// (1 - 1e-9) r, when that point is nearer to pq than c, lies in the domain and is at least r
/// from every sample; otherwise c.
///
/// Guarantees (tests/sampling/delaunay_refinement_test.cpp):
///  - conflict-free: |x_i - x_j| >= r for every pair (as computed in double precision);
///  - maximal: every point of the closed domain is strictly inside some disk (exact check);
///  - inside: every sample lies in the closed domain; every Sample::r equals r;
///  - reproducible: the output depends only on the domain, r and the options.
/// Throws InvalidArgument unless the domain sides and r are finite and > 0 and r is at most
/// the shorter side (a smaller rectangle is covered by a single point; use MPS for it).
std::vector<Sample> delaunay_refinement_sample(const Domain& domain, double r,
                                               const DelaunayRefinementOptions& options = {});

}  // namespace stipple
