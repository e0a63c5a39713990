#pragma once
// The points file: CSV with the header `x,y,r`, one sample a line, origin top-left, numbers in
// the shortest form that reads back to the same double.

#include <filesystem>
#include <span>
#include <vector>

#include "stipple/sampling/types.hpp"

namespace stipple::app {

/// Writes atomically (stipple/renderer/atomic_output.hpp); throws renderer::OutputError.
void write_points_file(const std::filesystem::path& path, std::span<const Sample> samples);

/// Reads and validates: header `x,y,r`, three finite numbers a line, r > 0, and, when `domain`
/// is given, every point inside the closed domain. Blank lines are skipped. Throws
/// CommandError(exit_input, "FILE:LINE: problem") on the first bad line.
std::vector<Sample> read_points_file(const std::filesystem::path& path,
                                     const Domain* domain = nullptr);

}  // namespace stipple::app
