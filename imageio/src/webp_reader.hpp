#pragma once
// WebP read in-process with libwebp, with the same values and header as OpenImageIO 2.4's
// reader (tests/imageio compares the two): three channels, or four when the file declares
// alpha, the colour then premultiplied by alpha in 8 bits as OpenImageIO does (its header
// nevertheless says straight alpha, and callers composite accordingly), and the orientation
// of the EXIF chunk read as OpenImageIO reads it (after a 6-byte "Exif\0\0" prefix).
// Animations are left to OpenImageIO.

#include <filesystem>
#include <memory>
#include <string>

#include "stipple/imageio/image_io.hpp"

namespace stipple::imageio {

/// A reader for a WebP file, or null when this reader leaves the file to OpenImageIO, or null
/// with `error` set when the file is damaged.
std::unique_ptr<ImageReader> open_webp(const std::filesystem::path& path, std::string& error);

}  // namespace stipple::imageio
