// stipple render: a photo to stipple art (paper Figure 1) in PNG/TIFF/..., SVG and PDF, all
// from one sampling, the format of each output chosen by its extension.
//
// Several photos make a batch: each -o (and --points) is a pattern (output_pattern.hpp)
// expanded per photo, and photos are rendered side by side, a few at a time. A photo that
// fails is reported on its line and the others still finish; each photo's files are the
// bytes that rendering it alone gives.
//
// Settings come from a style preset (--style, default paper), then --set key=value, then
// render's own flags, later ones winning. The flags that have a style key (--seed, --dpi,
// --ink, ...) become assignments to it, so the style every output records is the one drawn.

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include "batch_progress.hpp"
#include "command.hpp"
#include "output_pattern.hpp"
#include "points_file.hpp"
#include "progress.hpp"
#include "render_style.hpp"
#include "stipple/imageio/image_io.hpp"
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
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;  // patterns
  std::string points;                // a pattern, or empty
  unsigned jobs = 0;                 // photos at once; 0: one per thread, at most 4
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

// printf into a std::string.
[[gnu::format(printf, 2, 3)]] void append(std::string& out, const char* format, ...) {
  char text[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  out += text;
}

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
                              const pipeline::StageProgress& progress) {
  try {
    return pipeline::render_photo(input, settings, progress);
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

// One photo of the command and the files it writes.
struct PhotoJob {
  fs::path input;
  std::vector<fs::path> outputs;
  fs::path points;  // empty: none
};

// Where a path leads, for telling whether two names are one file: symbolic links of the
// existing part resolved, "." and ".." removed.
fs::path file_identity(const fs::path& path) {
  std::error_code ec;
  fs::path absolute = fs::absolute(path, ec);
  if (ec) absolute = path;
  fs::path resolved = fs::weakly_canonical(absolute, ec);
  return ec ? absolute.lexically_normal() : resolved;
}

// The photos' files from the patterns. Throws CommandError(exit_usage) when several photos
// share a pattern without a placeholder, when two outputs are one file (of two photos, or
// of one photo twice) or when an output is one of the photos; then nothing has been read.
std::vector<PhotoJob> plan_jobs(const RenderArgs& args) {
  std::vector<OutputPattern> patterns;
  for (const auto& text : args.outputs) patterns.emplace_back("-o", text);
  std::optional<OutputPattern> points;
  if (!args.points.empty()) points.emplace("--points", args.points);
  if (args.inputs.size() > 1) {
    auto require_placeholder = [](const OutputPattern& pattern) {
      if (!pattern.has_placeholder()) {
        throw CommandError(exit_usage,
                           pattern.option() + " " + pattern.text() +
                               ": several photos would all be written to this one file; use a "
                               "placeholder ({stem}, {name} or {dir}), e.g. out/{stem}.svg");
      }
    };
    for (const auto& pattern : patterns) require_placeholder(pattern);
    if (points) require_placeholder(*points);
  }

  struct Claim {
    std::size_t photo;
    std::string what;  // "-o PATTERN", "--points PATTERN" or "" for a photo itself
  };
  std::map<fs::path, Claim> claims;
  std::vector<PhotoJob> jobs;
  for (std::size_t i = 0; i < args.inputs.size(); ++i) {
    claims.try_emplace(file_identity(args.inputs[i]), Claim{i, ""});
  }
  auto claim = [&](std::size_t i, const fs::path& file, const OutputPattern& pattern) {
    const std::string what = pattern.option() + " " + pattern.text();
    const auto [at, fresh] = claims.try_emplace(file_identity(file), Claim{i, what});
    if (fresh) return;
    const Claim& other = at->second;
    const std::string& input = args.inputs[i];
    if (other.what.empty()) {
      throw CommandError(exit_usage, file.string() + " (" + what + " for " + input +
                                         "): would overwrite the photo " +
                                         args.inputs[other.photo]);
    }
    if (other.photo == i) {
      throw CommandError(exit_usage, file.string() + ": written twice for " + input + " (" +
                                         other.what + " and " + what + ")");
    }
    throw CommandError(exit_usage, file.string() + ": the output of both " +
                                       args.inputs[other.photo] + " and " + input + " (" + what +
                                       "); tell them apart with {name} or {dir}");
  };
  for (std::size_t i = 0; i < args.inputs.size(); ++i) {
    PhotoJob job;
    job.input = args.inputs[i];
    for (const auto& pattern : patterns) {
      job.outputs.push_back(pattern.expand(job.input));
      claim(i, job.outputs.back(), pattern);
    }
    if (points) {
      job.points = points->expand(job.input);
      claim(i, job.points, *points);
    }
    jobs.push_back(std::move(job));
  }
  return jobs;
}

// Renders one photo and writes its files: what the photo prints, and its times.
struct PhotoDone {
  pipeline::RenderResult result;
  double seconds = 0;
};

PhotoDone render_job(const PhotoJob& job, const RenderSettings& s,
                     const pipeline::StageProgress& progress, std::size_t writers) {
  const auto start = std::chrono::steady_clock::now();
  RenderSettings recorded = s;
  // What the style does not hold, so that the outputs alone repeat the render.
  recorded.metadata.emplace_back("stipple:input", job.input.filename().string());
  recorded.metadata.emplace_back("stipple:resolution", std::to_string(s.resolution));
  if (s.rmin > 0) recorded.metadata.emplace_back("stipple:rmin", number(s.rmin));
  if (!s.match_tone) recorded.metadata.emplace_back("stipple:tone-matching", "off");
  PhotoDone done{render(job.input, recorded, progress)};
  pipeline::RenderResult& result = done.result;

  progress("writing", 0.0);
  auto write_start = std::chrono::steady_clock::now();
  for (const fs::path& target : job.outputs) {
    if (renderer::output_format(target) == renderer::OutputFormat::raster) {
      const auto raster = renderer::raster_size(result.page);
      if (std::uint64_t(raster.width) * raster.height > renderer::max_raster_pixels_for(target)) {
        throw CommandError(exit_usage, target.string() + ": a raster of " +
                                           std::to_string(raster.width) + " x " +
                                           std::to_string(raster.height) +
                                           " pixels is too large; lower --dpi or --size");
      }
    }
  }
  // renderer::OutputError maps to exit_output (describe_failure).
  renderer::write_outputs(result.drawing, result.page, result.outputs(), job.outputs, writers);
  progress("writing", double(job.outputs.size()) / double(job.outputs.size() + 1));
  if (!job.points.empty()) write_points_file(job.points, result.samples, result.sample_inks);
  const auto end = std::chrono::steady_clock::now();
  result.times.write = std::chrono::duration<double>(end - write_start).count();
  progress("writing", 1.0);
  done.seconds = std::chrono::duration<double>(end - start).count();
  return done;
}

// What a rendered photo prints: the summary, the inks of a colour style, and with
// --verbose the stage times; each line starting with `prefix`.
std::string summary(const RenderArgs& args, const styles::Style& style, const PhotoDone& done,
                    const std::string& prefix) {
  const pipeline::RenderResult& result = done.result;
  std::string text = prefix;
  const double sifted =
      result.sampled ? 100.0 * (1.0 - double(result.samples.size()) / result.sampled) : 0.0;
  append(text, "%zu dots (%s), %zu edge strokes, %.0f x %.0f mm, style %s, %.2f s\n",
         result.drawing.dots.size(),
         style.sampling.sift ? ("sifted " + std::to_string(int(std::lround(sifted))) + "% from " +
                                std::to_string(result.sampled))
                                   .c_str()
                             : "not sifted",
         result.drawing.strokes.size(), result.page.width_mm, result.page.height_mm,
         style.name.c_str(), done.seconds);
  if (!result.sample_inks.empty()) {  // a colour style: each ink, and how much inks overlap
    std::string inks;
    for (std::size_t k = 0; k < result.drawing.inks.size(); ++k) {
      inks += (k ? ", " : "") + result.drawing.inks[k].name + " " +
              std::to_string(k < result.overlap.dots.size() ? result.overlap.dots[k] : 0);
    }
    text += prefix;
    append(text, "inks: %s; %.0f%% of the dots overlap another ink's\n", inks.c_str(),
           100.0 * result.overlap.fraction());
  }
  if (args.verbose) {
    const pipeline::StageTimes& t = result.times;
    text += prefix;
    append(text,
           "image %d x %d px, rmin %.3g px; stages (s): load %.3f, field %.3f, sample "
           "%.3f, sift %.3f, edges+order %.3f, write %.3f\n",
           result.image_width, result.image_height, result.rmin, t.load, t.field, t.sample, t.sift,
           t.edges, t.write);
  }
  return text;
}

// A photo's failure in a batch names the photo, unless its message starts with it already.
std::string name_photo(const std::string& line, const fs::path& input) {
  for (const std::string head : {"stipple: error: ", "stipple: internal error: "}) {
    if (line.rfind(head, 0) != 0) continue;
    const std::string what = line.substr(head.size());
    if (what.rfind(input.string() + ":", 0) == 0) return line;
    return head + input.string() + ": " + what;
  }
  return line;
}

// The photos' order of rendering: the most sampling cells (the pixels, down to `resolution`
// along the longer side, as render_photo samples them) first, so that the last photos to
// finish are small ones and no lane idles long while another renders a large photo. A photo
// that cannot be opened comes first: it fails at once. Reads each file's header only.
std::vector<std::size_t> largest_first(const std::vector<PhotoJob>& jobs, int resolution) {
  std::vector<double> cells(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    std::string problem;
    const auto reader = imageio::open_image(jobs[i].input, problem);
    if (!reader) {
      cells[i] = HUGE_VAL;
      continue;
    }
    const imageio::ImageHeader& header = reader->header();
    const double w = header.width, h = header.height, side = std::max(w, h);
    const double scale = side > resolution ? resolution / side : 1.0;
    cells[i] = w * h * scale * scale;
  }
  std::vector<std::size_t> order(jobs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cells[a] > cells[b]; });
  return order;
}

int run_batch(const RenderArgs& args, const styles::Style& style, const RenderSettings& s,
              const std::vector<PhotoJob>& jobs, std::size_t threads) {
  const auto start = std::chrono::steady_clock::now();
  // At most `lanes` renders are resident at once; each lane takes the next photo when its
  // own is written. The thread count still bounds how many run at the same moment.
  const std::size_t lanes =
      std::min(jobs.size(), args.jobs ? std::size_t(args.jobs) : std::min<std::size_t>(threads, 4));
  BatchProgress progress(jobs.size(), !args.quiet);
  std::vector<int> codes(jobs.size(), exit_ok);
  std::atomic<std::size_t> next{0}, busy_lanes{lanes};
  const std::vector<std::size_t> order = largest_first(jobs, s.resolution);

  auto render_photo = [&](std::size_t i) {
    const PhotoJob& job = jobs[i];
    progress.started(i, job.input.filename().string());
    try {
      // The writers share the threads with the other lanes still at work.
      const std::size_t writers =
          std::max<std::size_t>(1, threads / std::max<std::size_t>(1, busy_lanes));
      const PhotoDone done = render_job(
          job, s, [&](std::string_view stage, double f) { progress.stage(i, stage, f); }, writers);
      if (!args.quiet) progress.print_out(summary(args, style, done, job.input.string() + ": "));
    } catch (...) {
      const Failure failure = describe_failure(std::current_exception());
      codes[i] = failure.code;
      progress.print_error(name_photo(failure.line, job.input));
    }
    progress.finished(i);
  };
  auto lane = [&] {
    for (std::size_t k; (k = next++) < jobs.size();) {
      // A thread waiting inside this render's parallel loops takes only this render's tasks,
      // never another photo's whole render, so that no more than `lanes` are resident and
      // each photo finishes as soon as its own work is done.
      tbb::this_task_arena::isolate([&] { render_photo(order[k]); });
    }
    --busy_lanes;
  };
  tbb::task_group group;
  for (std::size_t k = 0; k < lanes; ++k) group.run(lane);
  group.wait();
  progress.finish();

  const auto failed = std::size_t(
      std::count_if(codes.begin(), codes.end(), [](int code) { return code != exit_ok; }));
  if (!args.quiet) {
    std::printf("rendered %zu of %zu photos, %zu failed, %.1f s\n", jobs.size() - failed,
                jobs.size(), failed,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return failed ? exit_batch_failed : exit_ok;
}

int run_render(RenderArgs& args) {
  const styles::Style style = effective_style(args);
  RenderSettings base = args.settings;
  base.match_tone = !args.paper_tone;
  const RenderSettings s = pipeline::settings_from_style(style, base);
  const std::vector<PhotoJob> jobs = plan_jobs(args);
  // Every output of every photo is checked before any work.
  for (const PhotoJob& job : jobs) {
    for (const auto& out : job.outputs) check_output(out, false);
    if (!job.points.empty()) check_output(job.points, true);
  }
  const std::size_t threads = std::max<std::size_t>(
      1, tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  if (jobs.size() > 1) return run_batch(args, style, s, jobs, threads);

  ProgressBar progress(!args.quiet);
  // One writer a core (--threads).
  const PhotoDone done = render_job(jobs.front(), s, progress.stage_callback(), threads);
  progress.finish();
  if (!args.quiet) std::fputs(summary(args, style, done, "").c_str(), stdout);
  return exit_ok;
}

const CommandRegistration registration{Command{
    "render", "Render photos as stipple art (PNG, TIFF, JPEG, SVG, PDF by extension)", 5,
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
      sub.add_option("input", args->inputs,
                     "Photos (any format OpenImageIO reads); several make a batch")
          ->required();
      sub.add_option("-o,--output", args->outputs,
                     "Output file; repeat for several (format from the extension). With "
                     "several photos a pattern: {stem}, {name}, {dir} of each photo")
          ->required()
          ->allow_extra_args(false);
      sub.add_option("--points", args->points,
                     "Also write the final dots as a points file (input-pixel coordinates); a "
                     "pattern like -o");
      sub.add_option("-j,--jobs", args->jobs,
                     "Photos of a batch rendered at once, each holding its own memory "
                     "(default: one per thread, at most 4)")
          ->check(CLI::Range(1u, 1024u));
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
          "effective style (seed included) and the input's name.\n"
          "Several photos: stipple render photos/*.jpg -o 'out/{stem}.png' -o "
          "'out/{stem}.pdf'. In a pattern {stem} is the photo's name without its extension, "
          "{name} its name, {dir} its folder ('.' if none), {{ and }} a brace. Each photo's "
          "files are those it gets alone; a photo that fails is reported and the others are "
          "still rendered; the exit status is then 5.");
      return [args] { return run_render(*args); };
    }}};

}  // namespace
}  // namespace stipple::app
