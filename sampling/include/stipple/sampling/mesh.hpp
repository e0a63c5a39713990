#pragma once
// The Delaunay triangulation of a sample as a plain indexed mesh (the paper's meshing
// application, section 6.2), as plain data. Writing it to files (OFF, OBJ, SVG) is left to
// the command line (app/mesh_file.hpp).

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "stipple/sampling/types.hpp"

namespace stipple {

struct TriangleMesh {
  static constexpr std::uint32_t no_neighbor = 0xFFFFFFFFu;
  /// One vertex per input sample, in input order. Of equal points, one (which is unspecified)
  /// is used by the triangles and the others by none.
  std::vector<Point2> vertices;
  /// Counter-clockwise in a y-up frame (in image coordinates, y down, they appear clockwise).
  std::vector<std::array<std::uint32_t, 3>> triangles;
  /// neighbors[t][i]: the triangle across the edge opposite triangles[t][i], or no_neighbor on
  /// the convex hull.
  std::vector<std::array<std::uint32_t, 3>> neighbors;
};

/// The Delaunay triangulation of the points (exact predicates; with co-circular points one of
/// the valid triangulations). Fewer than three affinely independent points give no triangle.
/// Throws InvalidArgument beyond 2^32 - 1 samples.
TriangleMesh delaunay_mesh(std::span<const Sample> samples);

}  // namespace stipple
