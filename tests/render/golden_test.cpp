// Golden digests: the SHA-256 of the PNG, SVG and PDF of three bundled photos rendered in every
// bundled preset, made through the real CLI and compared with tests/render/data/
// golden_digests.txt. A refactor keeps every byte; a change that alters the look on purpose
// regenerates the file in the same commit (STIPPLE_UPDATE_GOLDEN=1 ctest -R Golden) and says why.
//
// Sanitizer builds may compile floating point differently, so they check only that every
// render succeeds and is deterministic against itself (the release build holds the digests).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace stipple::test {
namespace {

namespace fs = std::filesystem;

const fs::path kDigests = fs::path(STIPPLE_SOURCE_DIR) / "tests/render/data/golden_digests.txt";
const std::vector<std::string> kPhotos = {"camera.png", "horse.png", "hubble_deep_field.jpg"};
const std::vector<std::string> kFormats = {"png", "svg", "pdf"};

std::vector<std::string> bundled_presets() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(fs::path(STIPPLE_SOURCE_DIR) / "styles/presets"))
    if (entry.path().extension() == ".toml") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string sha256(const fs::path& file) {
  const CommandResult r = run_command("sha256sum '" + file.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return r.output.substr(0, 64);
}

std::map<std::string, std::string> read_digests() {
  std::map<std::string, std::string> digests;
  std::ifstream in(kDigests);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string name, digest;
    fields >> name >> digest;
    digests[name] = digest;
  }
  return digests;
}

bool sanitized_build() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#else
  return false;
#endif
}

TEST(Golden, EveryPresetOnThreePhotosKeepsItsBytes) {
  const std::vector<std::string> presets = bundled_presets();
  ASSERT_GE(presets.size(), 8u);
  TempDir dir;
  std::map<std::string, std::string> now;
  for (const std::string& photo : kPhotos) {
    const std::string stem = fs::path(photo).stem().string();
    for (const std::string& preset : presets) {
      std::string outputs;
      for (const std::string& format : kFormats)
        outputs += " -o '" + (dir / (stem + "-" + preset + "." + format)).string() + "'";
      const CommandResult r = run_stipple("render -q '" + std::string(STIPPLE_SOURCE_DIR) +
                                          "/gallery/photos/" + photo + "' --style " + preset +
                                          outputs);
      ASSERT_EQ(r.exit_code, 0) << photo << " " << preset << ": " << r.output;
      for (const std::string& format : kFormats) {
        const std::string name = stem + "-" + preset + "." + format;
        now[name] = sha256(dir / name);
      }
    }
  }
  if (std::getenv("STIPPLE_UPDATE_GOLDEN")) {
    std::ofstream out(kDigests);
    out << "# SHA-256 of `stipple render PHOTO --style PRESET -o NAME` (tests/render/"
           "golden_test.cpp)\n";
    for (const auto& [name, digest] : now) out << name << " " << digest << "\n";
    GTEST_SKIP() << "wrote " << now.size() << " digests to " << kDigests;
  }
  if (sanitized_build()) {
    // The same render twice gives the same bytes here too.
    const CommandResult r = run_stipple("render -q '" + std::string(STIPPLE_SOURCE_DIR) +
                                        "/gallery/photos/camera.png' -o '" +
                                        (dir / "again.png").string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const CommandResult d = run_stipple("render -q '" + std::string(STIPPLE_SOURCE_DIR) +
                                        "/gallery/photos/camera.png' -o '" +
                                        (dir / "again2.png").string() + "'");
    ASSERT_EQ(d.exit_code, 0) << d.output;
    EXPECT_EQ(sha256(dir / "again.png"), sha256(dir / "again2.png"));
    GTEST_SKIP() << "sanitizer build: digests are checked by the release build";
  }
  const std::map<std::string, std::string> golden = read_digests();
  ASSERT_EQ(golden.size(), now.size()) << kDigests;
  for (const auto& [name, digest] : now) {
    const auto it = golden.find(name);
    ASSERT_NE(it, golden.end()) << name << " has no golden digest";
    EXPECT_EQ(it->second, digest) << name << " changed";
  }
}

}  // namespace
}  // namespace stipple::test
