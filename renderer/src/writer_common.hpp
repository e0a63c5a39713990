#pragma once
// Pieces shared by the writers (writers.cpp, gcode.cpp): the dots grouped by ink and the
// metadata as one TOML document. Internal to the renderer.

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "stipple/renderer/drawing.hpp"

namespace stipple::renderer::detail {

// The dots grouped by ink: inks[k] draws dots[order[begin[k]] .. order[begin[k + 1] - 1]],
// each group in the drawing's order. Every writer draws ink 0 first, so later inks cover
// earlier ones in the same way in every format.
struct InkGroups {
  std::vector<Ink> inks;
  std::vector<std::size_t> order;
  std::vector<std::size_t> begin;  // inks.size() + 1 entries

  std::span<const std::size_t> dots_of(std::size_t ink) const {
    return std::span(order).subspan(begin[ink], begin[ink + 1] - begin[ink]);
  }
};

// Drawing::inks, or one ink "dots" of Page::ink when it is empty. validate() must have passed.
InkGroups group_by_ink(const Drawing& drawing, const Page& page);

// The metadata as one TOML document (`"key" = value`, a line each or a multi-line literal
// string), for formats with a single free-text field. With `ascii`, every byte of the result
// is printable ASCII or a newline: values holding other characters are basic strings with
// \uXXXX / \UXXXXXXXX escapes (an invalid UTF-8 byte becomes U+FFFD).
std::string metadata_toml(const Drawing& drawing, bool ascii = false);

// The raster writer draws a page whose pixels (in Cairo's format: 1 byte a pixel for one
// color, else 4) take at most whole_raster_bytes at once, as it always did; a larger one in
// bands of raster_band_rows rows (an A0 page at 600 dpi in RGB: bands of 20 MB, not 2.2 GB).
// The dots of a band are exactly those of the page drawn whole. Cairo's edge strokes can
// differ by one level in a few pixels (at most 1 in 20,000 in banded_raster_test): its scan
// converter takes shortcuts over whole pixel rows where it can, and where it can depends on
// the row at which its clip starts.
inline constexpr std::size_t whole_raster_bytes = std::size_t(128) << 20;
inline constexpr int raster_band_rows = 256;

// The raster writer (write_drawing's), drawing `band_rows` rows at a time (rounded up to a
// multiple of 64; a band as tall as the page draws it whole), or with band_rows = 0 as
// above.
void write_raster(const Drawing& drawing, const Page& page, const std::filesystem::path& file,
                  int band_rows);

}  // namespace stipple::renderer::detail
