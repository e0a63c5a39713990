// The Delaunay mesh and its writers.

#include "stipple/sampling/mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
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

TEST(MeshWriters, OffRoundTripsExactly) {
  const auto samples = random_points(50, 9);
  const TriangleMesh mesh = delaunay_mesh(samples);
  std::ostringstream out;
  write_off(out, mesh);
  std::istringstream in(out.str());
  std::string magic;
  std::size_t nv, nf, ne;
  in >> magic >> nv >> nf >> ne;
  EXPECT_EQ(magic, "OFF");
  ASSERT_EQ(nv, samples.size());
  ASSERT_EQ(nf, mesh.triangles.size());
  for (std::size_t i = 0; i < nv; ++i) {
    double x, y, z;
    in >> x >> y >> z;
    EXPECT_EQ(x, samples[i].x);
    EXPECT_EQ(y, samples[i].y);
    EXPECT_EQ(z, 0);
  }
  for (std::size_t t = 0; t < nf; ++t) {
    int k;
    std::uint32_t a, b, c;
    in >> k >> a >> b >> c;
    EXPECT_EQ(k, 3);
    EXPECT_EQ(a, mesh.triangles[t][0]);
    EXPECT_EQ(c, mesh.triangles[t][2]);
  }
  EXPECT_TRUE(in);
}

TEST(MeshWriters, ObjIsOneBased) {
  const std::vector<Sample> s{{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  std::ostringstream out;
  write_obj(out, delaunay_mesh(s));
  const std::string text = out.str();
  EXPECT_NE(text.find("v 1 0 0\n"), std::string::npos);
  EXPECT_NE(text.find("f "), std::string::npos);
  EXPECT_EQ(text.find(" 0 1 2\n"), std::string::npos);  // no 0-based face
}

TEST(MeshWriters, SvgHasEveryVertexAndGreysTheBorder) {
  const auto samples = random_points(80, 2);
  const TriangleMesh mesh = delaunay_mesh(samples);
  std::ostringstream plain, banded;
  write_svg(plain, mesh, {10, 7});
  MeshSvgOptions options;
  options.border = 1;
  write_svg(banded, mesh, {10, 7}, options);
  std::size_t circles = 0;
  for (std::size_t at = 0; (at = plain.str().find("<circle", at)) != std::string::npos; ++at)
    ++circles;
  EXPECT_EQ(circles, samples.size());
  EXPECT_EQ(plain.str().find("#bbb"), std::string::npos);
  EXPECT_NE(banded.str().find("#bbb"), std::string::npos);
  EXPECT_THROW(write_svg(plain, mesh, {0, 7}), InvalidArgument);
}

}  // namespace
}  // namespace stipple
