#pragma once
// The render pipeline: photo -> gray values -> sizing field -> MPS -> sifting -> edges ->
// one Drawing on one Page, from which every output is written (renderer/outputs.hpp).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string_view>
#include <vector>

#include "stipple/pipeline/ink_overlap.hpp"
#include "stipple/pipeline/render_settings.hpp"
#include "stipple/renderer/drawing.hpp"
#include "stipple/renderer/gcode.hpp"
#include "stipple/renderer/outputs.hpp"
#include "stipple/sampling/types.hpp"
#include "stipple/sizing/gray_image.hpp"

namespace stipple::pipeline {

/// Progress of a render: each stage ("loading", "sizing", "sampling", "sifting", "edges", in
/// this order, those that run) is announced with fraction 0, then reported with fractions in
/// [0, 1] under the same name; the last call has fraction 1. Called from the rendering
/// thread only.
using StageProgress = std::function<void(std::string_view stage, double fraction)>;

/// Seconds per stage; write is left to the caller that writes the outputs.
struct StageTimes {
  double load = 0, field = 0, sample = 0, sift = 0, edges = 0, write = 0;
};

struct RenderResult {
  int image_width = 0, image_height = 0;  // the oriented photo, pixels
  double rmin = 0;                        // input pixels
  std::vector<Sample> samples;            // final dots' centers and disk radii, input pixels
  std::size_t sampled = 0;                // points of the MPS before sifting (all inks)
  /// A colour style: the ink of each of `samples` (each ink's samples together, in ink
  /// order: each ink's own maximal, sifted sample); empty for one ink.
  std::vector<std::uint16_t> sample_inks;
  InkOverlap overlap;  // a colour style's dots: how many overlap another ink's
  renderer::Drawing drawing;              // in plotting order when svg.optimize_travel
  renderer::Page page;
  renderer::SvgOptions svg;  // pen width resolved to mm
  renderer::GcodeOptions gcode;  // the style's [gcode], the pen svg.pen_width_mm
  renderer::OutputOptions outputs() const { return {svg, gcode}; }
  StageTimes times;
};

/// Runs everything up to (not including) writing. The same photo and settings give the same
/// result for any thread count; another seed gives another sample. Every dot lies in
/// [0, image_width] x [0, image_height]. Throws SettingsError for settings out of range
/// (validate, make_page), TooManyDots above settings.max_points, sizing::ImageError for a
/// photo that cannot be read, InvalidArgument for other bad options (tone, edges).
RenderResult render_photo(const std::filesystem::path& photo, const RenderSettings& settings,
                          const StageProgress& progress = {});

/// The same from gray values already loaded by load_photo; its "loading"
/// stage only makes the page.
RenderResult render_photo(const sizing::GrayImage& gray, const RenderSettings& settings,
                          const StageProgress& progress = {});

}  // namespace stipple::pipeline
