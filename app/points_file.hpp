#pragma once
// The points file: CSV with the header `x,y,r`, one sample a line, origin top-left, numbers in
// the shortest form that reads back to the same double.

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "stipple/sampling/types.hpp"

namespace stipple::app {

/// Writes atomically (stipple/renderer/atomic_output.hpp); throws renderer::OutputError.
/// With `inks` (a colour render: one per sample) the header is `x,y,r,ink` and each line ends
/// with its sample's ink index; each ink's samples are then a maximal sample of their own.
void write_points_file(const std::filesystem::path& path, std::span<const Sample> samples,
                       std::span<const std::uint16_t> inks = {});

/// Reads and validates: header `x,y,r`, three finite numbers a line, r > 0, and, when `domain`
/// is given, every point inside the closed domain. Blank lines are skipped. Throws
/// CommandError(exit_input, "FILE:LINE: problem") on the first bad line. With `inks`, a colour
/// render's file (header `x,y,r,ink`, the ink an integer index) is read too, its inks stored
/// there (cleared first; left empty for a plain file); without, such a file is refused.
std::vector<Sample> read_points_file(const std::filesystem::path& path,
                                     const Domain* domain = nullptr,
                                     std::vector<std::uint16_t>* inks = nullptr);

}  // namespace stipple::app
