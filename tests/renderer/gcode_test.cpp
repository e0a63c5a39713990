// The G-code writer's guarantees (gcode.hpp), checked by parsing the G-code back: every dot of
// every ink at its place and nothing else, pauses or one file per ink, the origin
// conventions, the metadata header, byte-identical repeats and all-or-nothing files.

#include "stipple/renderer/gcode.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "stipple/renderer/atomic_output.hpp"
#include "stipple/renderer/outputs.hpp"
#include "stipple/renderer/writers.hpp"
#include "test_support.hpp"

namespace stipple::renderer {
namespace {

namespace fs = std::filesystem;
using test::read_file;
using test::TempDir;

struct P {
  double x = 0, y = 0;
};
double distance(P a, P b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

// What the pen drew between lowering and lifting: where it went down, then its moves.
struct Mark {
  P start;
  std::vector<P> line;          // G0/G1 ends while down, in order
  std::vector<double> circles;  // full G2 circles: their radii
  std::vector<P> circle_centers;
};

// A parse of a program: the marks between consecutive M0 pauses ("sessions", one per pen).
struct Parsed {
  std::vector<std::vector<Mark>> sessions{1};
  std::vector<std::string> pauses;  // the M0 lines
  std::vector<std::string> header;  // leading comment lines
  bool units_mm = false, absolute = false, ended = false;
  std::vector<std::string> errors;
  P min{1e9, 1e9}, max{-1e9, -1e9};  // of every position reached
};

// The value of word `letter` on `line`, if present.
bool word(const std::string& line, char letter, double& value) {
  std::istringstream in(line);
  std::string w;
  while (in >> w) {
    if (w[0] == letter) {
      value = std::stod(w.substr(1));
      return true;
    }
  }
  return false;
}

Parsed parse(const std::string& text, const GcodeOptions& o) {
  Parsed r;
  std::istringstream in(text);
  std::string raw;
  bool down = false, body = false;
  P pos;
  Mark mark;
  auto reach = [&](P p) {
    r.min = {std::min(r.min.x, p.x), std::min(r.min.y, p.y)};
    r.max = {std::max(r.max.x, p.x), std::max(r.max.y, p.y)};
  };
  while (std::getline(in, raw)) {
    if (!body && raw.starts_with(";")) {
      r.header.push_back(raw);
      continue;
    }
    body = true;
    std::string line = raw.substr(0, raw.find(';'));
    if (line.starts_with("M0")) {
      if (down) r.errors.push_back("pause with the pen down");
      r.pauses.push_back(raw);
      r.sessions.emplace_back();
      continue;
    }
    if (const auto paren = line.find('('); paren != std::string::npos) line.resize(paren);
    while (!line.empty() && line.back() == ' ') line.pop_back();
    if (line.empty()) continue;
    if (line == o.pen_down) {
      if (down) r.errors.push_back("pen down twice");
      down = true;
      mark = Mark{pos, {}, {}, {}};
      continue;
    }
    if (line == o.pen_up) {
      if (down) r.sessions.back().push_back(mark);
      down = false;
      continue;
    }
    if (line == "G21") {
      r.units_mm = true;
    } else if (line == "G90") {
      r.absolute = true;
    } else if (line == "G17" || line.starts_with("G4 ")) {
    } else if (line == "M2") {
      r.ended = true;
    } else if (line.starts_with("G0 ") || line.starts_with("G1 ") || line.starts_with("G2 ")) {
      if (!r.units_mm || !r.absolute) r.errors.push_back("a move before G21 G90");
      P to = pos;
      word(line, 'X', to.x);
      word(line, 'Y', to.y);
      if (line.starts_with("G2 ")) {
        P off;
        if (!word(line, 'I', off.x) || !word(line, 'J', off.y)) r.errors.push_back("G2 without IJ");
        if (distance(to, pos) > 0) r.errors.push_back("a partial arc: " + line);
        if (!down) r.errors.push_back("an arc with the pen up");
        const P c{pos.x + off.x, pos.y + off.y};
        mark.circles.push_back(std::hypot(off.x, off.y));
        mark.circle_centers.push_back(c);
        reach({c.x - mark.circles.back(), c.y - mark.circles.back()});
        reach({c.x + mark.circles.back(), c.y + mark.circles.back()});
      } else if (down) {
        if (line.starts_with("G0 ")) r.errors.push_back("a rapid move with the pen down");
        mark.line.push_back(to);
      } else if (line.starts_with("G1 ") && o.travel_feed_mm_min == 0) {
        r.errors.push_back("a G1 travel although travel should be G0");
      }
      pos = to;
      reach(pos);
    } else {
      r.errors.push_back("unknown line: " + raw);
    }
  }
  if (down) r.errors.push_back("the pen is down at the end");
  return r;
}

// The drawing's dots, in page millimetres of the machine (origin convention applied).
P machine(const Drawing& d, const Page& page, GcodeOrigin origin, double x, double y) {
  const Placement pl = place(d, page);
  const double px = pl.offset_x_mm + pl.scale_mm * x, py = pl.offset_y_mm + pl.scale_mm * y;
  return {px, origin == GcodeOrigin::lower_left ? page.height_mm - py : py};
}

// Checks that `marks` are exactly the dots of ink `ink`, in the drawing's order, each at its
// place within 0.001 mm, reaching out to r - w/2 (a touch when r <= w/2) and no farther,
// filled by rings at most a pen width apart.
void expect_dots(const std::vector<Mark>& marks, const Drawing& d, const Page& page,
                 const GcodeOptions& o, std::uint16_t ink) {
  const double scale = place(d, page).scale_mm, w = o.pen_width_mm;
  std::vector<const Dot*> dots;
  for (const Dot& dot : d.dots)
    if (dot.ink == ink) dots.push_back(&dot);
  ASSERT_EQ(marks.size(), dots.size()) << "ink " << ink;
  for (std::size_t i = 0; i < dots.size(); ++i) {
    const Mark& m = marks[i];
    const P at = machine(d, page, o.origin, dots[i]->x, dots[i]->y);
    EXPECT_LT(distance(m.start, at), 0.001) << "ink " << ink << " dot " << i;
    const double reach = std::max(0.0, scale * dots[i]->radius - 0.5 * w);
    double farthest = 0;
    const bool square = d.shape == DotShape::square;
    for (const P& p : m.line) {
      farthest = std::max(farthest, square ? std::max(std::abs(p.x - at.x), std::abs(p.y - at.y))
                                           : distance(p, at));
    }
    for (std::size_t c = 0; c < m.circles.size(); ++c) {
      EXPECT_LT(distance(m.circle_centers[c], m.start), 1e-9) << "a circle off the dot's center";
      farthest = std::max(farthest, m.circles[c]);
    }
    EXPECT_NEAR(farthest, reach, 0.001) << "ink " << ink << " dot " << i;
    if (square) {
      EXPECT_TRUE(m.circles.empty());
    } else {
      EXPECT_EQ(m.circles.empty(), reach < 0.0005) << "ink " << ink << " dot " << i;
      double inner = 0;  // the pen-down touch covers radius w/2 around the center
      for (const double radius : m.circles) {
        EXPECT_LE(radius - inner, w + 1e-9) << "a gap between rings";
        inner = radius;
      }
    }
  }
}

void expect_strokes(const std::vector<Mark>& marks, const Drawing& d, const Page& page,
                    const GcodeOptions& o) {
  ASSERT_EQ(marks.size(), d.strokes.size());
  for (std::size_t s = 0; s < marks.size(); ++s) {
    const Stroke& stroke = d.strokes[s];
    ASSERT_EQ(marks[s].line.size() + 1, stroke.size());
    EXPECT_TRUE(marks[s].circles.empty());
    for (std::size_t i = 0; i < stroke.size(); ++i) {
      const P at = machine(d, page, o.origin, stroke[i].x, stroke[i].y);
      EXPECT_LT(distance(i == 0 ? marks[s].start : marks[s].line[i - 1], at), 0.001);
    }
  }
}

// 300 dots of three inks, interleaved, on a 160 x 100 drawing placed on A4 with a margin
// (a scale that is not 1 and offsets in both axes); radii from below half a pen width to
// several pen widths; two edge strokes.
struct Fixture {
  Drawing drawing;
  Page page{210, 297, 12, 300, {0, 0, 0}, {1, 1, 1}, false};
  Fixture() {
    drawing.width = 160;
    drawing.height = 100;
    drawing.inks = {{"black", {0, 0, 0}}, {"blue", {0, 0, 1}}, {"red", {1, 0, 0}}};
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 300; ++i) {
      drawing.dots.push_back({5 + 150 * u(rng), 5 + 90 * u(rng), 0.05 + 2.5 * u(rng) * u(rng),
                              std::uint16_t(rng() % 3)});
    }
    drawing.strokes = {{{1, 1}, {50, 20}, {80, 2.5}}, {{150, 90}, {10, 95}}};
    drawing.metadata = {{"stipple:seed", "42"}, {"stipple:style", "[dots]\nscale = 0.7\n"}};
  }
};

TEST(Gcode, EveryDotOfEveryInkIsDrawnAtItsPlaceAndNothingElse) {
  Fixture f;
  TempDir dir;
  const GcodeOptions o;
  write_drawing(f.drawing, f.page, dir / "a.gcode", output_format("a.gcode"), {}, o);
  const Parsed p = parse(read_file(dir / "a.gcode"), o);
  EXPECT_TRUE(p.errors.empty()) << p.errors.front();
  EXPECT_TRUE(p.ended);
  // Pauses before blue, red and the edges (black after red): four pens, four sessions.
  ASSERT_EQ(p.sessions.size(), 4u);
  ASSERT_EQ(p.pauses.size(), 3u);
  EXPECT_NE(p.pauses[0].find("blue"), std::string::npos) << p.pauses[0];
  EXPECT_NE(p.pauses[1].find("red"), std::string::npos) << p.pauses[1];
  EXPECT_NE(p.pauses[2].find("edges"), std::string::npos) << p.pauses[2];
  for (std::uint16_t k = 0; k < 3; ++k) expect_dots(p.sessions[k], f.drawing, f.page, o, k);
  expect_strokes(p.sessions[3], f.drawing, f.page, o);
  // Lower-left origin: everything on the page, in positive coordinates.
  EXPECT_GE(p.min.x, 0);
  EXPECT_GE(p.min.y, 0);
  EXPECT_LE(p.max.x, f.page.width_mm);
  EXPECT_LE(p.max.y, f.page.height_mm);
}

TEST(Gcode, SquareDotsAreSquareRingsAndTravelCanBeAFeed) {
  Fixture f;
  f.drawing.shape = DotShape::square;
  TempDir dir;
  GcodeOptions o;
  o.travel_feed_mm_min = 3000;
  o.pen_width_mm = 0.3;
  o.pen_up = "M5\nG4 P0.2";  // several lines
  write_gcode(f.drawing, f.page, dir / "s.gcode", o);
  const std::string text = read_file(dir / "s.gcode");
  EXPECT_EQ(text.find("G0 "), std::string::npos);
  EXPECT_NE(text.find(" F3000\n"), std::string::npos);
  EXPECT_EQ(text.find("G2 "), std::string::npos);
  o.pen_up = "M5";  // the parser matches one line; the G4 after it is a dwell
  const Parsed p = parse(text, o);
  EXPECT_TRUE(p.errors.empty()) << p.errors.front();
  ASSERT_EQ(p.sessions.size(), 4u);
  for (std::uint16_t k = 0; k < 3; ++k) expect_dots(p.sessions[k], f.drawing, f.page, o, k);
}

TEST(Gcode, OneFilePerInkWithoutPauses) {
  Fixture f;
  TempDir dir;
  GcodeOptions o;
  o.per_ink_files = true;
  const std::vector<fs::path> files = gcode_files(f.drawing, f.page, dir / "out.gcode", o);
  ASSERT_EQ(files.size(), 4u);
  EXPECT_EQ(files[0], dir / "out-black.gcode");
  EXPECT_EQ(files[1], dir / "out-blue.gcode");
  EXPECT_EQ(files[2], dir / "out-red.gcode");
  EXPECT_EQ(files[3], dir / "out-edges.gcode");
  const fs::path target = dir / "out.gcode";
  const OutputOptions options{{}, o};
  write_outputs(f.drawing, f.page, options, std::span(&target, 1), 2);
  EXPECT_FALSE(fs::exists(dir / "out.gcode"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 4);
  for (std::size_t k = 0; k < files.size(); ++k) {
    const Parsed p = parse(read_file(files[k]), o);
    EXPECT_TRUE(p.errors.empty()) << p.errors.front();
    EXPECT_TRUE(p.ended);
    EXPECT_TRUE(p.pauses.empty());
    ASSERT_EQ(p.sessions.size(), 1u);
    if (k < 3) {
      expect_dots(p.sessions[0], f.drawing, f.page, o, std::uint16_t(k));
    } else {
      expect_strokes(p.sessions[0], f.drawing, f.page, o);
    }
  }

  // Names: sanitized, and told apart when they collide.
  f.drawing.inks = {{"a b", {0, 0, 0}}, {"a_b", {0, 0, 1}}, {"Ä/", {1, 0, 0}}, {"edges", {}}};
  const auto names = gcode_files(f.drawing, f.page, dir / "x.GCODE", o);
  ASSERT_EQ(names.size(), 5u);
  EXPECT_EQ(names[0].filename(), "x-a_b.GCODE");
  EXPECT_EQ(names[1].filename(), "x-a_b-1.GCODE");
  EXPECT_EQ(names[2].filename(), "x-ink.GCODE");
  EXPECT_EQ(names[3].filename(), "x-edges-3.GCODE");
  EXPECT_EQ(names[4].filename(), "x-edges.GCODE");
}

TEST(Gcode, OneInkAndEdgesOfTheSameColorNeedNoPause) {
  Fixture f;
  f.drawing.inks.clear();
  for (Dot& d : f.drawing.dots) d.ink = 0;
  TempDir dir;
  const GcodeOptions o;
  write_gcode(f.drawing, f.page, dir / "a.gcode", o);
  const Parsed p = parse(read_file(dir / "a.gcode"), o);
  EXPECT_TRUE(p.errors.empty()) << p.errors.front();
  ASSERT_EQ(p.sessions.size(), 1u);
  ASSERT_EQ(p.sessions[0].size(), f.drawing.dots.size() + f.drawing.strokes.size());
  for (const std::string& line : p.header) EXPECT_EQ(line.find("M0"), std::string::npos) << line;
}

TEST(Gcode, OriginConventions) {
  Fixture f;
  TempDir dir;
  GcodeOptions lower, upper;
  upper.origin = GcodeOrigin::upper_left;
  write_gcode(f.drawing, f.page, dir / "l.gcode", lower);
  write_gcode(f.drawing, f.page, dir / "u.gcode", upper);
  const Parsed l = parse(read_file(dir / "l.gcode"), lower);
  const Parsed u = parse(read_file(dir / "u.gcode"), upper);
  EXPECT_TRUE(u.errors.empty()) << u.errors.front();
  ASSERT_EQ(u.sessions.size(), 4u);
  for (std::uint16_t k = 0; k < 3; ++k) expect_dots(u.sessions[k], f.drawing, f.page, upper, k);
  expect_strokes(u.sessions[3], f.drawing, f.page, upper);
  // The same marks, mirrored: y_upper = page height - y_lower.
  const Mark& a = l.sessions[0][0];
  const Mark& b = u.sessions[0][0];
  EXPECT_NEAR(a.start.x, b.start.x, 1e-9);
  EXPECT_NEAR(a.start.y, f.page.height_mm - b.start.y, 0.0011);
  // The first black dot in page terms (y down from the top edge).
  const Placement pl = place(f.drawing, f.page);
  const auto black = std::find_if(f.drawing.dots.begin(), f.drawing.dots.end(),
                                  [](const Dot& d) { return d.ink == 0; });
  ASSERT_NE(black, f.drawing.dots.end());
  EXPECT_NEAR(b.start.x, pl.offset_x_mm + pl.scale_mm * black->x, 0.001);
  EXPECT_NEAR(b.start.y, pl.offset_y_mm + pl.scale_mm * black->y, 0.001);
}

TEST(Gcode, HeaderRecordsTheMetadataInAscii) {
  Fixture f;
  f.drawing.metadata.emplace_back("stipple:input", "Ärger.jpg");
  f.drawing.inks[1].name = "bl(u)e";
  TempDir dir;
  const GcodeOptions o;
  write_gcode(f.drawing, f.page, dir / "a.gcode", o);
  const std::string text = read_file(dir / "a.gcode");
  for (const unsigned char c : text) ASSERT_TRUE((c >= 0x20 && c < 0x7F) || c == '\n') << int(c);
  const Parsed p = parse(text, o);
  EXPECT_TRUE(p.errors.empty()) << p.errors.front();
  std::string header;
  for (const std::string& line : p.header) header += line + "\n";
  EXPECT_NE(header.find("; \"stipple:seed\" = \"42\"\n"), std::string::npos) << header;
  EXPECT_NE(header.find("; \"stipple:style\" = '''\n; [dots]\n; scale = 0.7\n; '''\n"),
            std::string::npos)
      << header;
  EXPECT_NE(header.find("; \"stipple:input\" = \"\\u00c4rger.jpg\"\n"), std::string::npos)
      << header;
  EXPECT_NE(header.find("origin lower-left"), std::string::npos);
  EXPECT_NE(header.find("; M0 pauses for a pen change"), std::string::npos);
  // The M0 comment cannot be cut short by the ink's parentheses.
  ASSERT_FALSE(p.pauses.empty());
  EXPECT_NE(p.pauses[0].find("(change pen: bl?u?e #0000ff)"), std::string::npos) << p.pauses[0];
}

TEST(Gcode, RepeatsAreByteIdentical) {
  Fixture f;
  TempDir dir;
  GcodeOptions o;
  write_gcode(f.drawing, f.page, dir / "a.gcode", o);
  const std::vector<fs::path> targets{dir / "b.gcode", dir / "c.png", dir / "d.gcode"};
  write_outputs(f.drawing, f.page, OutputOptions{{}, o}, targets, 3);
  const std::string a = read_file(dir / "a.gcode");
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a, read_file(dir / "b.gcode"));
  EXPECT_EQ(a, read_file(dir / "d.gcode"));
  // The SvgOptions overload writes the default G-code.
  write_outputs(f.drawing, f.page, SvgOptions{}, std::span(&targets[0], 1), 1);
  EXPECT_EQ(a, read_file(dir / "b.gcode"));
}

TEST(Gcode, AFailureLeavesNoFileBehind) {
  Fixture f;
  TempDir dir;
  GcodeOptions o;
  o.per_ink_files = true;
  // One of the files would replace a folder: nothing is written, not even the other inks.
  fs::create_directory(dir / "out-red.gcode");
  EXPECT_THROW(write_gcode(f.drawing, f.page, dir / "out.gcode", o), OutputError);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
  // A missing folder.
  try {
    write_gcode(f.drawing, f.page, dir / "missing" / "out.gcode", o);
    ADD_FAILURE() << "no error";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  // Bad options: RenderError before any file.
  o.per_ink_files = false;
  for (auto bad :
       {+[](GcodeOptions& g) { g.pen_width_mm = 0; },
        +[](GcodeOptions& g) { g.draw_feed_mm_min = 0; },
        +[](GcodeOptions& g) { g.travel_feed_mm_min = -1; },
        +[](GcodeOptions& g) { g.pen_down_dwell_s = NAN; }, +[](GcodeOptions& g) { g.pen_up = ""; },
        +[](GcodeOptions& g) { g.pen_down = "M3 S90\x85"; }}) {
    GcodeOptions g = o;
    bad(g);
    EXPECT_THROW(write_gcode(f.drawing, f.page, dir / "b.gcode", g), RenderError);
  }
  // Through write_outputs, the failure is the target's and the other outputs are written.
  const std::vector<fs::path> targets{dir / "ok.svg", dir / "missing" / "x.gcode"};
  EXPECT_THROW(write_outputs(f.drawing, f.page, OutputOptions{}, targets, 2), OutputError);
  EXPECT_TRUE(fs::exists(dir / "ok.svg"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 2);
}

}  // namespace
}  // namespace stipple::renderer
