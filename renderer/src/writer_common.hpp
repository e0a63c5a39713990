#pragma once
// Pieces shared by the writers (writers.cpp, gcode.cpp): the dots grouped by ink and the
// metadata as one TOML document. Internal to the renderer.

#include <cstddef>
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

}  // namespace stipple::renderer::detail
