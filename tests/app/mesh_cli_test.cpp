// stipple mesh, end to end through the binary.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "test_support.hpp"

namespace stipple::test {
namespace {

std::string value_of(const std::string& output, const std::string& key) {
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ": ", 0) == 0) return line.substr(key.size() + 2);
  return "";
}

TEST(MeshCli, EveryMethodWritesAnOffMeshAndSvgWithTheQuality) {
  for (const std::string method : {"mps", "dr", "odr"}) {
    TempDir dir;
    const auto off = (dir / "m.off").string(), svg = (dir / "m.svg").string();
    const CommandResult r = run_stipple("mesh --width 20 --height 15 --radius 1 -q --method " +
                                        method + " -o '" + off + "' --svg '" + svg + "'");
    ASSERT_EQ(r.exit_code, 0) << method << ": " << r.output;
    std::ifstream in(off);
    std::string magic;
    std::size_t vertices = 0, faces = 0;
    in >> magic >> vertices >> faces;
    EXPECT_EQ(magic, "OFF");
    EXPECT_EQ(std::to_string(vertices), value_of(r.output, "points"));
    EXPECT_EQ(std::to_string(faces), value_of(r.output, "triangles"));
    // Conflict-free and covered: Delaunay angles >= 30 degrees, Voronoi ratio < 2.
    EXPECT_GE(std::stod(value_of(r.output, "min_angle")), 30.0 - 1e-6) << method;
    EXPECT_LT(std::stod(value_of(r.output, "max_voronoi_ratio")), 2.0) << method;
    EXPECT_NE(read_file(svg).find("<svg"), std::string::npos);
  }
}

TEST(MeshCli, SiftReducesTheInteriorAndKeepsTheQuality) {
  TempDir dir;
  const auto obj = (dir / "m.obj").string();
  const CommandResult r =
      run_stipple("mesh --width 32.8 --height 32.8 --radius 1 --sift -q -o '" + obj + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const int before = std::stoi(value_of(r.output, "unsifted_interior_points"));
  const int after = std::stoi(value_of(r.output, "interior_points"));
  EXPECT_LT(after, before);
  EXPECT_GE(std::stod(value_of(r.output, "min_angle")), 30.0 - 1e-6);
  EXPECT_LT(std::stod(value_of(r.output, "max_voronoi_ratio")), 2.0);
  EXPECT_NE(read_file(obj).find("\nf "), std::string::npos);
}

TEST(MeshCli, MeshesAPointsFile) {
  TempDir dir;
  write_file(dir / "p.csv", "x,y,r\n0,0,1\n1,0,1\n0,1,1\n1,1,1\n");
  const auto off = (dir / "m.off").string();
  const CommandResult r = run_stipple("mesh '" + (dir / "p.csv").string() +
                                      "' --width 1 --height 1 -q -o '" + off + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(value_of(r.output, "triangles"), "2");
}

TEST(MeshCli, Errors) {
  TempDir dir;
  const auto out = (dir / "m.off").string();
  EXPECT_EQ(
      run_stipple("mesh --width 5 --height 5 --radius 1 -o '" + (dir / "m.ply").string() + "'")
          .exit_code,
      2);
  EXPECT_EQ(
      run_stipple("mesh --width 5 --height 5 --radius 1 --method cvt -o '" + out + "'").exit_code,
      2);
  EXPECT_EQ(run_stipple("mesh --width 5 --height 5 -o '" + out + "'").exit_code, 2);
  write_file(dir / "var.csv", "x,y,r\n1,1,1\n2,2,1.5\n");
  EXPECT_EQ(run_stipple("mesh '" + (dir / "var.csv").string() +
                        "' --width 5 --height 5 --sift -o '" + out + "'")
                .exit_code,
            2);
  EXPECT_FALSE(std::ifstream(out).good());
}

}  // namespace
}  // namespace stipple::test
