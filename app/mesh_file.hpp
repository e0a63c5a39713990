#pragma once
// Text files of a TriangleMesh (stipple/sampling/mesh.hpp) for `stipple mesh`: OFF and OBJ
// for mesh tools, and an SVG picture. The core only builds the mesh; these write it.

#include <ostream>

#include "stipple/sampling/mesh.hpp"
#include "stipple/sampling/types.hpp"

namespace stipple::app {

/// OFF (vertices with z = 0, then triangles). Numbers are written to round-trip exactly.
void write_mesh_off(std::ostream& out, const TriangleMesh& mesh);
/// Wavefront OBJ ("v x y 0" and 1-based "f a b c").
void write_mesh_obj(std::ostream& out, const TriangleMesh& mesh);

struct MeshSvgOptions {
  /// Triangles with a vertex closer than this to the domain's sides are drawn in grey: they are
  /// the ones the quality figures leave out. 0 draws every triangle alike.
  double border = 0;
  /// Output width in SVG pixels; the height follows the domain's aspect ratio.
  double pixels_wide = 800;
};
/// The domain outline, the triangles' edges and the vertices, y down like the points file.
/// Throws InvalidArgument unless the domain's sides and the width are > 0.
void write_mesh_svg(std::ostream& out, const TriangleMesh& mesh, const Domain& domain,
                    const MeshSvgOptions& options = {});

}  // namespace stipple::app
