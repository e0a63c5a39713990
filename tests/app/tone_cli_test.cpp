// stipple tone, end to end through the binary.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "test_support.hpp"

namespace stipple::test {
namespace {

// Appended rather than "'" + string, on which GCC 12 warns falsely (-Wrestrict).
std::string q(const std::filesystem::path& path) {
  std::string quoted(1, '\'');
  quoted += path.string();
  quoted += '\'';
  return quoted;
}

/// The number after `"key": ` in JSON output; NaN when absent.
double json_value(const std::string& output, const std::string& key) {
  const std::string tag = "\"" + key + "\": ";
  const std::size_t at = output.find(tag);
  if (at == std::string::npos) return std::nan("");
  return std::stod(output.substr(at + tag.size()));
}

TEST(ToneCli, APhotoAgainstItselfHasNoError) {
  const auto photo = shared_image("camera.png");
  const CommandResult r = run_stipple("tone " + q(photo) + " " + q(photo));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.rfind("MAE 0.0000  bias +0.0000  near edges 0.0000  elsewhere 0.0000\n", 0),
            0u)
      << r.output;
  EXPECT_NE(r.output.find("on 512 x 512 photo pixels"), std::string::npos) << r.output;
}

TEST(ToneCli, JsonOfARender) {
  TempDir dir;
  const auto photo = shared_image("camera.png");
  const auto render = dir / "camera.png";
  ASSERT_EQ(run_stipple("render " + q(photo) + " -o " + q(render) + " --dpi 100 -q").exit_code, 0);
  const CommandResult r = run_stipple("tone " + q(photo) + " " + q(render) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.front(), '{');
  EXPECT_NE(r.output.find("\"photo\": \"" + photo.string() + "\""), std::string::npos);
  const double mae = json_value(r.output, "mae");
  const double bias = json_value(r.output, "bias");
  EXPECT_GT(mae, 0.005) << r.output;  // stipples are not the photo (camera.png: about 0.010)
  EXPECT_LT(mae, 0.5) << r.output;
  EXPECT_LE(std::abs(bias), mae);
  EXPECT_EQ(json_value(r.output, "width"), 512);
  EXPECT_EQ(json_value(r.output, "height"), 512);
  EXPECT_EQ(json_value(r.output, "near_pixels") + json_value(r.output, "far_pixels"), 512 * 512);
  const double near = json_value(r.output, "mae_near_edges");
  const double elsewhere = json_value(r.output, "mae_elsewhere");
  EXPECT_NEAR(json_value(r.output, "near_to_elsewhere"), near / elsewhere, 1e-6);

  // The text form prints the same figures, rounded.
  const CommandResult text = run_stipple("tone " + q(photo) + " " + q(render));
  ASSERT_EQ(text.exit_code, 0) << text.output;
  char expected[64];
  std::snprintf(expected, sizeof expected, "MAE %.4f  bias %+.4f", mae, bias);
  EXPECT_EQ(text.output.rfind(expected, 0), 0u) << text.output << " vs " << expected;
}

TEST(ToneCli, BadInputsAreOneLineWithTheFileAndExitThree) {
  TempDir dir;
  const auto photo = shared_image("camera.png");
  const auto missing = dir / "missing.png";
  const CommandResult absent = run_stipple("tone " + q(photo) + " " + q(missing));
  EXPECT_EQ(absent.exit_code, 3);
  EXPECT_EQ(absent.output, "stipple: error: " + missing.string() + ": no such file\n");

  write_file(dir / "notes.png", "these are notes, not a picture\n");
  const CommandResult garbage = run_stipple("tone " + q(dir / "notes.png") + " " + q(photo));
  EXPECT_EQ(garbage.exit_code, 3);
  EXPECT_EQ(garbage.output.rfind("stipple: error: " + (dir / "notes.png").string() + ": ", 0), 0u)
      << garbage.output;
  EXPECT_EQ(garbage.output.find('\n'), garbage.output.size() - 1) << garbage.output;

  write_file(dir / "empty.jpg", "");
  const CommandResult empty = run_stipple("tone " + q(photo) + " " + q(dir / "empty.jpg"));
  EXPECT_EQ(empty.exit_code, 3);
  EXPECT_EQ(empty.output, "stipple: error: " + (dir / "empty.jpg").string() + ": empty file\n");
}

TEST(ToneCli, ColorOfAPhotoAgainstItselfHasNoError) {
  const auto photo = shared_image("chelsea.png");
  const CommandResult r = run_stipple("tone " + q(photo) + " " + q(photo) + " --color");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output,
            "dE2000 mean 0.0000  p95 0.0000  |dL*| 0.0000  L* bias +0.0000\n"
            "on 451 x 300 photo pixels\n");
}

// A colour photo against its grayscale render: the colour is gone (a large DE2000) while the
// lightness, drawn from the photo's luma, stays close; the tone figures without --color are
// unchanged by the flag's existence.
TEST(ToneCli, ColorJsonOfARender) {
  TempDir dir;
  const auto photo = shared_image("chelsea.png");
  const auto render = dir / "chelsea.png";
  ASSERT_EQ(run_stipple("render " + q(photo) + " -o " + q(render) + " --dpi 100 -q").exit_code, 0);
  const CommandResult r = run_stipple("tone " + q(photo) + " " + q(render) + " --color --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.front(), '{');
  EXPECT_NE(r.output.find("\"photo\": \"" + photo.string() + "\""), std::string::npos);
  EXPECT_NE(r.output.find("\"render\": \"" + render.string() + "\""), std::string::npos);
  EXPECT_EQ(json_value(r.output, "width"), 451);
  EXPECT_EQ(json_value(r.output, "height"), 300);
  const double mean = json_value(r.output, "mean_delta_e");
  const double p95 = json_value(r.output, "p95_delta_e");
  const double abs_dl = json_value(r.output, "mean_abs_delta_l");
  const double bias = json_value(r.output, "lightness_bias");
  EXPECT_GT(mean, 2.0) << r.output;  // a gray render of an orange cat
  EXPECT_LT(mean, 40.0) << r.output;
  EXPECT_GE(p95, mean) << r.output;
  EXPECT_LE(std::abs(bias), abs_dl) << r.output;
  EXPECT_EQ(r.output.find("\"mae\""), std::string::npos) << r.output;

  const CommandResult text = run_stipple("tone " + q(photo) + " " + q(render) + " --color");
  ASSERT_EQ(text.exit_code, 0) << text.output;
  char expected[128];
  std::snprintf(expected, sizeof expected,
                "dE2000 mean %.4f  p95 %.4f  |dL*| %.4f  L* bias %+.4f\n", mean, p95, abs_dl, bias);
  EXPECT_EQ(text.output.rfind(expected, 0), 0u) << text.output << " vs " << expected;

  const CommandResult tone = run_stipple("tone " + q(photo) + " " + q(render));
  ASSERT_EQ(tone.exit_code, 0) << tone.output;
  EXPECT_EQ(tone.output.rfind("MAE ", 0), 0u) << tone.output;
}

TEST(ToneCli, ColorBadInputsAreOneLineWithTheFileAndExitThree) {
  TempDir dir;
  const auto photo = shared_image("chelsea.png");
  const auto missing = dir / "missing.png";
  const CommandResult absent = run_stipple("tone " + q(photo) + " " + q(missing) + " --color");
  EXPECT_EQ(absent.exit_code, 3);
  EXPECT_EQ(absent.output, "stipple: error: " + missing.string() + ": no such file\n");

  write_file(dir / "notes.png", "these are notes, not a picture\n");
  const CommandResult garbage =
      run_stipple("tone " + q(dir / "notes.png") + " " + q(photo) + " --color --json");
  EXPECT_EQ(garbage.exit_code, 3);
  EXPECT_EQ(garbage.output.rfind("stipple: error: " + (dir / "notes.png").string() + ": ", 0), 0u)
      << garbage.output;
  EXPECT_EQ(garbage.output.find('\n'), garbage.output.size() - 1) << garbage.output;
}

TEST(ToneCli, MissingArgumentIsAUsageError) {
  const CommandResult r = run_stipple("tone " + q(shared_image("camera.png")));
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

}  // namespace
}  // namespace stipple::test
