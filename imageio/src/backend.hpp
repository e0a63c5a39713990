#pragma once
// The interface between stipple_imageio and the OpenImageIO plugin (one compiler, one C++
// library: C++ types may cross it). The plugin exports stipple_oiio_backend().

#include <filesystem>
#include <memory>
#include <string>

#include "stipple/imageio/image_io.hpp"

namespace stipple::imageio {

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::unique_ptr<ImageReader> open(const std::filesystem::path& path,
                                            std::string& error) = 0;
  virtual bool write(const std::filesystem::path& path, const RasterFile& raster,
                     std::string& error) = 0;
};

}  // namespace stipple::imageio

extern "C" {
/// The plugin's entry point: a process-wide backend, never freed.
using StippleOiioBackendFunction = stipple::imageio::Backend* (*)();
stipple::imageio::Backend* stipple_oiio_backend();
}
