#pragma once
// JPEG read in-process with libjpeg(-turbo), with the same values and header as OpenImageIO
// 2.4's reader (tests/imageio compares the two): its default decompression settings (the
// library's default IDCT and fancy upsampling), grayscale as one channel, YCbCr and RGB as
// three, CMYK and YCCK as three by OpenImageIO's C*K product, every libjpeg warning (a
// truncated or corrupt file) an error, and the orientation of the last EXIF block or XMP
// packet. Files in a colour space libjpeg cannot name are left to OpenImageIO.

#include <filesystem>
#include <memory>
#include <string>

#include "stipple/imageio/image_io.hpp"

namespace stipple::imageio {

/// A reader for a JPEG file, or null when this reader leaves the file to OpenImageIO, or null
/// with `error` set when the file is damaged.
std::unique_ptr<ImageReader> open_jpeg(const std::filesystem::path& path, std::string& error);

}  // namespace stipple::imageio
