#include "stipple/renderer/gcode.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <set>
#include <span>
#include <string_view>
#include <system_error>

#include "stipple/renderer/atomic_output.hpp"

#include "writer_common.hpp"

namespace stipple::renderer {

namespace fs = std::filesystem;

namespace {

using detail::group_by_ink;
using detail::InkGroups;

// Micrometres: every coordinate is rounded once to an integer, so G2 circles close exactly
// and the bytes do not depend on how a value was reached.
using Um = std::int64_t;

Um to_um(double mm) {
  return Um(std::llround(mm * 1000));
}

// `v` micrometres as millimetres with up to 3 decimals, no trailing zeros, no "-0".
void append_mm(std::string& out, Um v) {
  if (v < 0) {
    out += '-';
    v = -v;
  }
  char buf[24];
  out.append(buf, std::to_chars(buf, buf + sizeof buf, v / 1000).ptr);
  Um frac = v % 1000;
  if (frac) {
    out += '.';
    for (Um d = 100; frac; d /= 10) {
      out += char('0' + frac / d);
      frac %= d;
    }
  }
}

// Display text for a comment: printable ASCII only (GRBL 1.1 takes bytes >= 0x80 for
// realtime commands even inside comments), and no parentheses, which would end a (comment).
std::string comment_text(std::string_view s) {
  std::string out;
  for (const unsigned char c : s)
    out += (c >= 0x20 && c < 0x7F && c != '(' && c != ')') ? char(c) : '?';
  return out;
}

std::string hex(const Color& c) {
  const auto byte = [](double v) { return unsigned(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
  return buf;
}

void check_options(const GcodeOptions& o) {
  const auto within = [](double v, double lo, double hi) {
    return std::isfinite(v) && v >= lo && v <= hi;
  };
  if (!within(o.pen_width_mm, 0, 100) || o.pen_width_mm == 0)
    throw RenderError("the pen width must be in (0, 100] mm");
  if (!within(o.draw_feed_mm_min, 0, 1e6) || o.draw_feed_mm_min == 0)
    throw RenderError("the G-code draw feed must be in (0, 1e6] mm/min");
  if (!within(o.travel_feed_mm_min, 0, 1e6))
    throw RenderError("the G-code travel feed must be in [0, 1e6] mm/min (0: G0)");
  if (!within(o.pen_down_dwell_s, 0, 60) || !within(o.pen_up_dwell_s, 0, 60))
    throw RenderError("the G-code pen dwells must be in [0, 60] s");
  for (const std::string* command : {&o.pen_up, &o.pen_down}) {
    const bool printable = std::all_of(command->begin(), command->end(), [](unsigned char c) {
      return (c >= 0x20 && c < 0x7F) || c == '\n';
    });
    if (command->find_first_not_of(" \n") == std::string::npos || !printable)
      throw RenderError(
          "the G-code pen up and pen down commands must be printable ASCII, not empty");
  }
}

// What one section of a program draws: the dots of one ink, or the edge strokes.
struct Section {
  std::string title;  // "ink 0 \"cyan\"", "edges"
  std::string pen;    // the pen's name in the pause message
  Color color;
  std::span<const std::size_t> dots;
  bool edges = false;
};

bool has_edges(const Drawing& drawing) {
  return std::any_of(drawing.strokes.begin(), drawing.strokes.end(),
                     [](const Stroke& s) { return s.size() >= 2; });
}

std::vector<Section> sections_of(const Drawing& drawing, const Page& page, const InkGroups& g) {
  std::vector<Section> sections;
  for (std::size_t k = 0; k < g.inks.size(); ++k) {
    const std::string name = comment_text(g.inks[k].name);
    sections.push_back({"ink " + std::to_string(k) + " \"" + name + "\"", name, g.inks[k].color,
                        g.dots_of(k), false});
  }
  if (has_edges(drawing)) sections.push_back({"edges", "edges", page.ink, {}, true});
  return sections;
}

// Writes one program to a string.
class Program {
 public:
  Program(const Drawing& drawing, const Page& page, const GcodeOptions& o)
      : drawing_(drawing),
        page_(page),
        o_(o),
        pl_(place(drawing, page)),
        page_height_mm_(page.height_mm),
        pen_(to_um(o.pen_width_mm)) {}

  std::string run(std::span<const Section> sections, bool pauses) {
    header(sections, pauses);
    out_ += "G21\nG90\nG17\n";
    command(o_.pen_up);
    dwell(o_.pen_up_dwell_s);
    const Section* previous = nullptr;
    for (const Section& s : sections) {
      if (!s.edges && s.dots.empty() && pauses) continue;  // an ink with nothing to draw
      if (previous && !(previous->color == s.color)) {
        travel(0, 0);
        out_ += "; pen change: next " + s.title + " " + hex(s.color) + "\n";
        out_ += "M0 (change pen: " + s.pen + " " + hex(s.color) + ")\n";
      }
      previous = &s;
      out_ += "; section: " + s.title + " " + hex(s.color) + "\n";
      if (s.edges) {
        edges();
      } else {
        for (const std::size_t i : s.dots) dot(drawing_.dots[i]);
      }
    }
    travel(0, 0);
    out_ += "M2\n";
    return std::move(out_);
  }

 private:
  void header(std::span<const Section> sections, bool pauses) {
    out_ += "; stipple G-code for a GRBL pen plotter\n";
    out_ += "; units mm (G21), absolute (G90), origin ";
    out_ += o_.origin == GcodeOrigin::lower_left ? "lower-left, X right, Y up\n"
                                                 : "upper-left, X right, Y down\n";
    out_ += "; page ";
    append_mm(out_, to_um(page_.width_mm));
    out_ += " x ";
    append_mm(out_, to_um(page_.height_mm));
    out_ += " mm, pen width ";
    append_mm(out_, pen_);
    out_ += " mm, draw feed ";
    append_mm(out_, to_um(o_.draw_feed_mm_min));
    out_ += " mm/min, travel ";
    if (o_.travel_feed_mm_min > 0) {
      append_mm(out_, to_um(o_.travel_feed_mm_min));
      out_ += " mm/min\n";
    } else {
      out_ += "G0\n";
    }
    for (const Section& s : sections) {
      out_ += ";   " + s.title + " " + hex(s.color) + ": ";
      if (s.edges) {
        out_ += std::to_string(std::count_if(drawing_.strokes.begin(), drawing_.strokes.end(),
                                             [](const Stroke& st) { return st.size() >= 2; })) +
                " strokes\n";
      } else {
        out_ += std::to_string(s.dots.size()) + " dots\n";
      }
    }
    // Said only when there is one: the same test as run()'s.
    const Section* previous = nullptr;
    bool changes = false;
    for (const Section& s : sections) {
      if (!s.edges && s.dots.empty() && pauses) continue;
      changes = changes || (previous && !(previous->color == s.color));
      previous = &s;
    }
    if (pauses && changes) out_ += "; M0 pauses for a pen change between colors\n";
    if (!drawing_.metadata.empty()) {
      out_ += "; metadata (TOML):\n";
      const std::string toml = detail::metadata_toml(drawing_, /*ascii=*/true);
      std::size_t at = 0;
      while (at < toml.size()) {
        const std::size_t end = toml.find('\n', at);
        out_ += "; ";
        out_.append(toml, at, end - at);
        out_ += '\n';
        at = end + 1;  // metadata_toml ends every entry with a newline
      }
    }
  }

  void command(const std::string& lines) {
    out_ += lines;
    if (lines.back() != '\n') out_ += '\n';
  }
  void dwell(double seconds) {
    if (seconds <= 0) return;
    out_ += "G4 P";
    append_mm(out_, to_um(seconds));  // seconds with 3 decimals
    out_ += '\n';
  }
  void feed(double mm_min) {
    if (mm_min == feed_) return;
    feed_ = mm_min;
    out_ += " F";
    append_mm(out_, to_um(mm_min));
  }
  void xy(Um x, Um y) {
    out_ += " X";
    append_mm(out_, x);
    out_ += " Y";
    append_mm(out_, y);
    x_ = x;
    y_ = y;
  }
  void travel(Um x, Um y) {
    if (x == x_ && y == y_) return;
    if (o_.travel_feed_mm_min > 0) {
      out_ += "G1";
      xy(x, y);
      feed(o_.travel_feed_mm_min);
    } else {
      out_ += "G0";
      xy(x, y);
    }
    out_ += '\n';
  }
  void draw(Um x, Um y) {
    if (x == x_ && y == y_) return;
    out_ += "G1";
    xy(x, y);
    feed(o_.draw_feed_mm_min);
    out_ += '\n';
  }
  // A full clockwise circle through the current point around (cx, cy).
  void circle(Um cx, Um cy) {
    const Um i = cx - x_, j = cy - y_;
    out_ += "G2";
    xy(x_, y_);
    out_ += " I";
    append_mm(out_, i);
    out_ += " J";
    append_mm(out_, j);
    feed(o_.draw_feed_mm_min);
    out_ += '\n';
  }
  void pen_down() {
    command(o_.pen_down);
    dwell(o_.pen_down_dwell_s);
  }
  void pen_up() {
    command(o_.pen_up);
    dwell(o_.pen_up_dwell_s);
  }

  // Page millimetres of drawing point (x, y), as machine micrometres.
  Um machine_x(double x) const { return to_um(pl_.offset_x_mm + pl_.scale_mm * x); }
  Um machine_y(double y) const {
    const double page_y = pl_.offset_y_mm + pl_.scale_mm * y;
    return to_um(o_.origin == GcodeOrigin::lower_left ? page_height_mm_ - page_y : page_y);
  }

  void dot(const Dot& d) {
    const Um cx = machine_x(d.x), cy = machine_y(d.y);
    travel(cx, cy);
    pen_down();
    const double reach = pl_.scale_mm * d.radius - 0.5 * o_.pen_width_mm;  // outermost ring
    if (reach > 0) {
      const int rings = int(std::min(1e6, std::ceil(reach / o_.pen_width_mm - 1e-9)));
      for (int i = 1; i <= rings; ++i) {
        const Um r = to_um(reach * i / rings);
        if (r <= 0) continue;
        if (drawing_.shape == DotShape::square) {
          draw(cx + r, cy);
          draw(cx + r, cy + r);
          draw(cx - r, cy + r);
          draw(cx - r, cy - r);
          draw(cx + r, cy - r);
          draw(cx + r, cy);
        } else {
          draw(cx + r, cy);
          circle(cx, cy);
        }
      }
    }
    pen_up();
  }

  void edges() {
    for (const Stroke& s : drawing_.strokes) {
      if (s.size() < 2) continue;
      travel(machine_x(s[0].x), machine_y(s[0].y));
      pen_down();
      for (std::size_t i = 1; i < s.size(); ++i) draw(machine_x(s[i].x), machine_y(s[i].y));
      pen_up();
    }
  }

  const Drawing& drawing_;
  const Page& page_;
  const GcodeOptions& o_;
  const Placement pl_;
  const double page_height_mm_;
  const Um pen_;
  std::string out_;
  Um x_ = 0, y_ = 0;  // GRBL starts at its origin, or wherever: the first move is absolute
  double feed_ = -1;
};

std::vector<std::string> file_names(const InkGroups& g) {
  std::vector<std::string> names;
  std::set<std::string> taken{"edges"};
  for (std::size_t k = 0; k < g.inks.size(); ++k) {
    std::string name;
    for (const unsigned char c : g.inks[k].name)
      name += (std::isalnum(c) && c < 0x80) || c == '-' || c == '_' ? char(c) : '_';
    if (name.find_first_not_of('_') == std::string::npos) name = "ink";
    if (!taken.insert(name).second) {
      name += '-';  // appended piece by piece: GCC 12 warns, wrongly, about "-" + a temporary
      name += std::to_string(k);
      taken.insert(name);
    }
    names.push_back(name);
  }
  return names;
}

void write_text(const fs::path& file, const std::string& text) {
  std::unique_ptr<std::FILE, decltype(&std::fclose)> f(std::fopen(file.c_str(), "wb"), std::fclose);
  if (!f) throw RenderError("cannot open for writing");
  if (std::fwrite(text.data(), 1, text.size(), f.get()) != text.size() || std::fflush(f.get()) != 0)
    throw RenderError("write failed (disk full?)");
  if (std::fclose(f.release()) != 0) throw RenderError("write failed");
}

}  // namespace

std::vector<fs::path> gcode_files(const Drawing& drawing, const Page& page, const fs::path& target,
                                  const GcodeOptions& options) {
  if (!options.per_ink_files) return {target};
  validate(drawing, page);
  const InkGroups g = group_by_ink(drawing, page);
  std::vector<fs::path> files;
  const std::string stem = target.stem().string(), ext = target.extension().string();
  for (const std::string& name : file_names(g))
    files.push_back(target.parent_path() / (stem + "-" + name + ext));
  if (has_edges(drawing)) files.push_back(target.parent_path() / (stem + "-edges" + ext));
  return files;
}

void write_gcode(const Drawing& drawing, const Page& page, const fs::path& target,
                 const GcodeOptions& options) {
  validate(drawing, page);
  check_options(options);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw OutputError(target, "folder " + folder.string() + " does not exist");

  const InkGroups g = group_by_ink(drawing, page);
  const std::vector<Section> sections = sections_of(drawing, page, g);
  const std::vector<fs::path> files = gcode_files(drawing, page, target, options);
  for (const fs::path& f : files)
    if (fs::is_directory(f, ec)) throw OutputError(f, "is a folder");

  // Temporary names as write_atomically's: hidden, beside the target, same extension.
  static std::atomic<unsigned> counter{0};
  std::vector<fs::path> temporaries;
  const auto remove_all = [&](std::span<const fs::path> paths) {
    for (const fs::path& p : paths) fs::remove(p, ec);
  };
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::string name = ".";
    name += files[i].stem().string();
    name += ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    name += files[i].extension().string();
    temporaries.push_back(folder / name);
    try {
      const std::span<const Section> part =
          options.per_ink_files ? std::span(sections).subspan(i, 1) : std::span(sections);
      write_text(temporaries.back(),
                 Program(drawing, page, options).run(part, !options.per_ink_files));
    } catch (const std::exception& e) {
      remove_all(temporaries);
      throw OutputError(files[i], e.what());
    }
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    fs::rename(temporaries[i], files[i], ec);
    if (ec) {
      const std::string problem = "cannot write: " + ec.message();
      remove_all(std::span(files).first(i));
      remove_all(std::span(temporaries).subspan(i));
      throw OutputError(files[i], problem);
    }
  }
}

}  // namespace stipple::renderer
