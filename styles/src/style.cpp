#include "stipple/styles/style.hpp"

#include <array>
#include <cstdio>

namespace stipple::styles {
namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

struct NamedColor {
  std::string_view name;
  Color color;
};

// A few names people type without looking them up; anything else takes a hex code.
constexpr std::array<NamedColor, 17> named_colors{{
    {"black", {0, 0, 0, 255}},
    {"white", {255, 255, 255, 255}},
    {"gray", {128, 128, 128, 255}},
    {"grey", {128, 128, 128, 255}},
    {"red", {255, 0, 0, 255}},
    {"green", {0, 128, 0, 255}},
    {"blue", {0, 0, 255, 255}},
    {"cyan", {0, 255, 255, 255}},
    {"magenta", {255, 0, 255, 255}},
    {"yellow", {255, 255, 0, 255}},
    {"orange", {255, 165, 0, 255}},
    {"purple", {128, 0, 128, 255}},
    {"brown", {165, 42, 42, 255}},
    {"pink", {255, 192, 203, 255}},
    {"navy", {0, 0, 128, 255}},
    {"transparent", {0, 0, 0, 0}},
    {"none", {0, 0, 0, 0}},
}};

}  // namespace

std::optional<Color> parse_color(std::string_view text) {
  for (const auto& named : named_colors) {
    if (text == named.name) return named.color;
  }
  if (text.empty() || text[0] != '#') return std::nullopt;
  const std::string_view digits = text.substr(1);
  for (char c : digits) {
    if (hex_digit(c) < 0) return std::nullopt;
  }
  auto byte_at = [&](std::size_t i) {
    return static_cast<std::uint8_t>(hex_digit(digits[i]) * 16 + hex_digit(digits[i + 1]));
  };
  switch (digits.size()) {
    case 3: {
      auto nibble = [&](std::size_t i) {
        return static_cast<std::uint8_t>(hex_digit(digits[i]) * 17);
      };
      return Color{nibble(0), nibble(1), nibble(2), 255};
    }
    case 6:
      return Color{byte_at(0), byte_at(2), byte_at(4), 255};
    case 8:
      return Color{byte_at(0), byte_at(2), byte_at(4), byte_at(6)};
    default:
      return std::nullopt;
  }
}

std::string format_color(const Color& color) {
  char buffer[10];
  if (color.a == 255) {
    std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", color.r, color.g, color.b);
  } else {
    std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x%02x", color.r, color.g, color.b, color.a);
  }
  return buffer;
}

std::string_view to_string(Unit unit) {
  switch (unit) {
    case Unit::px:
      return "px";
    case Unit::mm:
      return "mm";
    case Unit::in:
      return "in";
  }
  return "?";
}

std::string_view to_string(RadiusMode mode) {
  return mode == RadiusMode::absolute ? "absolute" : "relative";
}

std::string_view to_string(DotInk ink) {
  return ink == DotInk::cell ? "cell" : "radius";
}

std::string_view to_string(DotShape shape) {
  return shape == DotShape::circle ? "circle" : "square";
}

std::string_view to_string(SvgMode mode) {
  return mode == SvgMode::circles ? "circles" : "strokes";
}

std::string_view to_string(GcodeOrigin origin) {
  return origin == GcodeOrigin::lower_left ? "lower_left" : "upper_left";
}

std::string_view to_string(Mixing mixing) {
  return mixing == Mixing::juxtapose ? "juxtapose" : "overprint";
}

std::string_view to_string(Separation separation) {
  switch (separation) {
    case Separation::none:
      return "none";
    case Separation::cmyk:
      return "cmyk";
    case Separation::palette:
      return "palette";
  }
  return "?";
}

}  // namespace stipple::styles
