// Write time and size per output format for a synthetic 40k-dot drawing on the default page of
// `stipple render` (200 x 200 mm at 300 dpi: a 2362 x 2362 raster), with edge strokes, best of
// 3 runs (the machine is shared). Figures only; correctness is tests/renderer's job.
// `bench_writers PDF` runs only the cases whose label contains "PDF" (for a profiler).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "stipple/renderer/writers.hpp"
#include "stipple/sampling/random.hpp"

namespace fs = std::filesystem;
using namespace stipple;

namespace {

// A 512 x 512 drawing of about 40k dots on a jittered grid whose radii follow a dark disk in
// the middle (large dots) and light corners (small dots), like a stippled photo.
renderer::Drawing synthetic_drawing(int inks) {
  renderer::Drawing d;
  d.width = d.height = 512;
  Rng rng(7);
  const int n = 200;  // 200^2 = 40k dots
  const double cell = d.width / n;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      renderer::Dot dot;
      dot.x = (i + 0.2 + 0.6 * rng.uniform()) * cell;
      dot.y = (j + 0.2 + 0.6 * rng.uniform()) * cell;
      const double t = std::hypot(dot.x - 256, dot.y - 256) / 362.0;
      dot.radius = cell * (0.15 + 0.45 * (1 - t));
      dot.ink = std::uint16_t(inks > 1 ? rng.below(std::uint64_t(inks)) : 0);
      d.dots.push_back(dot);
    }
  }
  for (int k = 0; k < 300; ++k) {  // edge strokes, about a dozen points each
    renderer::Stroke s;
    double x = 512 * rng.uniform(), y = 512 * rng.uniform();
    for (int p = 0; p < 12; ++p) {
      s.push_back({x, y});
      x = std::clamp(x + 4 * (rng.uniform() - 0.5), 0.0, 512.0);
      y = std::clamp(y + 4 * (rng.uniform() - 0.5), 0.0, 512.0);
    }
    d.strokes.push_back(std::move(s));
  }
  d.stroke_width = 0.8;
  for (int k = 0; k < inks; ++k) {
    const double v = double(k) / std::max(1, inks);
    d.inks.push_back({"ink" + std::to_string(k), {v, 0.5 * v, 1 - v}});
  }
  d.metadata = {{"stipple:seed", "1"}, {"stipple:style", "[dots]\nscale = 0.7\n"}};
  return d;
}

const char* g_filter = nullptr;  // argv[1]: only the cases whose label contains it

void measure(const char* label, const renderer::Drawing& drawing, const renderer::Page& page,
             const fs::path& file, const renderer::SvgOptions& svg = {}) {
  if (g_filter && !std::strstr(label, g_filter)) return;
  // Wall time and process CPU time (steadier on a shared machine; the writers are serial).
  double best = 1e9, best_cpu = 1e9;
  for (int i = 0; i < 3; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu = std::clock();
    renderer::write_drawing(drawing, page, file, renderer::output_format(file), svg);
    best_cpu = std::min(best_cpu, double(std::clock() - cpu) / CLOCKS_PER_SEC);
    best = std::min(
        best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::printf("  %-34s %7.3f s wall %7.3f s cpu %9.0f kB\n", label, best, best_cpu,
              double(fs::file_size(file)) / 1e3);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) g_filter = argv[1];
  const fs::path tmp = fs::temp_directory_path() / "stipple-bench-writers";
  fs::create_directories(tmp);
  renderer::Page page;
  page.width_mm = page.height_mm = 200;
  page.dpi = 300;
  const auto raster = renderer::raster_size(page);
  const renderer::Drawing black = synthetic_drawing(0);
  std::printf("%zu dots, %zu strokes, %d x %d px raster (best of 3)\n", black.dots.size(),
              black.strokes.size(), raster.width, raster.height);
  measure("PNG, black on white (gray)", black, page, tmp / "black.png");
  measure("SVG, circles", black, page, tmp / "black.svg");
  measure("PDF", black, page, tmp / "black.pdf");
  measure("TIFF, black on white", black, page, tmp / "black.tif");

  const renderer::Drawing colors = synthetic_drawing(3);
  measure("PNG, 3 color inks (RGB)", colors, page, tmp / "colors.png");
  measure("SVG, 3 inks, layer per ink", colors, page, tmp / "colors.svg",
          {.mode = renderer::SvgDotMode::circles, .pen_width_mm = 0.5, .layer_per_ink = true});
  measure("PDF, 3 inks", colors, page, tmp / "colors.pdf");
  measure("SVG, strokes (plotter)", black, page, tmp / "strokes.svg",
          {.mode = renderer::SvgDotMode::strokes, .pen_width_mm = 0.3, .layer_per_ink = false});
  renderer::Page clear = page;
  clear.transparent_paper = true;
  measure("PNG, transparent paper (RGBA)", black, clear, tmp / "clear.png");
  renderer::Drawing squares = black;
  squares.shape = renderer::DotShape::square;
  measure("PNG, squares", squares, page, tmp / "squares.png");
  measure("PDF, squares", squares, page, tmp / "squares.pdf");
  return 0;
}
