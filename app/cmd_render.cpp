// stipple render: a photo to stipple art (paper Figure 1) in PNG/TIFF/..., SVG and PDF, all
// from one sampling, the format of each output chosen by its extension.
//
// Settings come from a style preset (--style, default paper), then --set key=value, then
// render's own flags, later ones winning. The flags that have a style key (--seed, --dpi,
// --ink, ...) become assignments to it, so the style every output records is the one drawn.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include "command.hpp"
#include "points_file.hpp"
#include "progress.hpp"
#include "render_style.hpp"
#include "stipple/pipeline/errors.hpp"
#include "stipple/pipeline/render_photo.hpp"
#include "stipple/pipeline/render_settings.hpp"
#include "stipple/pipeline/style_settings.hpp"
#include "stipple/renderer/outputs.hpp"
#include "stipple/renderer/writers.hpp"
#include "stipple/sizing/gray_image.hpp"
#include "stipple/styles/load.hpp"

namespace stipple::app {
namespace {

namespace fs = std::filesystem;
using pipeline::RenderSettings;

struct RenderArgs {
  std::string input;
  std::vector<std::string> outputs;
  std::string points;
  std::string style;
  std::vector<std::string> sets;
  /// Render's flags that have a style key, in command-line order of their definition: the
  /// flag (for error messages) and a function giving its assignments for the style so far.
  std::vector<std::pair<std::string, std::function<std::vector<std::string>(const styles::Style&)>>>
      flags;
  RenderSettings settings;  // what no style key covers: rmin, resolution, max_points, ...
  bool paper_tone = false;
  bool quiet = false, verbose = false;
};

std::string number(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

// A --size: the page.width, page.height and page.unit it assigns.
struct PageSize {
  double width = 0, height = 0;
  styles::Unit unit = styles::Unit::mm;
};

// Parses "WxH" followed by mm, in or px. Throws CommandError(exit_usage) for anything else,
// and for sides that are not finite and > 0.
PageSize parse_page_size(const std::string& text) {
  PageSize size;
  const auto x = text.find('x');
  std::string rest;
  try {
    std::size_t used = 0;
    if (x == std::string::npos) throw std::invalid_argument("no x");
    size.width = std::stod(text.substr(0, x), &used);
    if (used != x) throw std::invalid_argument("junk");
    const std::string tail = text.substr(x + 1);
    size.height = std::stod(tail, &used);
    rest = tail.substr(used);
  } catch (const std::exception&) {
    throw CommandError(exit_usage,
                       "--size: expected WxH followed by mm, in or px (e.g. "
                       "210x297mm), got '" +
                           text + "'");
  }
  if (rest == "mm") {
    size.unit = styles::Unit::mm;
  } else if (rest == "in") {
    size.unit = styles::Unit::in;
  } else if (rest == "px") {
    size.unit = styles::Unit::px;
  } else {
    throw CommandError(exit_usage, "--size: unit must be mm, in or px, got '" + text + "'");
  }
  if (!std::isfinite(size.width) || !std::isfinite(size.height) || size.width <= 0 ||
      size.height <= 0) {
    throw CommandError(exit_usage, "--size: both sides must be > 0, got '" + text + "'");
  }
  return size;
}

// A setting out of range, named as the user gave it: by render's flag, or by its style key
// where no flag sets it alone.
CommandError usage_error(const pipeline::SettingsError& e) {
  using pipeline::Setting;
  const char* name = "";
  switch (e.setting()) {
    case Setting::rmin:
      name = "--rmin";
      break;
    case Setting::spacing:
      name = "density.spacing";
      break;
    case Setting::size_by_tone:
      name = "dots.size_by_tone";
      break;
    case Setting::pen_scale:
      name = "svg.pen_width";
      break;
    case Setting::contrast:
      name = "--contrast";
      break;
    case Setting::resolution:
      name = "--resolution";
      break;
    case Setting::dot_scale:
      name = "--dot-scale";
      break;
    case Setting::stroke_scale:
      name = "--stroke-scale";
      break;
    case Setting::dpi:
      name = "--dpi";
      break;
    case Setting::page_size:
      name = "--size:";
      break;
    case Setting::page_margin:
      name = "page margin";
      break;
  }
  return CommandError(exit_usage, std::string(name) + " " + e.problem());
}

pipeline::RenderResult render(const fs::path& input, const RenderSettings& settings,
                              ProgressBar& progress) {
  try {
    return pipeline::render_photo(input, settings, progress.stage_callback());
  } catch (const pipeline::SettingsError& e) {
    throw usage_error(e);
  } catch (const pipeline::TooManyDots& e) {
    char message[200];
    std::snprintf(message, sizeof message,
                  "this render makes about %.3g dots, more than --max-points %.3g (raise "
                  "--rmin or lower --resolution)",
                  e.estimate(), e.limit());
    throw CommandError(exit_usage, message);
  } catch (const sizing::ImageError& e) {
    throw CommandError(exit_input, e.what());
  }
}

// The style after --style, --set and the flags; flag mistakes name the flag.
styles::Style effective_style(const RenderArgs& args) {
  styles::Style style = resolve_style(args.style, args.sets);
  for (const auto& [flag, assignments] : args.flags) {
    try {
      styles::apply_overrides(style, assignments(style));
    } catch (const styles::StyleError& e) {
      throw CommandError(exit_usage, flag + ": " + e.message());
    }
  }
  return style;
}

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
    throw CommandError(exit_output,
                       path.string() + ": folder " + folder.string() + " does not exist");
  if (::access(folder.c_str(), W_OK) != 0)
    throw CommandError(exit_output,
                       path.string() + ": folder " + folder.string() + " is not writable");
}

int run_render(RenderArgs& args) {
  const styles::Style style = effective_style(args);
  RenderSettings base = args.settings;
  base.match_tone = !args.paper_tone;
  const RenderSettings s = pipeline::settings_from_style(style, base);
  for (const auto& out : args.outputs) check_output(out, false);
  if (!args.points.empty()) check_output(args.points, true);

  const auto start = std::chrono::steady_clock::now();
  ProgressBar progress(!args.quiet);
  RenderSettings recorded = s;
  // What the style does not hold, so that the outputs alone repeat the render.
  recorded.metadata.emplace_back("stipple:input", fs::path(args.input).filename().string());
  recorded.metadata.emplace_back("stipple:resolution", std::to_string(s.resolution));
  if (s.rmin > 0) recorded.metadata.emplace_back("stipple:rmin", number(s.rmin));
  if (!s.match_tone) recorded.metadata.emplace_back("stipple:tone-matching", "off");
  pipeline::RenderResult result = render(args.input, recorded, progress);

  progress.stage("writing");
  auto write_start = std::chrono::steady_clock::now();
  std::vector<fs::path> outputs;
  for (const fs::path target : args.outputs) {
    if (renderer::output_format(target) == renderer::OutputFormat::raster) {
      const auto raster = renderer::raster_size(result.page);
      if (std::uint64_t(raster.width) * raster.height > renderer::max_raster_pixels_for(target)) {
        throw CommandError(exit_usage, target.string() + ": a raster of " +
                                           std::to_string(raster.width) + " x " +
                                           std::to_string(raster.height) +
                                           " pixels is too large; lower --dpi or --size");
      }
    }
    outputs.push_back(target);
  }
  // One writer a core (--threads); renderer::OutputError maps to exit_output in main.
  renderer::write_outputs(
      result.drawing, result.page, result.outputs(), outputs,
      std::max<std::size_t>(
          1, tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
  progress.update(double(args.outputs.size()) / double(args.outputs.size() + 1));
  if (!args.points.empty()) write_points_file(args.points, result.samples, result.sample_inks);
  result.times.write =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - write_start).count();
  progress.finish();

  if (!args.quiet) {
    const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double sifted =
        result.sampled ? 100.0 * (1.0 - double(result.samples.size()) / result.sampled) : 0.0;
    std::printf("%zu dots (%s), %zu edge strokes, %.0f x %.0f mm, style %s, %.2f s\n",
                result.drawing.dots.size(),
                s.style.sampling.sift ? ("sifted " + std::to_string(int(std::lround(sifted))) +
                                         "% from " + std::to_string(result.sampled))
                                            .c_str()
                                      : "not sifted",
                result.drawing.strokes.size(), result.page.width_mm, result.page.height_mm,
                style.name.c_str(), total);
    if (!result.sample_inks.empty()) {  // a colour style: each ink, and how much inks overlap
      std::string inks;
      for (std::size_t k = 0; k < result.drawing.inks.size(); ++k) {
        inks += (k ? ", " : "") + result.drawing.inks[k].name + " " +
                std::to_string(k < result.overlap.dots.size() ? result.overlap.dots[k] : 0);
      }
      std::printf("inks: %s; %.0f%% of the dots overlap another ink's\n", inks.c_str(),
                  100.0 * result.overlap.fraction());
    }
    if (args.verbose) {
      const pipeline::StageTimes& t = result.times;
      std::printf(
          "image %d x %d px, rmin %.3g px; stages (s): load %.3f, field %.3f, sample "
          "%.3f, sift %.3f, edges+order %.3f, write %.3f\n",
          result.image_width, result.image_height, result.rmin, t.load, t.field, t.sample, t.sift,
          t.edges, t.write);
    }
  }
  return exit_ok;
}

const CommandRegistration registration{Command{
    "render", "Render a photo as stipple art (PNG, TIFF, JPEG, SVG, PDF by extension)", 5,
    [](CLI::App& sub) -> CommandRun {
      auto args = std::make_shared<RenderArgs>();
      RenderSettings& s = args->settings;
      // A flag with a style key: `make` turns its parsed value into assignments. Flags are
      // applied in this order, after --set.
      auto flag = [args](CLI::Option* option, auto make) {
        const std::string name = option->get_name();
        args->flags.emplace_back(name, [option, make](const styles::Style& style) {
          return option->count() ? make(style) : std::vector<std::string>{};
        });
      };
      sub.add_option("input", args->input, "Photo (any format OpenImageIO reads)")->required();
      sub.add_option("-o,--output", args->outputs,
                     "Output file; repeat for several (format from the extension)")
          ->required();
      sub.add_option("--points", args->points,
                     "Also write the final dots as a points file (input-pixel coordinates)");
      sub.add_option("--style", args->style,
                     "Style preset: a bundled name (see `stipple styles`) or a .toml file; "
                     "default " +
                         std::string(styles::default_style_name));
      sub.add_option("--set", args->sets,
                     "Override one style key, e.g. --set dots.color=#ff0000 (repeatable; wins "
                     "over the preset, loses to the flags below)")
          ->allow_extra_args(false);
      auto seed = std::make_shared<std::uint64_t>();
      flag(sub.add_option("--seed", *seed, "Random seed (same seed, same art): sampling.seed"),
           [seed](const styles::Style&) {
             return std::vector<std::string>{"sampling.seed=" + std::to_string(*seed)};
           });
      auto size = std::make_shared<std::string>();
      flag(sub.add_option("--size", *size,
                          "Page size WxH with unit mm, in or px (px at --dpi): page.width, "
                          "page.height, page.unit; auto: the picture's long side 200 mm"),
           [size](const styles::Style&) {
             const PageSize p = parse_page_size(*size);
             return std::vector<std::string>{"page.width=" + number(p.width),
                                             "page.height=" + number(p.height),
                                             "page.unit=" + std::string(styles::to_string(p.unit))};
           });
      auto dpi = std::make_shared<double>();
      flag(sub.add_option("--dpi", *dpi, "Raster resolution, recorded in the file: page.dpi"),
           [dpi](const styles::Style&) {
             return std::vector<std::string>{"page.dpi=" + number(*dpi)};
           });
      flag(sub.add_flag("--no-sift")->description("Draw the maximal sample without sifting it"),
           [](const styles::Style&) { return std::vector<std::string>{"sampling.sift=false"}; });
      flag(sub.add_flag("--no-edges")->description("Draw no edge strokes"),
           [](const styles::Style&) { return std::vector<std::string>{"edges.enabled=false"}; });
      sub.add_option("--rmin", s.rmin,
                     "Smallest disk radius in input pixels, instead of density.spacing");
      sub.add_option("--resolution", s.resolution,
                     "Sampling cells along the longer side (default 1000, at most the photo's "
                     "pixels): the unit of px lengths in styles");
      auto contrast = std::make_shared<double>();
      flag(sub.add_option("--contrast", *contrast, "A in r = rmin (1 + A g^2): tone.contrast"),
           [contrast](const styles::Style&) {
             return std::vector<std::string>{"tone.contrast=" + number(*contrast)};
           });
      sub.add_flag("--paper-tone", args->paper_tone,
                   "Use the paper's plain r(g), without matching the dot coverage to the tone");
      auto dot_scale = std::make_shared<double>();
      flag(sub.add_option("--dot-scale", *dot_scale,
                          "Dot radius / rmin: dots.radius = this x density.spacing (absolute)"),
           [dot_scale](const styles::Style& style) {
             return std::vector<std::string>{
                 "dots.radius_mode=absolute",
                 "dots.radius=" + number(*dot_scale * style.density.spacing)};
           });
      auto stroke_scale = std::make_shared<double>();
      flag(sub.add_option("--stroke-scale", *stroke_scale,
                          "Edge width / rmin: edges.width = this x density.spacing"),
           [stroke_scale](const styles::Style& style) {
             return std::vector<std::string>{"edges.width=" +
                                             number(*stroke_scale * style.density.spacing)};
           });
      auto tone_flag = [&](const char* name, const char* key, const char* help) {
        auto value = std::make_shared<double>();
        flag(sub.add_option(name, *value, help), [value, key](const styles::Style&) {
          return std::vector<std::string>{std::string(key) + "=" + number(*value)};
        });
      };
      tone_flag("--black", "tone.black_point", "Levels: luminance drawn black: tone.black_point");
      tone_flag("--white", "tone.white_point", "Levels: luminance drawn white: tone.white_point");
      tone_flag("--gamma", "tone.gamma", "Gamma on the gray values (> 1 lightens): tone.gamma");
      flag(sub.add_flag("--invert")->description("Invert the gray values: tone.invert"),
           [](const styles::Style&) { return std::vector<std::string>{"tone.invert=true"}; });
      auto ink = std::make_shared<std::string>();
      flag(sub.add_option("--ink", *ink,
                          "Ink color #rrggbb of dots and edges: dots.color, "
                          "edges.color"),
           [ink](const styles::Style&) {
             return std::vector<std::string>{"dots.color=" + *ink, "edges.color=" + *ink};
           });
      auto paper = std::make_shared<std::string>();
      flag(sub.add_option("--paper", *paper,
                          "Paper color #rrggbb (transparent pixels show it): paper.color"),
           [paper](const styles::Style&) {
             return std::vector<std::string>{"paper.color=" + *paper};
           });
      sub.add_option("--max-points", s.max_points, "Refuse renders above this many dots (5e6)");
      sub.add_flag("-q,--quiet", args->quiet, "No progress bar and no summary");
      sub.add_flag("-v,--verbose", args->verbose, "Also print the image size and stage times");
      sub.footer(
          "Precedence: the preset < --set < the flags above. Every output records the "
          "effective style (seed included) and the input's name.");
      return [args] { return run_render(*args); };
    }}};

}  // namespace
}  // namespace stipple::app
