#pragma once
// The Delaunay triangulation of a sample as a plain indexed mesh (the paper's meshing
// application, section 6.2), and text writers for it: OFF, OBJ and SVG.

#include <array>
#include <cstdint>
#include <ostream>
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

/// OFF (vertices with z = 0, then triangles). Numbers are written to round-trip exactly.
void write_off(std::ostream& out, const TriangleMesh& mesh);
/// Wavefront OBJ ("v x y 0" and 1-based "f a b c").
void write_obj(std::ostream& out, const TriangleMesh& mesh);

struct MeshSvgOptions {
  /// Triangles with a vertex closer than this to the domain's sides are drawn in grey: they are
  /// the ones the quality figures leave out. 0 draws every triangle alike.
  double border = 0;
  /// Output width in SVG pixels; the height follows the domain's aspect ratio.
  double pixels_wide = 800;
};
/// The domain outline, the triangles' edges and the vertices, y down like the points file.
void write_svg(std::ostream& out, const TriangleMesh& mesh, const Domain& domain,
               const MeshSvgOptions& options = {});

}  // namespace stipple
