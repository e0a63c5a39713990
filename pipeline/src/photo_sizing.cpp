#include "stipple/pipeline/photo_sizing.hpp"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "stipple/pipeline/derived.hpp"
#include "stipple/pipeline/page.hpp"
#include "stipple/sizing/srgb_encoder.hpp"
#include "stipple/sizing/stippling_sizing.hpp"

namespace stipple::pipeline {

namespace {

// N r^2 / area of a maximal sample, sifted and not (ALGORITHM.md, reference figures).
constexpr double kSiftedDensity = 0.51;
constexpr double kMpsDensity = 0.70;

}  // namespace

sizing::GrayImage load_photo(const std::filesystem::path& photo, const RenderSettings& s) {
  return sizing::load_gray_image(photo, tone_options(s.style));
}

sizing::GrayImage encoded_gray(const sizing::GrayImage& gray) {
  sizing::GrayImage encoded = gray;
  // A pow per distinct value (SrgbEncoder), side by side (each value on its own, so the same
  // for any thread count).
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, encoded.values.size(), 1 << 16),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      sizing::SrgbEncoder encode;
                      for (std::size_t i = range.begin(); i != range.end(); ++i)
                        encoded.values[i] = float(encode(encoded.values[i]));
                    });
  return encoded;
}

double rmin_pixels(const RenderSettings& s, int image_width, int image_height,
                   const renderer::Page& page) {
  if (s.rmin > 0) return s.rmin;
  const double spacing = s.style.density.spacing;
  if (spacing_in_mm(s.style)) return spacing / mm_per_image_pixel(page, image_width, image_height);
  const int long_side = std::max(image_width, image_height);
  return spacing * std::max(1.0, double(long_side) / s.resolution);
}

sizing::RgbImage load_photo_rgb(const std::filesystem::path& photo, const RenderSettings& s) {
  return sizing::load_rgb_image(photo, tone_options(s.style).paper);
}

GridSizing encoded_sizing_field(const sizing::GrayImage& encoded, const RenderSettings& s,
                                double rmin) {
  const styles::Style& style = s.style;
  return sizing::stippling_sizing_field(encoded, rmin, style.tone.contrast, style.tone.max_slope,
                                        style.density.detail, style.density.finest);
}

GridSizing photo_sizing_field(const sizing::GrayImage& gray, const RenderSettings& s, double rmin) {
  const double contrast = s.style.tone.contrast, max_slope = s.style.tone.max_slope;
  const double detail = s.style.density.detail, finest = s.style.density.finest;
  // Ink per cell: the field only spaces the samples, by the gray the eye sees (encoded), and
  // the dots take the tone from the photo itself.
  if (ink_per_cell(s.style)) return encoded_sizing_field(encoded_gray(gray), s, rmin);
  const double density = s.style.sampling.sift ? kSiftedDensity : kMpsDensity;
  // The coverage target is 1 - the sRGB-encoded gray (the photo's pixel values, as
  // halftoning conventionally maps them; dot gain in print darkens like the encoding does).
  sizing::GrayImage toned;
  // Matching needs dots of one size for one spacing; relative dots grow with the spacing, so
  // their coverage is the same in every tone and only size_by_tone can carry it.
  if (s.match_tone && contrast > 0 && !dot_radius_relative(s.style))
    toned = sizing::coverage_matched(encoded_gray(gray), contrast, density, dot_scale(s.style));
  const sizing::GrayImage& field_gray = toned.empty() ? gray : toned;
  return sizing::stippling_sizing_field(field_gray, rmin, contrast, max_slope, detail, finest);
}

GridSizing photo_sizing_field(const std::filesystem::path& photo, const RenderSettings& s) {
  validate(s);
  const sizing::GrayImage gray = load_photo(photo, s);
  const renderer::Page page = make_page(s, gray.width, gray.height);
  return photo_sizing_field(gray, s, rmin_pixels(s, gray.width, gray.height, page));
}

}  // namespace stipple::pipeline
