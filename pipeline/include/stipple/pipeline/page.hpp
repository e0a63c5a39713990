#pragma once
// The printed page of a render, and the picture's scale on it.

#include "stipple/pipeline/render_settings.hpp"
#include "stipple/renderer/drawing.hpp"

namespace stipple::pipeline {

/// The page for a photo of image_width x image_height pixels: the style's [page] resolved to
/// mm, with its dpi, the paper color and the edges' color as the page's ink. Both sides auto:
/// the photo's aspect ratio with the picture's longer side 200 mm (fits A4), plus the margins;
/// one side auto: the photo's aspect ratio, the given side fixed; both given: the picture is
/// fitted inside the page less its margins, centered. px lengths are pixels at the dpi.
/// Throws SettingsError: Setting::dpi unless dpi is in [1, 10000]; Setting::page_margin for
/// a margin not finite and >= 0 or one that leaves no room for the picture; Setting::page_size
/// unless each side is between 1 mm and 10 m.
renderer::Page make_page(const RenderSettings& settings, int image_width, int image_height);

/// The picture's scale on `page`: it is fitted inside the page less its margins.
double mm_per_image_pixel(const renderer::Page& page, int image_width, int image_height);

}  // namespace stipple::pipeline
