// stipple render: a photo to stipple art (paper Figure 1) in PNG/TIFF/..., SVG and PDF, all
// from one sampling, the format of each output chosen by its extension.

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "atomic_output.hpp"
#include "command.hpp"
#include "points_file.hpp"
#include "progress.hpp"
#include "render_pipeline.hpp"
#include "render_settings.hpp"
#include "stipple/renderer/writers.hpp"

namespace stipple::app {
namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  std::string input;
  std::vector<std::string> outputs;
  std::string points;
  std::string size;
  RenderSettings settings;
  bool no_sift = false, no_edges = false, paper_tone = false;
  bool quiet = false, verbose = false;
};

// Fails before any work when an output cannot be written: unknown format, missing or
// read-only folder.
void check_output(const fs::path& path, bool is_points) {
  if (!is_points) {
    try {
      renderer::output_format(path);
    } catch (const renderer::RenderError& e) {
      throw CommandError(exit_usage, e.what());
    }
  }
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw CommandError(exit_output, path.string() + ": folder " + folder.string() +
                                        " does not exist");
  if (::access(folder.c_str(), W_OK) != 0)
    throw CommandError(exit_output, path.string() + ": folder " + folder.string() +
                                        " is not writable");
}

int run_render(RenderArgs& args) {
  RenderSettings& s = args.settings;
  s.sift = !args.no_sift;
  s.edges = !args.no_edges;
  s.match_tone = !args.paper_tone;
  if (!args.size.empty()) s.page_size = parse_page_size(args.size);
  for (const auto& out : args.outputs) check_output(out, false);
  if (!args.points.empty()) check_output(args.points, true);

  const auto start = std::chrono::steady_clock::now();
  ProgressBar progress(!args.quiet);
  RenderResult result = render_photo(args.input, s, progress);

  progress.stage("writing");
  auto write_start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < args.outputs.size(); ++i) {
    const fs::path target = args.outputs[i];
    const auto format = renderer::output_format(target);
    if (format == renderer::OutputFormat::raster) {
      const auto raster = renderer::raster_size(result.page);
      if (std::uint64_t(raster.width) * raster.height > renderer::max_raster_pixels) {
        throw CommandError(exit_usage, target.string() + ": a raster of " +
                                           std::to_string(raster.width) + " x " +
                                           std::to_string(raster.height) +
                                           " pixels is too large; lower --dpi or --size");
      }
    }
    write_atomically(target, [&](const fs::path& temporary) {
      renderer::write_drawing(result.drawing, result.page, temporary, format);
    });
    progress.update(double(i + 1) / double(args.outputs.size() + 1));
  }
  if (!args.points.empty()) write_points_file(args.points, result.samples);
  result.times.write =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - write_start).count();
  progress.finish();

  if (!args.quiet) {
    const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double sifted =
        result.sampled ? 100.0 * (1.0 - double(result.samples.size()) / result.sampled) : 0.0;
    std::printf("%zu dots (%s), %zu edge strokes, %.0f x %.0f mm, %.2f s\n",
                result.samples.size(),
                s.sift ? ("sifted " + std::to_string(int(std::lround(sifted))) + "% from " +
                          std::to_string(result.sampled))
                             .c_str()
                       : "not sifted",
                result.drawing.strokes.size(), result.page.width_mm, result.page.height_mm,
                total);
    if (args.verbose) {
      const StageTimes& t = result.times;
      std::printf("image %d x %d px, rmin %.3g px; stages (s): load %.3f, field %.3f, sample "
                  "%.3f, sift %.3f, edges+order %.3f, write %.3f\n",
                  result.image_width, result.image_height, result.rmin, t.load, t.field,
                  t.sample, t.sift, t.edges, t.write);
    }
  }
  return exit_ok;
}

renderer::Color parse_color(const std::string& option, const std::string& text) {
  unsigned r = 0, g = 0, b = 0;
  char tail = 0;
  if (text.size() != 7 || std::sscanf(text.c_str(), "#%2x%2x%2x%c", &r, &g, &b, &tail) != 3)
    throw CommandError(exit_usage, option + ": expected a color #rrggbb, got '" + text + "'");
  return {r / 255.0, g / 255.0, b / 255.0};
}

const CommandRegistration registration{Command{
    "render", "Render a photo as stipple art (PNG, TIFF, JPEG, SVG, PDF by extension)", 5,
    [](CLI::App& sub) -> CommandRun {
      auto args = std::make_shared<RenderArgs>();
      auto ink = std::make_shared<std::string>();
      auto paper = std::make_shared<std::string>();
      RenderSettings& s = args->settings;
      sub.add_option("input", args->input, "Photo (any format OpenImageIO reads)")->required();
      sub.add_option("-o,--output", args->outputs,
                     "Output file; repeat for several (format from the extension)")
          ->required();
      sub.add_option("--points", args->points,
                     "Also write the final dots as a points file (input-pixel coordinates)");
      sub.add_option("--seed", s.seed, "Random seed (same seed, same art)");
      sub.add_option("--size", args->size,
                     "Page size WxH with unit mm, in or px (px at --dpi); default: long side "
                     "200 mm, the photo's aspect ratio");
      sub.add_option("--dpi", s.dpi, "Raster resolution, recorded in the file (default 300)");
      sub.add_flag("--no-sift", args->no_sift, "Draw the maximal sample without sifting it");
      sub.add_flag("--no-edges", args->no_edges, "Draw no edge strokes");
      sub.add_option("--rmin", s.rmin,
                     "Smallest disk radius in input pixels (default: from --resolution)");
      sub.add_option("--resolution", s.resolution,
                     "Sampling cells along the longer side when --rmin is not given (default "
                     "1000, at most the photo's pixels)");
      sub.add_option("--contrast", s.contrast, "A in r = rmin (1 + A g^2) (default 9)");
      sub.add_flag("--paper-tone", args->paper_tone,
                   "Use the paper's plain r(g), without matching the dot coverage to the tone");
      sub.add_option("--dot-scale", s.dot_scale, "Dot radius / rmin (default 0.7)");
      sub.add_option("--stroke-scale", s.stroke_scale, "Edge width / rmin (default 0.6)");
      sub.add_option("--black", s.tone.black_point, "Levels: luminance drawn black (0)");
      sub.add_option("--white", s.tone.white_point, "Levels: luminance drawn white (1)");
      sub.add_option("--gamma", s.tone.gamma, "Gamma on the gray values (> 1 lightens)");
      sub.add_flag("--invert", s.tone.invert, "Invert the gray values");
      sub.add_option("--ink", *ink, "Ink color #rrggbb (default #000000)");
      sub.add_option("--paper", *paper,
                     "Paper color #rrggbb (default #ffffff; transparent pixels show it)");
      sub.add_option("--max-points", s.max_points, "Refuse renders above this many dots (5e6)");
      sub.add_flag("-q,--quiet", args->quiet, "No progress bar and no summary");
      sub.add_flag("-v,--verbose", args->verbose, "Also print the image size and stage times");
      return [args, ink, paper] {
        if (!ink->empty()) args->settings.ink = parse_color("--ink", *ink);
        if (!paper->empty()) {
          args->settings.paper = parse_color("--paper", *paper);
          const auto& p = args->settings.paper;
          args->settings.tone.paper = {p.r, p.g, p.b};
        }
        return run_render(*args);
      };
    }}};

}  // namespace
}  // namespace stipple::app
