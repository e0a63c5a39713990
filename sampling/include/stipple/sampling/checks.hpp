#pragma once
// Exact checks of the two properties every emitted sample must have.

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include "stipple/sampling/types.hpp"

namespace stipple {

using IndexPair = std::pair<std::size_t, std::size_t>;

/// Every pair i < j with |x_i - x_j| < min(r_i, r_j) (the smaller-disk conflict), sorted.
/// Grid-accelerated; agrees exactly with `find_conflicts_brute_force`.
std::vector<IndexPair> find_conflicts(std::span<const Sample> samples);
std::vector<IndexPair> find_conflicts_brute_force(std::span<const Sample> samples);

struct CoverageReport {
  std::size_t vertices_checked = 0;   // vertices of the power cells clipped to the domain
  std::size_t uncovered = 0;          // those not strictly covered by their cell's disk
  std::vector<Point2> examples;       // up to 16 uncovered vertices, for messages
  std::size_t hidden = 0;             // samples whose power cell is empty
  bool covered() const { return uncovered == 0; }
};

/// The exact maximality check of ALGORITHM.md. Inside the power cell of x_i (weights r_i^2)
/// f(p) = |p - x_i|^2 - r_i^2 is convex, so the closed domain is covered iff f < 0 at every
/// vertex of every power cell clipped to the domain: the power centers inside, the crossings
/// of power edges with the sides, and the four corners. Linear in the sample size (CGAL
/// regular triangulation), exact up to floating point. An empty sample leaves the corners
/// uncovered. Precondition: samples lie in the domain.
CoverageReport uncovered_power_vertices(std::span<const Sample> samples, const Domain& domain);

/// Coverage by probing: the points of a regular (n+1) x (n+1) grid over the closed domain
/// that no disk strictly covers, counted by brute force. For differential tests only.
std::size_t uncovered_probe_points(std::span<const Sample> samples, const Domain& domain, int n);

}  // namespace stipple
