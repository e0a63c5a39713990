#pragma once
// The one piece of a file's metadata that changes its pixels: the EXIF orientation, as
// OpenImageIO reads it from an EXIF block (JPEG APP1, WebP EXIF chunk) or an XMP packet.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace stipple::imageio {

/// The Orientation tag (0x0112) of the first IFD of an EXIF block that starts with the TIFF
/// header ("II*\0" or "MM\0*"), or nothing when the block has none or is malformed. Reads
/// only inside `size` bytes, whatever the offsets in the block say.
std::optional<int> exif_orientation(const std::uint8_t* data, std::size_t size);

/// The tiff:Orientation of an XMP packet in element form (<tiff:Orientation>6</...>), or
/// nothing: like OpenImageIO 2.4, the attribute form is not read.
std::optional<int> xmp_orientation(std::string_view xmp);

}  // namespace stipple::imageio
