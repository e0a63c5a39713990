#include "stipple/imageio/image_io.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "backend.hpp"
#include "jpeg_reader.hpp"
#include "png_reader.hpp"
#include "tiff_reader.hpp"
#include "webp_reader.hpp"

namespace stipple::imageio {
namespace fs = std::filesystem;
namespace {

fs::path executable_folder() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

std::atomic<bool> loaded{false};

struct Plugin {
  Backend* backend = nullptr;
  std::string error;
};

/// Loads the OpenImageIO plugin once: $STIPPLE_PLUGIN_DIR, then ../lib/stipple beside the
/// executable (the build tree and an installed tree), then where this build put it.
Plugin& plugin() {
  static Plugin p;
  static std::once_flag once;
  std::call_once(once, [] {
    std::vector<fs::path> candidates;
    if (const char* dir = std::getenv("STIPPLE_PLUGIN_DIR")) {
      candidates.push_back(fs::path(dir) / "libstipple_oiio.so");
    }
    const fs::path exe = executable_folder();
    if (!exe.empty()) candidates.push_back(exe / ".." / "lib" / "stipple" / "libstipple_oiio.so");
    candidates.push_back(STIPPLE_OIIO_PLUGIN_BUILT);
    std::string tried;
    for (const fs::path& file : candidates) {
      std::error_code ec;
      if (!fs::exists(file, ec)) {
        if (!tried.empty()) tried += ", ";
        tried += file.string();
        continue;
      }
      void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        const char* why = dlerror();
        p.error = "cannot load the OpenImageIO plugin " + file.string() + ": " +
                  (why ? why : "unknown error");
        return;
      }
      auto entry =
          reinterpret_cast<StippleOiioBackendFunction>(dlsym(handle, "stipple_oiio_backend"));
      if (!entry) {
        p.error = "the OpenImageIO plugin " + file.string() + " has no stipple_oiio_backend";
        return;
      }
      p.backend = entry();
      loaded = true;
      return;
    }
    p.error =
        "the OpenImageIO plugin libstipple_oiio.so is not installed (looked in " + tried + ")";
  });
  return p;
}

// Decoders inside OpenImageIO 2.4 (libpng, libtiff, ...) print "libpng error: ..." on stderr
// before OpenImageIO reports the same failure; the reader's one-line error is what a caller
// should show, so the process's stderr goes to /dev/null while OpenImageIO loads, opens, reads
// or closes a file. Nested and concurrent scopes share one redirection: the first saves and
// redirects stderr, the last restores it.
class QuietStderr {
 public:
  QuietStderr() {
    const std::lock_guard lock(mutex_);
    if (depth_++ > 0) return;
    std::fflush(stderr);
    saved_ = ::dup(STDERR_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, STDERR_FILENO);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    const std::lock_guard lock(mutex_);
    if (--depth_ > 0 || saved_ < 0) return;
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
    saved_ = -1;
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  static inline std::mutex mutex_;
  static inline int depth_ = 0;
  static inline int saved_ = -1;
};

/// An OpenImageIO reader whose every call, and its closing, runs under QuietStderr.
class QuietReader final : public ImageReader {
 public:
  explicit QuietReader(std::unique_ptr<ImageReader> reader) : reader_(std::move(reader)) {}
  ~QuietReader() override {
    const QuietStderr quiet;
    reader_.reset();
  }
  const ImageHeader& header() const override { return reader_->header(); }
  bool read_rows(int y0, int y1, float* out) override {
    const QuietStderr quiet;
    return reader_->read_rows(y0, y1, out);
  }
  bool read_all(float* out) override {
    const QuietStderr quiet;
    return reader_->read_all(out);
  }
  std::string error() override {
    const QuietStderr quiet;
    return reader_->error();
  }

 private:
  std::unique_ptr<ImageReader> reader_;
};

}  // namespace

std::unique_ptr<ImageReader> open_image_with_openimageio(const fs::path& path, std::string& error) {
  const QuietStderr quiet;
  Plugin& p = plugin();
  if (!p.backend) {
    error = p.error;
    return nullptr;
  }
  auto reader = p.backend->open(path, error);
  if (!reader) return nullptr;
  return std::make_unique<QuietReader>(std::move(reader));
}

namespace {

enum class Format { png, jpeg, tiff, webp, other };

// By content, as OpenImageIO also falls back to: a photo named .jpeg, .JPG or .jfif is read
// the same way.
Format sniff(const fs::path& path) {
  unsigned char b[12] = {};
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Format::other;
  const std::size_t n = std::fread(b, 1, sizeof b, f);
  std::fclose(f);
  if (n >= 8 && has_png_signature(path)) return Format::png;
  if (n >= 2 && b[0] == 0xff && b[1] == 0xd8) return Format::jpeg;
  if (n >= 4 && ((b[0] == 'I' && b[1] == 'I' && (b[2] == 42 || b[2] == 43) && b[3] == 0) ||
                 (b[0] == 'M' && b[1] == 'M' && b[2] == 0 && (b[3] == 42 || b[3] == 43)))) {
    return Format::tiff;
  }
  if (n >= 12 && std::memcmp(b, "RIFF", 4) == 0 && std::memcmp(b + 8, "WEBP", 4) == 0) {
    return Format::webp;
  }
  return Format::other;
}

}  // namespace

std::unique_ptr<ImageReader> open_image(const fs::path& path, std::string& error) {
  std::unique_ptr<ImageReader> (*open_in_process)(const fs::path&, std::string&) = nullptr;
  switch (sniff(path)) {
    case Format::png:
      open_in_process = open_png;
      break;
    case Format::jpeg:
      open_in_process = open_jpeg;
      break;
    case Format::tiff:
      open_in_process = open_tiff;
      break;
    case Format::webp:
      open_in_process = open_webp;
      break;
    case Format::other:
      break;
  }
  if (open_in_process) {
    // A reader returns null without a reason for a file it leaves to OpenImageIO.
    std::string reason;
    if (auto reader = open_in_process(path, reason)) return reader;
    if (!reason.empty()) {
      error = reason;
      return nullptr;
    }
  }
  return open_image_with_openimageio(path, error);
}

std::unique_ptr<ImageReader> open_checked_image(const fs::path& path, const ImageLimits& limits,
                                                std::string& problem) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return problem = "no such file", nullptr;
  if (fs::is_directory(path, ec)) return problem = "is a folder, not an image", nullptr;
  const auto size = fs::file_size(path, ec);
  if (ec) return problem = "cannot read: " + ec.message(), nullptr;
  if (size == 0) return problem = "empty file", nullptr;
  auto in = open_image(path, problem);
  if (!in) return nullptr;
  const ImageHeader& spec = in->header();
  if (spec.width <= 0 || spec.height <= 0 || spec.channels <= 0)
    return problem = "image has no pixels", nullptr;
  if (spec.depth > 1) return problem = "volume images are not supported", nullptr;
  if (spec.width > limits.max_side || spec.height > limits.max_side ||
      std::uint64_t(spec.width) * std::uint64_t(spec.height) > limits.max_pixels) {
    problem = "image of " + std::to_string(spec.width) + " x " + std::to_string(spec.height) +
              " pixels exceeds the limit of " + std::to_string(limits.max_pixels / 1'000'000) +
              " megapixels";
    return nullptr;
  }
  if (spec.channels > 64) return problem = "too many channels", nullptr;
  return in;
}

bool write_image(const fs::path& path, const RasterFile& raster, std::string& error) {
  Plugin& p = plugin();
  if (!p.backend) {
    error = p.error;
    return false;
  }
  return p.backend->write(path, raster, error);
}

bool openimageio_loaded() {
  return loaded;
}

}  // namespace stipple::imageio
