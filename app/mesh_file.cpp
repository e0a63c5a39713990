#include "mesh_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>

namespace stipple::app {
namespace {

/// The shortest decimal text that reads back to the same double.
std::string exact(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

}  // namespace

void write_mesh_off(std::ostream& out, const TriangleMesh& mesh) {
  out << "OFF\n" << mesh.vertices.size() << ' ' << mesh.triangles.size() << " 0\n";
  for (const Point2& p : mesh.vertices) out << exact(p.x) << ' ' << exact(p.y) << " 0\n";
  for (const auto& t : mesh.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
}

void write_mesh_obj(std::ostream& out, const TriangleMesh& mesh) {
  out << "# Delaunay triangulation written by stipple mesh\n";
  for (const Point2& p : mesh.vertices) out << "v " << exact(p.x) << ' ' << exact(p.y) << " 0\n";
  for (const auto& t : mesh.triangles)
    out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
}

void write_mesh_svg(std::ostream& out, const TriangleMesh& mesh, const Domain& domain,
                    const MeshSvgOptions& options) {
  if (!(domain.width > 0) || !(domain.height > 0) || !(options.pixels_wide > 0))
    throw InvalidArgument("SVG of a mesh needs a domain and a width > 0");
  const double scale = options.pixels_wide / domain.width;
  const double margin = 4;
  const double w = domain.width * scale + 2 * margin, h = domain.height * scale + 2 * margin;
  auto px = [&](double x) { return exact(std::round((margin + x * scale) * 100) / 100); };
  auto py = [&](double y) { return exact(std::round((margin + y * scale) * 100) / 100); };
  auto inside = [&](std::uint32_t v) {
    const Point2& p = mesh.vertices[v];
    const double b = options.border;
    return p.x >= b && p.y >= b && p.x <= domain.width - b && p.y <= domain.height - b;
  };
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << exact(std::ceil(w))
      << "\" height=\"" << exact(std::ceil(h)) << "\" viewBox=\"0 0 " << exact(std::ceil(w)) << ' '
      << exact(std::ceil(h)) << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  out << "<rect x=\"" << px(0) << "\" y=\"" << py(0) << "\" width=\"" << exact(domain.width * scale)
      << "\" height=\"" << exact(domain.height * scale)
      << "\" fill=\"none\" stroke=\"#888\" stroke-width=\"1\"/>\n";
  // Each edge once: from the triangle with the larger index, or the hull side.
  std::string interior, border;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const bool in = options.border <= 0 || (inside(tri[0]) && inside(tri[1]) && inside(tri[2]));
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t n = mesh.neighbors[t][i];
      if (n != TriangleMesh::no_neighbor && n > t) continue;
      const Point2& a = mesh.vertices[tri[(i + 1) % 3]];
      const Point2& b = mesh.vertices[tri[(i + 2) % 3]];
      // Piece by piece: a chain of std::string + draws a false -Wrestrict warning from GCC 12.
      std::string& path = in ? interior : border;
      path.append("M").append(px(a.x)).append(" ").append(py(a.y));
      path.append("L").append(px(b.x)).append(" ").append(py(b.y));
    }
  }
  if (!border.empty())
    out << "<path d=\"" << border << "\" fill=\"none\" stroke=\"#bbb\" stroke-width=\"0.6\"/>\n";
  out << "<path d=\"" << interior << "\" fill=\"none\" stroke=\"#1f4e9c\" stroke-width=\"0.8\"/>\n";
  const double dot =
      std::max(0.8, std::min(3.0, 0.15 * options.pixels_wide /
                                      std::sqrt(std::max<std::size_t>(1, mesh.vertices.size()))));
  out << "<g fill=\"black\">\n";
  for (const Point2& p : mesh.vertices)
    out << "<circle cx=\"" << px(p.x) << "\" cy=\"" << py(p.y) << "\" r=\"" << exact(dot)
        << "\"/>\n";
  out << "</g>\n</svg>\n";
}

}  // namespace stipple::app
