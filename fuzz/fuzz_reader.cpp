// libFuzzer target for one in-process reader (STIPPLE_FUZZ_READER: open_png, open_jpeg,
// open_tiff or open_webp): the input becomes a file, the reader opens it and, when its header
// is within the harness's limits, reads every row. A clean error or a clean image are both
// fine; a crash, a leak, undefined behaviour or an error message of several lines are not.

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "jpeg_reader.hpp"
#include "png_reader.hpp"
#include "tiff_reader.hpp"
#include "webp_reader.hpp"

namespace {

// A memory-backed file, rewritten for each input: the readers take a path.
struct InputFile {
  int fd = -1;
  std::string path;
  InputFile() {
    fd = memfd_create("stipple-fuzz", 0);
    if (fd < 0) std::abort();
    path = "/proc/self/fd/" + std::to_string(fd);
  }
  void write(const std::uint8_t* data, std::size_t size) {
    if (ftruncate(fd, 0) != 0 || pwrite(fd, data, size, 0) != ssize_t(size)) std::abort();
  }
};

void check_one_line(const std::string& message) {
  if (message.find('\n') != std::string::npos) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static InputFile file;
  file.write(data, size);
  std::string error;
  auto reader = stipple::imageio::STIPPLE_FUZZ_READER(file.path, error);
  check_one_line(error);
  if (!reader) return 0;
  const stipple::imageio::ImageHeader& h = reader->header();
  // Small images only: the size limits of the real loaders are checked before any read.
  if (h.width <= 0 || h.height <= 0 || h.channels <= 0 || h.channels > 64 ||
      std::uint64_t(h.width) * std::uint64_t(h.height) * std::uint64_t(h.channels) > 4'000'000) {
    return 0;
  }
  std::vector<float> values(std::size_t(h.width) * h.height * h.channels);
  const bool ok = h.tiled ? reader->read_all(values.data())
                          : reader->read_rows(0, h.height / 2, values.data()) &&
                                reader->read_rows(h.height / 2, h.height,
                                                  values.data() + std::size_t(h.width) *
                                                                      (h.height / 2) * h.channels);
  if (!ok) check_one_line(reader->error());
  return 0;
}
