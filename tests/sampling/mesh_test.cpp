// The Delaunay mesh.

#include "stipple/sampling/mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stipple/sampling/random.hpp"

namespace stipple {
namespace {

std::vector<Sample> random_points(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Sample> s;
  for (std::size_t i = 0; i < n; ++i) s.push_back({rng.uniform() * 10, rng.uniform() * 7, 0.5});
  return s;
}

double orient(Point2 a, Point2 b, Point2 c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

TEST(DelaunayMesh, IsAValidCounterClockwiseTriangulationWithEmptyCircles) {
  const auto samples = random_points(300, 4);
  const TriangleMesh mesh = delaunay_mesh(samples);
  ASSERT_EQ(mesh.vertices.size(), samples.size());
  ASSERT_EQ(mesh.triangles.size(), mesh.neighbors.size());
  std::size_t hull_edges = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Point2 a = mesh.vertices[tri[0]], b = mesh.vertices[tri[1]], c = mesh.vertices[tri[2]];
    EXPECT_GT(orient(a, b, c), 0);
    // Empty circumcircle, by brute force (random points: no near-degenerate cases expected).
    for (const Sample& s : samples) {
      const double ax = a.x - s.x, ay = a.y - s.y, bx = b.x - s.x, by = b.y - s.y;
      const double cx = c.x - s.x, cy = c.y - s.y;
      const double in_circle = (ax * ax + ay * ay) * (bx * cy - cx * by) -
                               (bx * bx + by * by) * (ax * cy - cx * ay) +
                               (cx * cx + cy * cy) * (ax * by - bx * ay);
      EXPECT_LE(in_circle, 1e-9);
    }
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t n = mesh.neighbors[t][i];
      if (n == TriangleMesh::no_neighbor) {
        ++hull_edges;
        continue;
      }
      // The neighbor shares the edge opposite vertex i and points back.
      int back = 0;
      for (int j = 0; j < 3; ++j) back += mesh.neighbors[n][j] == t;
      EXPECT_EQ(back, 1);
    }
  }
  // Euler: T = 2n - 2 - h for points in general position.
  EXPECT_EQ(mesh.triangles.size(), 2 * samples.size() - 2 - hull_edges);
}

TEST(DelaunayMesh, DegenerateInputs) {
  EXPECT_TRUE(delaunay_mesh({}).triangles.empty());
  const std::vector<Sample> line{{0, 0, 1}, {1, 1, 1}, {2, 2, 1}};
  EXPECT_TRUE(delaunay_mesh(line).triangles.empty());
  const std::vector<Sample> with_duplicate{{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 0, 1}};
  const TriangleMesh mesh = delaunay_mesh(with_duplicate);
  ASSERT_EQ(mesh.triangles.size(), 1u);
  EXPECT_EQ(mesh.vertices.size(), 4u);
  // One of the two copies of (1, 0) is used, the other by no triangle.
  int copies = 0;
  for (std::uint32_t v : mesh.triangles[0]) copies += v == 1 || v == 3;
  EXPECT_EQ(copies, 1);
}

}  // namespace
}  // namespace stipple
