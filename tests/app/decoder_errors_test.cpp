// End-to-end: `stipple render` of a truncated or corrupt PNG, JPEG, TIFF or WebP file prints
// one error line naming the file, exits with the image-error code, and writes nothing.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace stipple {
namespace {

namespace fs = std::filesystem;
using test::run_stipple;
using test::TempDir;

std::size_t count_lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

struct Damaged {
  std::string name;
  std::string bytes;
};

/// Valid files of each format (the fuzzers' seeds and a bundled photo), cut short and with
/// their data overwritten.
std::vector<Damaged> damaged_files() {
  const fs::path seeds = fs::path(STIPPLE_SOURCE_DIR) / "fuzz" / "corpus";
  const std::vector<std::pair<std::string, fs::path>> sources = {
      {"png", test::shared_image("camera.png")},
      {"jpg", test::shared_image("rocket.jpg")},
      {"tif", seeds / "tiff" / "rgba16_lzw.tif"},
      {"webp", seeds / "webp" / "lossless_alpha.webp"},
  };
  std::vector<Damaged> files;
  for (const auto& [extension, source] : sources) {
    const std::string bytes = test::read_file(source);
    EXPECT_GT(bytes.size(), 100u) << source;
    if (bytes.size() <= 100) continue;
    files.push_back({"cut_header." + extension, bytes.substr(0, 30)});
    files.push_back({"cut_half." + extension, bytes.substr(0, bytes.size() / 2)});
    std::string zeroed = bytes;
    zeroed.replace(bytes.size() / 2, 40, std::string(40, '\xff'));
    files.push_back({"overwritten." + extension, zeroed.substr(0, bytes.size() * 3 / 4)});
  }
  return files;
}

TEST(DecoderErrors, RenderOfADamagedFileFailsWithOneLineAndWritesNothing) {
  TempDir dir;
  const auto files = damaged_files();
  EXPECT_EQ(files.size(), 12u);
  for (const Damaged& f : files) {
    const fs::path in = dir / f.name, out = dir / "out.png";
    test::write_file(in, f.bytes);
    const auto r = run_stipple("render " + in.string() + " -o " + out.string());
    EXPECT_EQ(r.exit_code, 3) << f.name << ": " << r.output;
    EXPECT_EQ(count_lines(r.output), 1u) << f.name << ": " << r.output;
    EXPECT_EQ(r.output.rfind("stipple: error: ", 0), 0u) << f.name << ": " << r.output;
    EXPECT_NE(r.output.find(in.string()), std::string::npos) << f.name << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << f.name;
  }
}

TEST(DecoderErrors, SampleAndToneOfADamagedJpegFailToo) {
  TempDir dir;
  const std::string bytes = test::read_file(test::shared_image("rocket.jpg"));
  const fs::path in = dir / "cut.jpg", out = dir / "p.csv";
  test::write_file(in, bytes.substr(0, bytes.size() / 2));
  auto r = run_stipple("sample --sizing " + in.string() + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_EQ(count_lines(r.output), 1u) << r.output;
  EXPECT_NE(r.output.find(in.string()), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = run_stipple("tone " + in.string() + " " + test::shared_image("camera.png").string());
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_EQ(count_lines(r.output), 1u) << r.output;
  EXPECT_NE(r.output.find(in.string()), std::string::npos) << r.output;
}

}  // namespace
}  // namespace stipple
