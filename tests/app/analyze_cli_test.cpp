// stipple analyze, end to end through the binary.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "test_support.hpp"

namespace stipple::test {
namespace {

/// The value of `key: value` in the output, or "" when absent.
std::string value_of(const std::string& output, const std::string& key) {
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ": ", 0) == 0) return line.substr(key.size() + 2);
  return "";
}

/// A triangular lattice of side sqrt(3) (r = 1) filling 30 x 26 rows.
std::string lattice_csv(double* width, double* height) {
  const double a = std::sqrt(3.0), row = a * std::sqrt(3.0) / 2;
  std::ostringstream csv;
  csv.precision(17);
  csv << "x,y,r\n";
  for (int j = 0; j < 26; ++j)
    for (int i = 0; i < 30; ++i) csv << (i + (j % 2) * 0.5) * a << ',' << j * row << ",1\n";
  *width = 30 * a;
  *height = 26 * row;
  return csv.str();
}

TEST(AnalyzeCli, LatticeKnownAnswers) {
  TempDir dir;
  double w, h;
  write_file(dir / "lattice.csv", lattice_csv(&w, &h));
  std::ostringstream args;
  args.precision(17);
  args << "analyze '" << (dir / "lattice.csv").string() << "' --width " << w << " --height " << h;
  const CommandResult r = run_stipple(args.str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NEAR(std::stod(value_of(r.output, "relative_density")), 1.0, 1e-9);
  EXPECT_NEAR(std::stod(value_of(r.output, "min_angle")), 60.0, 1e-6);
  EXPECT_NEAR(std::stod(value_of(r.output, "max_angle")), 60.0, 1e-6);
  EXPECT_NEAR(std::stod(value_of(r.output, "max_voronoi_aspect")), 2 / std::sqrt(3.0), 1e-6);
  EXPECT_NEAR(std::stod(value_of(r.output, "peak_frequency")), 1.0, 0.05);
  EXPECT_FALSE(value_of(r.output, "angle_histogram").empty());
  EXPECT_FALSE(value_of(r.output, "radial_power").empty());
}

TEST(AnalyzeCli, MpsJsonAndPlot) {
  TempDir dir;
  const auto points = (dir / "mps.csv").string();
  ASSERT_EQ(run_stipple("sample --width 40 --height 30 --radius 1 --seed 4 -q -o '" + points + "'")
                .exit_code,
            0);
  const auto plot = (dir / "plot.png").string();
  const CommandResult r =
      run_stipple("analyze '" + points + "' --width 40 --height 30 --json --plot '" + plot + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.front(), '{');
  const std::size_t at = r.output.find("\"interior_density\": ");
  ASSERT_NE(at, std::string::npos) << r.output;
  const double density = std::stod(r.output.substr(at + 20));
  EXPECT_GT(density, 0.6);  // MPS: about 0.70
  EXPECT_LT(density, 0.8);
  EXPECT_NE(r.output.find("\"radial_power\": ["), std::string::npos);
  EXPECT_NE(r.output.find("\"plot\": \""), std::string::npos);
  const std::string png = read_file(plot);
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // MPS is conflict-free and covered: the analysis sees it too.
  const CommandResult text =
      run_stipple("analyze '" + points + "' --width 40 --height 30 " + "--no-spectrum");
  EXPECT_GE(std::stod(value_of(text.output, "min_separation")), 1.0);
  EXPECT_LT(std::stod(value_of(text.output, "max_empty_circle")), 1.0);
  EXPECT_TRUE(value_of(text.output, "radial_power").empty());
}

TEST(AnalyzeCli, Errors) {
  TempDir dir;
  EXPECT_EQ(run_stipple("analyze '" + (dir / "missing.csv").string() + "' --width 1 --height 1")
                .exit_code,
            3);
  write_file(dir / "outside.csv", "x,y,r\n5,0.5,1\n");
  EXPECT_EQ(run_stipple("analyze '" + (dir / "outside.csv").string() + "' --width 1 --height 1")
                .exit_code,
            3);
  EXPECT_EQ(run_stipple("analyze '" + (dir / "outside.csv").string() + "' --width 0 --height 1")
                .exit_code,
            2);
  write_file(dir / "ok.csv", "x,y,r\n0.5,0.5,1\n");
  EXPECT_EQ(
      run_stipple("analyze '" + (dir / "ok.csv").string() + "' --width 1 --height 1 --plot '" +
                  (dir / "no/such/dir.png").string() + "'")
          .exit_code,
      4);
}

}  // namespace
}  // namespace stipple::test
