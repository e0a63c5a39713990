#pragma once
// The analysis figures as one PNG, like the Sifted Disks paper's Figures 7 and 8: the points,
// their periodogram, radial power and anisotropy, and the histograms of Delaunay angles, edge
// lengths over r, Voronoi aspect ratios and edge directions.

#include <filesystem>
#include <span>

#include "stipple/sampling/analysis.hpp"
#include "stipple/sampling/types.hpp"

namespace stipple::renderer {

/// Writes a PNG of 4 x 2 panels (about 1600 x 820 pixels) to `file`. Panels whose data is
/// missing (no spectrum computed, empty histograms) say so instead of drawing. The same input
/// gives the same bytes. Throws std::runtime_error when Cairo cannot draw or write.
void write_analysis_plot(std::span<const Sample> samples, const PointSetAnalysis& analysis,
                         const std::filesystem::path& file);

}  // namespace stipple::renderer
