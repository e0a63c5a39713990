// Replays every input the fuzzers keep (fuzz/regressions/: inputs that once crashed or hung a
// reader, kept after the fix; fuzz/corpus/: the seeds) through open_checked_image and a read
// of every row: each must give a clean image or a one-line error, and never crash.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "stipple/imageio/image_io.hpp"

namespace stipple::imageio {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> kept_inputs(const fs::path& folder) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file() && entry.path().filename() != "README.md") {
      files.push_back(entry.path());
    }
  }
  return files;
}

/// True for a clean image; false with a one-line `reason` for a clean error.
bool decodes(const fs::path& file, std::string& reason) {
  ImageLimits limits;
  limits.max_pixels = 4'000'000;  // as the fuzzers: what a real loader checks before reading
  auto in = open_checked_image(file, limits, reason);
  if (!in) return false;
  const ImageHeader& h = in->header();
  std::vector<float> values(std::size_t(h.width) * h.height * h.channels);
  if (h.tiled ? in->read_all(values.data()) : in->read_rows(0, h.height, values.data())) {
    return true;
  }
  reason = in->error();
  return false;
}

TEST(FuzzRegressions, EveryKeptInputGivesAnImageOrAOneLineError) {
  const fs::path root = fs::path(STIPPLE_SOURCE_DIR) / "fuzz";
  std::size_t regressions = 0, seeds = 0;
  for (const char* folder : {"regressions", "corpus"}) {
    for (const fs::path& file : kept_inputs(root / folder)) {
      SCOPED_TRACE(file.string());
      std::string reason;
      const bool ok = decodes(file, reason);
      if (!ok) {
        EXPECT_EQ(reason.find('\n'), std::string::npos) << reason;
      }
      if (std::string(folder) == "corpus") {
        EXPECT_TRUE(ok) << "a seed must be a valid image: " << reason;
        ++seeds;
      } else {
        ++regressions;
      }
    }
  }
  EXPECT_GE(seeds, 14u);  // make_seeds writes 14
  EXPECT_GE(regressions, 1u);
}

}  // namespace
}  // namespace stipple::imageio
