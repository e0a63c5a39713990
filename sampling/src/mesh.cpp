// Delaunay triangulation (CGAL stays in this translation unit).

#include "stipple/sampling/mesh.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <string>
#include <unordered_map>
#include <utility>

namespace stipple {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Kernel>;
using FaceBase = CGAL::Triangulation_face_base_with_info_2<std::uint32_t, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Triangulation = CGAL::Delaunay_triangulation_2<Kernel, Tds>;

}  // namespace

TriangleMesh delaunay_mesh(std::span<const Sample> samples) {
  if (samples.size() >= TriangleMesh::no_neighbor)
    throw InvalidArgument("too many samples for a mesh: " + std::to_string(samples.size()));
  TriangleMesh mesh;
  mesh.vertices.reserve(samples.size());
  std::vector<std::pair<Kernel::Point_2, std::uint32_t>> points;
  points.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    mesh.vertices.push_back({samples[i].x, samples[i].y});
    points.emplace_back(Kernel::Point_2(samples[i].x, samples[i].y), std::uint32_t(i));
  }
  Triangulation tri;
  tri.insert(points.begin(), points.end());  // spatially sorted; a duplicate keeps one index
  if (tri.dimension() < 2) return mesh;

  std::uint32_t next = 0;
  for (auto f = tri.all_faces_begin(); f != tri.all_faces_end(); ++f)
    f->info() = tri.is_infinite(f) ? TriangleMesh::no_neighbor : next++;
  mesh.triangles.reserve(next);
  mesh.neighbors.reserve(next);
  for (auto f = tri.finite_faces_begin(); f != tri.finite_faces_end(); ++f) {
    std::array<std::uint32_t, 3> t, n;
    for (int i = 0; i < 3; ++i) {
      t[i] = f->vertex(i)->info();
      n[i] = f->neighbor(i)->info();
    }
    mesh.triangles.push_back(t);
    mesh.neighbors.push_back(n);
  }
  return mesh;
}

}  // namespace stipple
