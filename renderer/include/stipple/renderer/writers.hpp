#pragma once
// The writers. The format is chosen by the output file's extension.

#include <cstdint>
#include <filesystem>
#include <string>

#include "stipple/renderer/drawing.hpp"
#include "stipple/renderer/gcode.hpp"

namespace stipple::renderer {

enum class OutputFormat { raster, svg, pdf, gcode };

/// .svg, .pdf, .gcode, or a raster format OpenImageIO writes in 8 bits (.png, .tif/.tiff,
/// .jpg/.jpeg, .bmp, .webp, .tga). Case-insensitive. Throws RenderError "PATH: unknown output
/// format ..." otherwise.
OutputFormat output_format(const std::filesystem::path& path);

/// Raster outputs other than PNG hold the whole raster in memory, and are refused
/// (RenderError) above this many pixels. PNG rows are drawn and compressed a band at a time,
/// in memory that does not grow with the page's height.
inline constexpr std::uint64_t max_raster_pixels = 400'000'000;
/// Every raster output is refused above this many pixels a side (Cairo's limit).
inline constexpr int max_raster_side = 32767;
/// The most pixels `file`'s raster format is written with: max_raster_side squared for PNG,
/// max_raster_pixels for the others.
std::uint64_t max_raster_pixels_for(const std::filesystem::path& file);

/// The raster size of `page` at its dpi, in pixels (each side at least 1).
struct RasterSize {
  int width = 0, height = 0;
};
RasterSize raster_size(const Page& page);

/// Writes `drawing` on `page` to `file` in `format`; for raster formats the file's extension
/// picks the OpenImageIO writer (so a temporary file must keep the target's extension).
/// Guarantees, for the same inputs, byte-identical files (no dates, no random ids). In every
/// format the dots are drawn grouped by ink, ink 0 first, each group in the drawing's order,
/// then the edge strokes in Page::ink; squares are axis-aligned of side 2 radius.
///  - raster: 8 bits, each dot antialiased by the exact area it covers of each pixel and
///    composited over what is below (so two inks at one place show the later one), the edges
///    antialiased by Cairo; the DPI recorded (PNG pHYs, TIFF resolution);
///    1 channel when every color on the page and the paper are gray, else RGB, plus alpha
///    (0 where nothing is drawn) on a transparent paper (RGBA-less formats: RenderError);
///    each metadata pair a text attribute (PNG tEXt chunk named by the key, sRGB chunk), and
///    for formats other than PNG also the whole metadata as TOML in the ImageDescription;
///    PNG is drawn and compressed in bands of rows (its memory is a band's, whatever the
///    page's height), with the bytes of the page drawn whole;
///  - SVG: streamed, width/height in mm with a viewBox in mm, numbers in mm with 3 decimals
///    (4 for sizes), a <metadata> element of <stipple:entry key="..."> (XML-escaped values);
///    a locked "paper" layer unless the paper is white or transparent or the mode is strokes;
///    the dots in an Inkscape layer "dots" (one <g> per ink when there are several), or with
///    `svg.layer_per_ink` one layer per ink labeled by its name; circles mode: <circle> or
///    <rect> fills; strokes mode: one <path> per dot, a horizontal segment centered on it of
///    length max(0, 2 radius - pen width), round caps, no fills; a layer "edges" of <polyline>;
///  - PDF: the physical page size, vector dots filled in paths of at most 2000 dots, no
///    background on a transparent paper, the metadata as TOML in the Subject entry;
///  - G-code: write_gcode (gcode.hpp) with `gcode`, which writes its files (several with
///    GcodeOptions::per_ink_files, named from `file`) atomically itself.
/// Throws RenderError on any failure, including validate()'s and a pen width outside
/// (0, 100] mm for SVG (the caller removes the partial file).
void write_drawing(const Drawing& drawing, const Page& page, const std::filesystem::path& file,
                   OutputFormat format, const SvgOptions& svg = {}, const GcodeOptions& gcode = {});

}  // namespace stipple::renderer
