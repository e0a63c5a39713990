#pragma once
// --style and --set: a style preset by name or file, with assignments on top. Style mistakes
// become exit codes here; the pipeline reads the Style itself (stipple/pipeline/
// style_settings.hpp, derived.hpp).

#include <string>
#include <vector>

#include "stipple/styles/style.hpp"

namespace stipple::app {

/// Loads `reference` (a bundled name or a preset file; empty = the default style), then
/// applies the `key=value` assignments `sets` in order (later ones win). Throws CommandError: exit
/// 2 for an unknown name or a bad assignment, exit 3 for a mistake inside a preset file (the
/// `stipple styles` rule).
styles::Style resolve_style(const std::string& reference, const std::vector<std::string>& sets);

}  // namespace stipple::app
