#pragma once
// A photo's sizing field, as render_photo samples it. `stipple sample --sizing` and `stipple
// sift --sizing` take theirs from here too, so a points file sampled by one command is the
// sample a render of the same photo and settings would draw.

#include <filesystem>

#include "stipple/pipeline/render_settings.hpp"
#include "stipple/renderer/drawing.hpp"
#include "stipple/sampling/sizing_field.hpp"
#include "stipple/sizing/gray_image.hpp"
#include "stipple/sizing/separation.hpp"

namespace stipple::pipeline {

/// The photo's gray values as the settings see them: sizing::load_gray_image with
/// tone_options(settings.style) (derived.hpp). Throws sizing::ImageError for a file that is not a
/// readable image, and InvalidArgument for tone options out of range.
sizing::GrayImage load_photo(const std::filesystem::path& photo, const RenderSettings& settings);

/// A colour style's photo: sizing::load_rgb_image, sRGB-encoded, transparent pixels over the
/// paper colour, oriented and limited as load_photo. Throws as load_photo.
sizing::RgbImage load_photo_rgb(const std::filesystem::path& photo, const RenderSettings& settings);

/// rmin in input pixels: settings.rmin when it is > 0, else density.spacing in its unit
/// (sampling cells of max(1, long side / resolution) pixels, or mm on `page`).
double rmin_pixels(const RenderSettings& settings, int image_width, int image_height,
                   const renderer::Page& page);

/// The gray a viewer sees: each value sRGB-encoded (deterministic for any thread count).
sizing::GrayImage encoded_gray(const sizing::GrayImage& gray);

/// The field r = rmin (1 + tone.contrast g'^2) over `gray` (domain: gray's pixels), limited to
/// tone.max_slope (sizing::limit_slope). With ink_per_cell g' is the encoded gray (the dots
/// take their ink from the photo, the field only spaces them); else g' is gray itself, or with
/// match_tone (and contrast > 0 and absolute dot radii) the gray corrected so that the dots'
/// ink coverage follows 1 - (sRGB-encoded gray) at the density of a sifted (sampling.sift) or
/// maximal sample (sizing::coverage_matched). Deterministic for any thread
/// count. Throws InvalidArgument for an empty image or rmin not finite and > 0.
GridSizing photo_sizing_field(const sizing::GrayImage& gray, const RenderSettings& settings,
                              double rmin);

/// The field of ink per cell: r = rmin (1 + tone.contrast g^2) over `encoded` (the gray a
/// viewer sees, or 1 - an ink's coverage), with density.detail and tone.max_slope.
GridSizing encoded_sizing_field(const sizing::GrayImage& encoded, const RenderSettings& settings,
                                double rmin);

/// The same from a file, through the same steps as render_photo: validate(settings),
/// load_photo, make_page, rmin_pixels, then the field. Throws SettingsError,
/// sizing::ImageError or InvalidArgument.
GridSizing photo_sizing_field(const std::filesystem::path& photo, const RenderSettings& settings);

}  // namespace stipple::pipeline
