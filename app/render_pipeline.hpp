#pragma once
// The render pipeline: photo -> gray values -> sizing field -> MPS -> sifting -> edges ->
// one Drawing on one Page, from which every output is written.

#include <cstddef>
#include <filesystem>
#include <vector>

#include "progress.hpp"
#include "render_settings.hpp"
#include "stipple/renderer/drawing.hpp"
#include "stipple/sampling/types.hpp"

namespace stipple::app {

struct StageTimes {
  double load = 0, field = 0, sample = 0, sift = 0, edges = 0, write = 0;
};

struct RenderResult {
  int image_width = 0, image_height = 0;  // the oriented photo, pixels
  double rmin = 0;                        // input pixels
  std::vector<Sample> samples;            // final dots' centers and disk radii, input pixels
  std::size_t sampled = 0;                // points of the MPS before sifting
  renderer::Drawing drawing;              // in plotting order when optimize_travel
  renderer::Page page;
  renderer::SvgOptions svg;  // pen width resolved to mm
  StageTimes times;
};

/// Runs everything up to (not including) writing. Throws CommandError: exit_input for an
/// unreadable photo, exit_usage for settings out of range.
RenderResult render_photo(const std::filesystem::path& input, const RenderSettings& settings,
                          ProgressBar& progress);

/// The page for a photo of the given size (default size, units resolved). Throws
/// CommandError(exit_usage) for a page or dpi out of range.
renderer::Page make_page(const RenderSettings& settings, int image_width, int image_height);

/// The picture's scale on `page`: it is fitted inside the page less its margins.
double mm_per_image_pixel(const renderer::Page& page, int image_width, int image_height);

}  // namespace stipple::app
