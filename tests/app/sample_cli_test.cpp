// End-to-end tests of `stipple sample` and `stipple check` through the real binary.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "stipple/sampling/checks.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sizing/gray_image.hpp"
#include "stipple/sizing/stippling_sizing.hpp"
#include "test_support.hpp"

namespace stipple {
namespace {

using test::run_stipple;
using test::TempDir;

std::size_t count_lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(SampleCli, RectangleSampleIsValidAndReproducible) {
  TempDir dir;
  const auto a = dir / "a.csv", b = dir / "b.csv", c = dir / "c.csv";
  ASSERT_EQ(run_stipple("sample --width 60.5 --height 31 --radius 1.3 --seed 5 -q -o " +
                        a.string())
                .exit_code,
            0);
  ASSERT_EQ(run_stipple("sample --width 60.5 --height 31 --radius 1.3 --seed 5 -q -o " +
                        b.string())
                .exit_code,
            0);
  ASSERT_EQ(run_stipple("sample --width 60.5 --height 31 --radius 1.3 --seed 6 -q -o " +
                        c.string())
                .exit_code,
            0);
  EXPECT_EQ(test::read_file(a), test::read_file(b));
  EXPECT_NE(test::read_file(a), test::read_file(c));
  const auto check = run_stipple("check " + a.string() + " --width 60.5 --height 31");
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("conflicts: 0\n"), std::string::npos);
  EXPECT_NE(check.output.find("uncovered: 0\n"), std::string::npos);
  EXPECT_NE(check.output.find("density: "), std::string::npos);
  EXPECT_NE(check.output.find("valid: yes"), std::string::npos);
}

TEST(SampleCli, SummaryLine) {
  TempDir dir;
  const auto r = run_stipple("sample --width 20 --height 20 --radius 1 -o " +
                             (dir / "p.csv").string());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("sampled "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("points/s"), std::string::npos);
}

TEST(SampleCli, PointsRoundTripExactly) {
  // The written numbers read back to the very doubles the sampler made.
  ConstantSizing field({7.3, 4.1}, 0.37);
  MpsOptions options;
  options.seed = 11;
  const auto direct = maximal_poisson_disk_sample(field, options);
  TempDir dir;
  ASSERT_EQ(run_stipple("sample --width 7.3 --height 4.1 --radius 0.37 --seed 11 -q -o " +
                        (dir / "p.csv").string())
                .exit_code,
            0);
  const std::string text = test::read_file(dir / "p.csv");
  ASSERT_EQ(count_lines(text), direct.size() + 1);
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "x,y,r");
  for (const Sample& s : direct) {
    std::getline(in, line);
    double x, y, r;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &x, &y, &r), 3);
    ASSERT_EQ(x, s.x);
    ASSERT_EQ(y, s.y);
    ASSERT_EQ(r, s.r);
  }
}

// The photo case of the property tests: the paper's field on a real photo, many seeds.
TEST(SampleCli, PhotoFieldSamplesAreConflictFreeAndMaximal) {
  // A 160 x 120 crop of the coins photo (with its border, coins and background), to keep
  // 50 seeds quick; the whole photo is sampled by SizingFormOnCamera and the render tests.
  const auto photo = sizing::load_gray_image(test::shared_image("coins.png"));
  sizing::GrayImage gray;
  gray.width = 160;
  gray.height = 120;
  for (int y = 0; y < gray.height; ++y) {
    for (int x = 0; x < gray.width; ++x) gray.values.push_back(photo.at(x + 100, y + 80));
  }
  const GridSizing field = sizing::stippling_sizing_field(gray, std::sqrt(2.0), 9);
  for (int seed = 1; seed <= 50; ++seed) {
    MpsOptions options;
    options.seed = seed;
    const auto samples = maximal_poisson_disk_sample(field, options);
    ASSERT_TRUE(find_conflicts(samples).empty()) << "seed " << seed;
    ASSERT_TRUE(uncovered_power_vertices(samples, field.domain()).covered()) << "seed " << seed;
  }
}

TEST(SampleCli, SizingFormOnCamera) {
  TempDir dir;
  const auto out = dir / "camera.csv";
  const auto r = run_stipple("sample --sizing '" + test::shared_image("camera.png").string() +
                             "' --seed 3 -q -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto check = run_stipple("check " + out.string() + " --width 512 --height 512");
  EXPECT_EQ(check.exit_code, 0) << check.output;
}

// `sample --sizing` samples the field `render` samples: with --sift and the same seed, rmin and
// contrast, its points are the render's points file, byte for byte.
TEST(SampleCli, SizingFieldIsTheFieldRenderSamples) {
  TempDir dir;
  const std::string photo = "'" + test::shared_image("coins.png").string() + "'";
  for (const std::string flags : {" --seed 4", " --seed 2 --rmin 3 --contrast 5"}) {
    const auto rendered = dir / "render.csv", sampled = dir / "sample.csv";
    const auto r = run_stipple("render " + photo + " -o " + (dir / "render.svg").string() +
                               " --points " + rendered.string() + " -q" + flags);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto s =
        run_stipple("sample --sizing " + photo + " --sift -q -o " + sampled.string() + flags);
    ASSERT_EQ(s.exit_code, 0) << s.output;
    const std::string points = test::read_file(rendered);
    EXPECT_GT(count_lines(points), 1000u) << flags;
    EXPECT_EQ(points, test::read_file(sampled)) << flags;
  }
}

TEST(CheckCli, FindsConflictsAndHoles) {
  TempDir dir;
  test::write_file(dir / "conflict.csv", "x,y,r\n0.5,0.5,1\n0.9,0.5,1\n");
  auto r = run_stipple("check " + (dir / "conflict.csv").string() + " --width 1 --height 1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("conflicts: 1\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("valid: no"), std::string::npos);

  test::write_file(dir / "hole.csv", "x,y,r\n0.5,0.5,0.6\n");
  r = run_stipple("check " + (dir / "hole.csv").string() + " --width 2 --height 1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("conflicts: 0\n"), std::string::npos);
  EXPECT_EQ(r.output.find("uncovered: 0\n"), std::string::npos) << r.output;
}

struct BadPoints {
  std::string name, content, message;
};

class CheckCliBadInput : public ::testing::TestWithParam<BadPoints> {};

TEST_P(CheckCliBadInput, OneLineNamingFileAndLine) {
  TempDir dir;
  const auto path = dir / "points.csv";
  test::write_file(path, GetParam().content);
  const auto r = run_stipple("check " + path.string() + " --width 10 --height 10");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(count_lines(r.output), 1u) << r.output;
  EXPECT_NE(r.output.find(path.string() + GetParam().message), std::string::npos) << r.output;
}

INSTANTIATE_TEST_SUITE_P(
    Files, CheckCliBadInput,
    ::testing::Values(
        BadPoints{"empty", "", ": empty file"},
        BadPoints{"no_header", "1,2,3\n", ":1: expected the header"},
        BadPoints{"two_columns", "x,y,r\n1,2,1\n3,4\n", ":3: expected 3 columns"},
        BadPoints{"four_columns", "x,y,r\n1,2,1,4\n", ":2: expected 3 columns"},
        BadPoints{"not_a_number", "x,y,r\n1,abc,1\n", ":2: column 2 is not a number"},
        BadPoints{"nan", "x,y,r\n1,nan,1\n", ":2: column 2 is not finite"},
        BadPoints{"negative_radius", "x,y,r\n1,1,-1\n", ":2: radius must be positive"},
        BadPoints{"outside", "x,y,r\n1,1,1\n11,1,1\n", ":3: point (11, 1) lies outside"},
        BadPoints{"ink_not_an_index", "x,y,r,ink\n1,1,1,0\n2,2,1,1.5\n",
                  ":3: the ink must be an index in [0, 65535]"},
        BadPoints{"ink_missing", "x,y,r,ink\n1,1,1\n", ":2: expected 4 columns (x,y,r,ink)"}),
    [](const auto& param_info) { return param_info.param.name; });

TEST(CheckCli, MissingFile) {
  const auto r = run_stipple("check /nonexistent/points.csv --width 1 --height 1");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.output.find("/nonexistent/points.csv: no such file"), std::string::npos);
}

TEST(SampleCli, BadArgumentsLeaveNoOutput) {
  TempDir dir;
  const auto out = dir / "p.csv";
  for (const std::string args :
       {"--width 0 --height 1 --radius 1", "--width 10 --height -1 --radius 1",
        "--width 10 --height 10 --radius nan", "--width 10 --height 10 --radius inf",
        "--width 10 --height 10", "--width 1e6 --height 1e6 --radius 0.001",
        "--sizing /nonexistent.png", "--width 10 --height 10 --radius 1 --method xyz"}) {
    const auto r = run_stipple("sample " + args + " -o " + out.string());
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_EQ(count_lines(r.output), 1u) << args << ": " << r.output;
    EXPECT_EQ(r.output.rfind("stipple: error: ", 0), 0u) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
  // Not an image at all, and a truncated one.
  test::write_file(dir / "fake.png", "this is not a png");
  auto r = run_stipple("sample --sizing " + (dir / "fake.png").string() + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find((dir / "fake.png").string()), std::string::npos);
  const std::string png = test::read_file(test::shared_image("camera.png"));
  test::write_file(dir / "cut.png", png.substr(0, png.size() / 3));
  r = run_stipple("sample --sizing " + (dir / "cut.png").string() + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(SampleCli, RefusesHugeRequestsUnlessAllowed) {
  TempDir dir;
  auto r = run_stipple("sample --width 1000 --height 1000 --radius 0.1 --max-points 1e6 -o " +
                       (dir / "p.csv").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("about 7e+07 points"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--max-points"), std::string::npos);
}

TEST(SampleCli, UnwritableOutputFolder) {
  const auto r = run_stipple("sample --width 5 --height 5 --radius 1 -o /nonexistent/dir/p.csv");
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.output.find("/nonexistent/dir/p.csv"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace stipple
