#pragma once
// TIFF read in-process with libtiff, with the same values and header as OpenImageIO 2.4's
// reader (tests/imageio compares the two) for the files photos come in: 8- or 16-bit
// unsigned samples, interleaved, grayscale (min-is-black) or RGB, with extra samples and
// alpha as the ExtraSamples tag says, in strips or tiles, with any compression libtiff
// decodes, oriented by the Orientation tag or an XMP packet. Everything else (palette,
// min-is-white, CMYK, YCbCr, Lab, 1- to 4-bit, 32-bit or float samples, separate planes,
// volumes) is left to OpenImageIO. libtiff's messages go to the reader, never to stderr.

#include <filesystem>
#include <memory>
#include <string>

#include "stipple/imageio/image_io.hpp"

namespace stipple::imageio {

/// A reader for the first image of a TIFF file, or null when this reader leaves the file to
/// OpenImageIO, or null with `error` set when the file is damaged.
std::unique_ptr<ImageReader> open_tiff(const std::filesystem::path& path, std::string& error);

}  // namespace stipple::imageio
