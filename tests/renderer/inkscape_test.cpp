// Inkscape (Debian's inkscape 1.2, headless) reads the SVG with one layer per ink: exactly one
// layer per ink, labeled by its name, holding that ink's dots and no others. Skipped when
// inkscape is not installed.

#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "stipple/renderer/writers.hpp"
#include "test_support.hpp"

namespace stipple::renderer {
namespace {

namespace fs = std::filesystem;
using test::read_file;
using test::run_command;
using test::TempDir;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Inkscape, FindsOneLayerPerInkWithItsDots) {
  if (run_command("command -v inkscape").exit_code != 0)
    GTEST_SKIP() << "inkscape is not installed";
  TempDir dir;
  // Inkscape wants a writable home and runtime folder, even headless.
  for (const char* sub : {"home", "run"}) fs::create_directories(dir / sub);
  fs::permissions(dir / "run", fs::perms::owner_all, fs::perm_options::replace);
  const std::string env = "HOME='" + (dir / "home").string() + "' XDG_RUNTIME_DIR='" +
                          (dir / "run").string() + "' XDG_CONFIG_HOME='" + (dir / "home").string() +
                          "/.config' XDG_CACHE_HOME='" + (dir / "home").string() + "/.cache' ";

  Drawing d;
  d.width = 100;
  d.height = 60;
  d.inks = {
      {"cyan", {0, 1, 1}}, {"magenta", {1, 0, 1}}, {"yellow", {1, 1, 0}}, {"key black", {0, 0, 0}}};
  const std::vector<std::size_t> per_ink{6, 9, 12, 4};
  // Interleaved in the drawing, so the layers are the writer's grouping, not the input order.
  for (std::size_t i = 0, placed = 0; placed < 31; ++i) {
    const std::size_t k = i % 4;
    std::size_t have = 0;
    for (const Dot& dot : d.dots) have += dot.ink == k;
    if (have == per_ink[k]) continue;
    d.dots.push_back(
        {5.0 + 9.0 * double(placed % 10), 5.0 + 12.0 * double(placed / 10), 2.0, std::uint16_t(k)});
    ++placed;
  }
  d.strokes = {{{0, 0}, {100, 60}}};
  d.metadata = {{"stipple:seed", "42"}};
  Page page{120, 80, 5, 100, {0, 0, 0}, {1, 1, 1}, false};
  const fs::path svg = dir / "c.svg";
  write_drawing(d, page, svg, OutputFormat::svg, {.layer_per_ink = true});

  // --query-all lists every object with a bounding box, in document order: each layer, then
  // what it holds.
  const auto all = run_command(env + "inkscape --query-all '" + svg.string() + "' 2>/dev/null");
  ASSERT_EQ(all.exit_code, 0) << all.output;
  std::vector<std::string> ids;
  std::istringstream lines(all.output);
  for (std::string line; std::getline(lines, line);)
    if (const auto comma = line.find(','); comma != std::string::npos)
      ids.push_back(line.substr(0, comma));
  for (std::size_t k = 0; k < per_ink.size(); ++k) {
    const std::string layer = "ink" + std::to_string(k);
    ASSERT_EQ(std::count(ids.begin(), ids.end(), layer), 1) << layer << "\n" << all.output;
    auto at = std::find(ids.begin(), ids.end(), layer) + 1;
    std::size_t circles = 0;
    for (; at != ids.end() && at->starts_with("circle"); ++at) ++circles;
    EXPECT_EQ(circles, per_ink[k]) << layer << "\n" << all.output;
  }
  EXPECT_EQ(std::count_if(ids.begin(), ids.end(),
                          [](const std::string& id) { return id.starts_with("circle"); }),
            31);

  // Each layer alone, as Inkscape exports it: a layer labeled by the ink's name holding the
  // ink's dots, and no other ink.
  for (std::size_t k = 0; k < per_ink.size(); ++k) {
    const fs::path out = dir / ("layer" + std::to_string(k) + ".svg");
    const auto r = run_command(env + "inkscape '" + svg.string() + "' --export-id=ink" +
                               std::to_string(k) + " --export-id-only --export-type=svg " +
                               "--export-filename='" + out.string() + "' 2>/dev/null");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string layer = read_file(out);
    EXPECT_EQ(count(layer, "<circle"), per_ink[k]) << layer;
    EXPECT_EQ(count(layer, "inkscape:groupmode=\"layer\""), 1u) << layer;
    for (std::size_t other = 0; other < d.inks.size(); ++other) {
      EXPECT_EQ(count(layer, "inkscape:label=\"" + d.inks[other].name + "\""), other == k ? 1u : 0u)
          << layer;
    }
  }
}

}  // namespace
}  // namespace stipple::renderer
