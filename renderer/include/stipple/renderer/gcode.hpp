#pragma once
// G-code for GRBL-style pen plotters: millimetres, absolute moves, a servo (or solenoid) lifting
// the pen through configurable commands.

#include <filesystem>
#include <string>
#include <vector>

#include "stipple/renderer/drawing.hpp"

namespace stipple::renderer {

/// Where the machine's (0, 0) is on the page.
enum class GcodeOrigin {
  lower_left,  // X right, Y up: the usual plotter convention
  upper_left,  // X right, Y down: the page as the SVG and the drawing see it
};

/// How a .gcode output is written. Defaults suit a GRBL 1.1 servo plotter (servo on the
/// spindle PWM, S0 pen up, S90 pen down).
struct GcodeOptions {
  /// Commands that lift and lower the pen, written as they are: printable ASCII, several
  /// lines separated by '\n' allowed, not empty.
  std::string pen_up = "M3 S0";
  std::string pen_down = "M3 S90";
  /// Pen-up moves: 0 writes them as G0 (the machine's rapid rate); > 0 as G1 at this feed.
  double travel_feed_mm_min = 0;
  /// Pen-down moves (G1, G2), > 0.
  double draw_feed_mm_min = 1000;
  /// G4 P dwells (seconds, GRBL's unit) after lowering and after lifting the pen, so that
  /// the servo settles before the next move; 0 writes no G4.
  double pen_down_dwell_s = 0.1;
  double pen_up_dwell_s = 0.1;
  GcodeOrigin origin = GcodeOrigin::lower_left;
  /// The pen's line width: dots of a larger radius than half of it are filled with
  /// concentric rings about a pen width apart, smaller ones are one touch of the pen.
  double pen_width_mm = 0.5;
  /// One file per ink (and one "edges" file for the edge strokes) instead of one file with
  /// an M0 pause, naming the next pen, between consecutive inks of different colors.
  bool per_ink_files = false;
};

/// The files a .gcode `target` becomes: `target` itself, or with per_ink_files
/// "STEM-NAME.EXT" beside it for every ink (NAME: the ink's name with every character but
/// ASCII letters, digits, '-' and '_' replaced by '_'; "ink" if that leaves nothing; "-K" with
/// the ink's index appended when two inks, or an ink and "edges", would share a name), then
/// "STEM-edges.EXT" when the drawing has edge strokes. The same order as the inks.
std::vector<std::filesystem::path> gcode_files(const Drawing& drawing, const Page& page,
                                               const std::filesystem::path& target,
                                               const GcodeOptions& options);

/// Writes the G-code of `drawing` on `page` to gcode_files(...), every file whole or none at
/// all: each is written to a temporary file beside it, and only when all were written are
/// they renamed into place (a failing rename removes the ones already renamed). Each file is
/// a complete program: a header of comments (the inks, the page, the options and the
/// drawing's metadata as TOML, printable ASCII only: GRBL takes bytes >= 0x80 for realtime
/// commands even within comments), G21 G90 G17, then per ink its dots in the drawing's order
/// (Drawing::inks order, ink 0 first, as every writer), then the edge strokes as G1
/// polylines in their own section, then pen up, G0 X0 Y0 and M2.
/// A dot: G0 to its center pen up, pen down (and dwell), then, when its radius r exceeds
/// half the pen width w, G1 out to and a full G2 circle at each of n = ceil((r - w/2) / w)
/// radii (r - w/2) i / n, i = 1..n (rings at most a pen width apart, the outermost inking up
/// to r), then pen up (and dwell). Squares: the same with square rings of G1 moves. Numbers
/// are integers of micrometres printed with up to 3 decimals (no trailing zeros, no "-0"), so
/// the same inputs give the same bytes, and a G2 ends exactly where it starts.
/// Throws RenderError for validate()'s failures and bad options (pen width outside
/// (0, 100] mm, a feed outside its range or above 1e6 mm/min, a dwell outside [0, 60] s, a
/// pen command empty or not printable ASCII), OutputError "PATH: problem" for a file that
/// cannot be written.
void write_gcode(const Drawing& drawing, const Page& page, const std::filesystem::path& target,
                 const GcodeOptions& options);

}  // namespace stipple::renderer
