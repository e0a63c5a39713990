#pragma once
// One drawing, several output files: the writers scheduled side by side.

#include <cstddef>
#include <filesystem>
#include <span>

#include "stipple/renderer/drawing.hpp"
#include "stipple/renderer/gcode.hpp"

namespace stipple::renderer {

/// The options of the formats that have some.
struct OutputOptions {
  SvgOptions svg;
  GcodeOptions gcode;
};

/// Writes `drawing` on `page` to every file of `outputs`, each in the format of its extension
/// (output_format) and atomically (write_atomically). The files are independent, so they are
/// written side by side on min(threads, outputs.size()) threads (at least one; the calling
/// thread is one of them), the slowest kinds first (PDF, then rasters, then SVG and G-code) so that
/// the last to finish is a short one. Each writer is deterministic: the bytes do not depend on
/// `threads`.
/// Every format is checked before anything is written (RenderError for an unknown one). A
/// failing output does not stop the others; once all have finished, the first failure in the
/// order of `outputs` is thrown (OutputError "PATH: problem"), and the files that were
/// written stay. A .gcode output with GcodeOptions::per_ink_files is several files
/// (gcode_files), written or left out together.
void write_outputs(const Drawing& drawing, const Page& page, const OutputOptions& options,
                   std::span<const std::filesystem::path> outputs, std::size_t threads);

/// The same with default G-code options.
inline void write_outputs(const Drawing& drawing, const Page& page, const SvgOptions& svg,
                          std::span<const std::filesystem::path> outputs, std::size_t threads) {
  write_outputs(drawing, page, OutputOptions{svg, {}}, outputs, threads);
}

}  // namespace stipple::renderer
