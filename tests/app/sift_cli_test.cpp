// End-to-end tests of `stipple sift` through the real binary.

#include <gtest/gtest.h>

#include <string>

#include "test_support.hpp"

namespace stipple::test {
namespace {

std::size_t count_lines(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

std::string quoted(const std::filesystem::path& p) {
  return "'" + p.string() + "'";
}

TEST(SiftCli, SiftsAValidSampleIntoAValidSmallerOne) {
  TempDir dir;
  const auto in = dir / "in.csv", out = dir / "out.csv";
  ASSERT_EQ(
      run_stipple("sample --width 30 --height 20 --radius 1 --seed 3 -o " + quoted(in)).exit_code,
      0);
  const CommandResult r =
      run_stipple("sift " + quoted(in) + " --width 30 --height 20 --seed 5 -o " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* key : {"points in:", "points out:", "reduction:", "pairs tried:", "seconds:"}) {
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
  }
  EXPECT_LT(count_lines(read_file(out)), count_lines(read_file(in)));
  const CommandResult check = run_stipple("check " + quoted(out) + " --width 30 --height 20");
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("valid: yes"), std::string::npos) << check.output;
}

TEST(SiftCli, SameInputAndSeedGiveTheSameBytes) {
  TempDir dir;
  const auto in = dir / "in.csv", a = dir / "a.csv", b = dir / "b.csv", c = dir / "c.csv";
  ASSERT_EQ(run_stipple("sample --width 25 --height 25 --radius 1 -o " + quoted(in)).exit_code, 0);
  const std::string common = "sift " + quoted(in) + " --width 25 --height 25 -q ";
  ASSERT_EQ(run_stipple(common + "--seed 9 -o " + quoted(a)).exit_code, 0);
  ASSERT_EQ(run_stipple(common + "--seed 9 -o " + quoted(b)).exit_code, 0);
  ASSERT_EQ(run_stipple(common + "--seed 10 -o " + quoted(c)).exit_code, 0);
  EXPECT_EQ(read_file(a), read_file(b));
  EXPECT_NE(read_file(a), read_file(c));
}

TEST(SiftCli, RefusesConflictsAndHolesUnlessForced) {
  TempDir dir;
  const auto in = dir / "bad.csv", out = dir / "out.csv";
  // Two points 0.5 apart with r = 1 (a conflict), and the far corner of 6 x 2 uncovered.
  write_file(in, "x,y,r\n1,1,1\n1.5,1,1\n");
  const CommandResult r =
      run_stipple("sift " + quoted(in) + " --width 6 --height 2 -o " + quoted(out));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("1 conflicts"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("uncovered power vertices"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  const CommandResult forced =
      run_stipple("sift " + quoted(in) + " --width 6 --height 2 --force -o " + quoted(out));
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(SiftCli, VariableRadiiNeedTheirField) {
  TempDir dir;
  const auto in = dir / "in.csv", out = dir / "out.csv";
  write_file(in, "x,y,r\n0.5,0.5,1\n1.5,0.5,2\n");
  const CommandResult r =
      run_stipple("sift " + quoted(in) + " --width 2 --height 1 -o " + quoted(out));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--sizing"), std::string::npos) << r.output;
}

TEST(SiftCli, PointsOutsideTheDomainAreBadInput) {
  TempDir dir;
  const auto in = dir / "in.csv", out = dir / "out.csv";
  write_file(in, "x,y,r\n0.5,0.5,1\n3,0.5,1\n");
  const CommandResult r =
      run_stipple("sift " + quoted(in) + " --width 2 --height 1 -o " + quoted(out));
  EXPECT_EQ(r.exit_code, 3) << r.output;
}

TEST(SiftCli, SiftsAnImageFieldSample) {
  const auto image = shared_image("camera.png");
  if (!std::filesystem::exists(image)) GTEST_SKIP() << "no " << image;
  TempDir dir;
  const auto in = dir / "in.csv", out = dir / "out.csv";
  ASSERT_EQ(
      run_stipple("sample --sizing " + quoted(image) + " --rmin 4 -q -o " + quoted(in)).exit_code,
      0);
  const CommandResult r = run_stipple("sift " + quoted(in) + " --sizing " + quoted(image) +
                                      " --rmin 4 -o " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_LT(count_lines(read_file(out)), count_lines(read_file(in)));
}

}  // namespace
}  // namespace stipple::test
