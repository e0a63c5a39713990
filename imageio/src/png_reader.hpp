#pragma once
// PNG read in-process with libpng, with the same values and header as OpenImageIO's reader
// (tests/imageio compares the two), including the orientation of an eXIf chunk.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "stipple/imageio/image_io.hpp"

namespace stipple::imageio {

/// Whether the file starts with the PNG signature.
bool has_png_signature(const std::filesystem::path& path);

/// A reader for a PNG file (interlaced ones are decoded whole on the first read), or null
/// with `error` set when the file is damaged.
std::unique_ptr<ImageReader> open_png(const std::filesystem::path& path, std::string& error);

}  // namespace stipple::imageio
