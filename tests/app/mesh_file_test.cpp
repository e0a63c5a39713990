// The mesh files of `stipple mesh` (app/mesh_file): OFF, OBJ and SVG of a Delaunay mesh.

#include "mesh_file.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "stipple/sampling/mesh.hpp"
#include "stipple/sampling/random.hpp"

namespace stipple::app {
namespace {

std::vector<Sample> random_points(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Sample> s;
  for (std::size_t i = 0; i < n; ++i) s.push_back({rng.uniform() * 10, rng.uniform() * 7, 0.5});
  return s;
}

// The exact text of each format for one triangle (as stipple mesh wrote it before the writers
// moved here from the sampling core).
TEST(MeshWriters, TextOfOneTriangle) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0}, {1, 0}, {0.25, 0.5}};
  mesh.triangles = {{1, 2, 0}};
  mesh.neighbors = {
      {TriangleMesh::no_neighbor, TriangleMesh::no_neighbor, TriangleMesh::no_neighbor}};
  std::ostringstream off, obj, svg;
  write_mesh_off(off, mesh);
  EXPECT_EQ(off.str(), "OFF\n3 1 0\n0 0 0\n1 0 0\n0.25 0.5 0\n3 1 2 0\n");
  write_mesh_obj(obj, mesh);
  EXPECT_EQ(obj.str(),
            "# Delaunay triangulation written by stipple mesh\n"
            "v 0 0 0\nv 1 0 0\nv 0.25 0.5 0\nf 2 3 1\n");
  write_mesh_svg(svg, mesh, {1, 1});
  EXPECT_EQ(svg.str(),
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"808\" height=\"808\" "
            "viewBox=\"0 0 808 808\">\n"
            "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
            "<rect x=\"4\" y=\"4\" width=\"800\" height=\"800\" fill=\"none\" stroke=\"#888\" "
            "stroke-width=\"1\"/>\n"
            "<path d=\"M204 404L4 4M4 4L804 4M804 4L204 404\" fill=\"none\" stroke=\"#1f4e9c\" "
            "stroke-width=\"0.8\"/>\n"
            "<g fill=\"black\">\n<circle cx=\"4\" cy=\"4\" r=\"3\"/>\n"
            "<circle cx=\"804\" cy=\"4\" r=\"3\"/>\n<circle cx=\"204\" cy=\"404\" r=\"3\"/>\n"
            "</g>\n</svg>\n");
}

TEST(MeshWriters, OffRoundTripsExactly) {
  const auto samples = random_points(50, 9);
  const TriangleMesh mesh = delaunay_mesh(samples);
  std::ostringstream out;
  write_mesh_off(out, mesh);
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
  write_mesh_obj(out, delaunay_mesh(s));
  const std::string text = out.str();
  EXPECT_NE(text.find("v 1 0 0\n"), std::string::npos);
  EXPECT_NE(text.find("f "), std::string::npos);
  EXPECT_EQ(text.find(" 0 1 2\n"), std::string::npos);  // no 0-based face
}

TEST(MeshWriters, SvgHasEveryVertexAndGreysTheBorder) {
  const auto samples = random_points(80, 2);
  const TriangleMesh mesh = delaunay_mesh(samples);
  std::ostringstream plain, banded;
  write_mesh_svg(plain, mesh, {10, 7});
  MeshSvgOptions options;
  options.border = 1;
  write_mesh_svg(banded, mesh, {10, 7}, options);
  std::size_t circles = 0;
  for (std::size_t at = 0; (at = plain.str().find("<circle", at)) != std::string::npos; ++at)
    ++circles;
  EXPECT_EQ(circles, samples.size());
  EXPECT_EQ(plain.str().find("#bbb"), std::string::npos);
  EXPECT_NE(banded.str().find("#bbb"), std::string::npos);
  EXPECT_THROW(write_mesh_svg(plain, mesh, {0, 7}), InvalidArgument);
}

}  // namespace
}  // namespace stipple::app
