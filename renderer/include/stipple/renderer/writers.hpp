#pragma once
// The writers. The format is chosen by the output file's extension.

#include <cstdint>
#include <filesystem>
#include <string>

#include "stipple/renderer/drawing.hpp"

namespace stipple::renderer {

enum class OutputFormat { raster, svg, pdf };

/// .svg, .pdf, or a raster format OpenImageIO writes in 8 bits (.png, .tif/.tiff, .jpg/.jpeg,
/// .bmp, .webp, .tga). Case-insensitive. Throws RenderError "PATH: unknown output format ..."
/// otherwise.
OutputFormat output_format(const std::filesystem::path& path);

/// Raster outputs are refused (RenderError) above this many pixels.
inline constexpr std::uint64_t max_raster_pixels = 400'000'000;

/// The raster size of `page` at its dpi, in pixels (each side at least 1).
struct RasterSize {
  int width = 0, height = 0;
};
RasterSize raster_size(const Page& page);

/// Writes `drawing` on `page` to `file` in `format`; for raster formats the file's extension
/// picks the OpenImageIO writer (so a temporary file must keep the target's extension).
/// Guarantees, for the same inputs, byte-identical files (no dates, no random ids):
///  - raster: antialiased (Cairo), 8-bit RGB, the DPI recorded (PNG pHYs, TIFF resolution);
///  - SVG: streamed, width/height in mm with a viewBox in mm, an Inkscape layer "dots" of
///    <circle> elements in the drawing's order, a layer "edges" of <polyline> elements;
///  - PDF: the physical page size, vector dots filled in paths of at most 2000 dots.
/// Throws RenderError on any failure (the caller removes the partial file).
void write_drawing(const Drawing& drawing, const Page& page, const std::filesystem::path& file,
                   OutputFormat format);

}  // namespace stipple::renderer
