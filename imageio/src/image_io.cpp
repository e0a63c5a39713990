#include "stipple/imageio/image_io.hpp"

#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <vector>

#include "backend.hpp"
#include "png_reader.hpp"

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
      auto entry = reinterpret_cast<StippleOiioBackendFunction>(
          dlsym(handle, "stipple_oiio_backend"));
      if (!entry) {
        p.error = "the OpenImageIO plugin " + file.string() + " has no stipple_oiio_backend";
        return;
      }
      p.backend = entry();
      loaded = true;
      return;
    }
    p.error = "the OpenImageIO plugin libstipple_oiio.so is not installed (looked in " +
              tried + ")";
  });
  return p;
}

}  // namespace

std::unique_ptr<ImageReader> open_image_with_openimageio(const fs::path& path,
                                                         std::string& error) {
  Plugin& p = plugin();
  if (!p.backend) {
    error = p.error;
    return nullptr;
  }
  return p.backend->open(path, error);
}

std::unique_ptr<ImageReader> open_image(const fs::path& path, std::string& error) {
  if (has_png_signature(path)) {
    std::string png_error;
    if (auto reader = open_png(path, png_error)) return reader;
    if (!png_error.empty()) {
      error = png_error;
      return nullptr;
    }
  }
  return open_image_with_openimageio(path, error);
}

bool write_image(const fs::path& path, const RasterFile& raster, std::string& error) {
  Plugin& p = plugin();
  if (!p.backend) {
    error = p.error;
    return false;
  }
  return p.backend->write(path, raster, error);
}

bool openimageio_loaded() { return loaded; }

}  // namespace stipple::imageio
