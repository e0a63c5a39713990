// The tone metric (issue 15, stipple/metrics/tone_metric.hpp) of every bundled photo
// (gallery/photos) rendered with the default preset at 300 dpi on its default page (the long
// side 200 mm), against the targets: MAE <= 0.040, |bias| <= 0.015 and MAE near edges
// <= 1.25 x MAE elsewhere (no halos).
//
// Renders as `stipple render PHOTO -o X.png --dpi 300` does, in this process: the default
// preset -> pipeline::settings_from_style -> pipeline::render_photo -> renderer::write_outputs.
// The seconds per render are those of the work (style, render, PNG), without a process start.
//
// bench_tone [--keep FOLDER] [--colors PRESET,...] [--no-gray]: FOLDER keeps the renders
// (default: a temporary folder, removed); the colour table renders each named preset (default
// cmyk; its DE2000 target is the cmyk preset's, the overlap target every preset's); --no-gray
// skips the gray table.

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <tbb/global_control.h>

#include "stipple/metrics/color_metric.hpp"
#include "stipple/metrics/tone_metric.hpp"
#include "stipple/pipeline/render_photo.hpp"
#include "stipple/pipeline/style_settings.hpp"
#include "stipple/renderer/outputs.hpp"
#include "stipple/styles/load.hpp"

namespace fs = std::filesystem;
using namespace stipple;

namespace {

constexpr double kMaxMae = 0.040;
constexpr double kMaxBias = 0.015;
constexpr double kMaxNearToElsewhere = 1.25;

// Issue 16's colour targets: mean DE2000 <= 6 with the `cmyk` preset, and at most 10% of the
// dots over another ink's, on the colour photos it names.
constexpr double kMaxDeltaE = 6.0;
constexpr double kMaxOverlap = 0.10;
constexpr const char* kColorPhotos[] = {"astronaut.png", "chelsea.png", "coffee.png", "rocket.jpg"};

/// Renders `photo` with `style_name` at 300 dpi on its default page to the PNG `render`.
pipeline::RenderResult render_png(const fs::path& photo, const fs::path& render,
                                  std::string_view style_name, bool fit_page = false) {
  styles::Style style = styles::load_style(style_name);
  styles::apply_overrides(style, {"page.dpi=300"});  // --dpi 300
  // The metrics compare the whole page with the photo: a preset's own page (pens: A4 with
  // margins) would count its blank paper as error.
  if (fit_page)
    styles::apply_overrides(style, {"page.width=auto", "page.height=auto", "page.margin=0"});
  const pipeline::RenderSettings settings = pipeline::settings_from_style(style);
  pipeline::RenderResult result = pipeline::render_photo(photo, settings, {});
  renderer::write_outputs(
      result.drawing, result.page, result.outputs(), std::vector<fs::path>{render},
      std::max<std::size_t>(
          1, tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
  return result;
}

/// Renders `photo` with the default preset at 300 dpi on its default page to the PNG
/// `render`; returns the number of dots drawn.
std::size_t render_png(const fs::path& photo, const fs::path& render) {
  return render_png(photo, render, styles::default_style_name).drawing.dots.size();
}

bool is_photo(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff";
}

const char* verdict(bool pass) {
  return pass ? "pass" : "FAIL";
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    if (end > start) out.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path keep;
  std::vector<std::string> color_presets = {"cmyk"};
  bool gray = true;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--keep" && i + 1 < argc) {
      keep = argv[++i];
    } else if (arg == "--colors" && i + 1 < argc) {
      color_presets = split_commas(argv[++i]);
    } else if (arg == "--no-gray") {
      gray = false;
    } else {
      std::fprintf(stderr, "usage: bench_tone [--keep FOLDER] [--colors PRESET,...] [--no-gray]\n");
      return 2;
    }
  }
  const fs::path photos = fs::path(STIPPLE_SOURCE_DIR) / "gallery" / "photos";
  std::vector<fs::path> inputs;
  for (const auto& entry : fs::directory_iterator(photos))
    if (entry.is_regular_file() && is_photo(entry.path())) inputs.push_back(entry.path());
  std::sort(inputs.begin(), inputs.end());

  fs::path folder = keep;
  if (folder.empty()) {
    std::random_device rd;
    folder = fs::temp_directory_path() / ("stipple-bench-tone-" + std::to_string(rd()));
  }
  fs::create_directories(folder);

  if (gray) {
    std::printf(
        "tone metric, default preset, default page, 300 dpi; targets: MAE <= %.3f, "
        "|bias| <= %.3f, near <= %.2f x elsewhere\n",
        kMaxMae, kMaxBias, kMaxNearToElsewhere);
    std::printf("%-20s %11s %7s %7s %8s %7s %7s %6s  %-4s %-4s %-4s %6s\n", "photo", "render px",
                "dots", "MAE", "bias", "near", "else", "ratio", "MAE", "bias", "halo", "s");
    int passed = 0, mae_passed = 0, bias_passed = 0, halo_passed = 0;
    for (const fs::path& photo : inputs) {
      const std::string stem = photo.stem().string();
      const fs::path render = folder / (stem + ".png");
      const auto start = std::chrono::steady_clock::now();
      const std::size_t dots = render_png(photo, render);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const metrics::DarknessMap drawn = metrics::load_darkness(render);
      const metrics::ToneFigures f = metrics::tone_metric(metrics::load_darkness(photo), drawn);
      const double ratio = f.mae_near_edges / f.mae_elsewhere;
      const bool mae_ok = f.mae <= kMaxMae;
      const bool bias_ok = std::abs(f.bias) <= kMaxBias;
      const bool halo_ok = !(ratio > kMaxNearToElsewhere);  // NaN (no edges) has no halo
      passed += mae_ok && bias_ok && halo_ok;
      mae_passed += mae_ok;
      bias_passed += bias_ok;
      halo_passed += halo_ok;
      const std::string size = std::to_string(drawn.width) + "x" + std::to_string(drawn.height);
      std::printf("%-20s %11s %7zu %7.4f %+8.4f %7.4f %7.4f %6.2f  %-4s %-4s %-4s %6.2f\n",
                  photo.filename().string().c_str(), size.c_str(), dots, f.mae, f.bias,
                  f.mae_near_edges, f.mae_elsewhere, ratio, verdict(mae_ok), verdict(bias_ok),
                  verdict(halo_ok), seconds);
      std::fflush(stdout);
    }
    const std::size_t n = inputs.size();
    std::printf(
        "%d of %zu photos meet all three targets; MAE <= %.3f: %d of %zu, |bias| <= %.3f: %d of "
        "%zu, near <= %.2f x elsewhere: %d of %zu\n",
        passed, n, kMaxMae, mae_passed, n, kMaxBias, bias_passed, n, kMaxNearToElsewhere,
        halo_passed, n);
  }

  // The colour twin: each colour preset's mean DE2000 (metrics/color_metric.hpp), its
  // lightness through the tone metric, and how many dots lie over another ink's.
  for (const std::string& preset : color_presets) {
    const bool cmyk = preset == "cmyk";
    char delta_e_target[40] = "";
    if (cmyk)
      std::snprintf(delta_e_target, sizeof delta_e_target, "mean DE2000 <= %.1f, ", kMaxDeltaE);
    std::printf(
        "\ncolour, %s preset, %s, 300 dpi; targets: %soverlap <= %.0f%%, and the tone targets "
        "on the lightness\n",
        preset.c_str(), cmyk ? "default page" : "page fitted to the photo", delta_e_target,
        100 * kMaxOverlap);
    std::printf("%-14s %7s %7s %7s %7s %7s %7s %7s  %-4s %-4s %-4s %6s\n", "photo", "dots", "dE00",
                "p95", "overlap", "MAE", "bias", "ratio", "dE", "ovl", "tone", "s");
    int color_passed = 0;
    for (const char* name : kColorPhotos) {
      const fs::path photo = photos / name;
      const fs::path render = folder / (photo.stem().string() + "-" + preset + ".png");
      const auto start = std::chrono::steady_clock::now();
      const pipeline::RenderResult result = render_png(photo, render, preset, !cmyk);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const metrics::ColorFigures c = metrics::color_error(photo, render);
      const metrics::ToneFigures t =
          metrics::tone_metric(metrics::load_darkness(photo), metrics::load_darkness(render));
      const double ratio = t.mae_near_edges / t.mae_elsewhere;
      const double overlap = result.overlap.fraction();
      const bool de_ok = !cmyk || c.mean_delta_e <= kMaxDeltaE, overlap_ok = overlap <= kMaxOverlap;
      const bool tone_ok =
          t.mae <= kMaxMae && std::abs(t.bias) <= kMaxBias && !(ratio > kMaxNearToElsewhere);
      color_passed += de_ok && overlap_ok && tone_ok;
      std::printf("%-14s %7zu %7.2f %7.2f %6.1f%% %7.4f %+7.4f %7.2f  %-4s %-4s %-4s %6.2f\n", name,
                  result.drawing.dots.size(), c.mean_delta_e, c.p95_delta_e, 100 * overlap, t.mae,
                  t.bias, ratio, cmyk ? verdict(de_ok) : "-", verdict(overlap_ok), verdict(tone_ok),
                  seconds);
      std::fflush(stdout);
    }
    std::printf("%d of %zu colour photos meet all their targets with %s\n", color_passed,
                std::size(kColorPhotos), preset.c_str());
  }
  if (keep.empty()) {
    std::error_code ec;
    fs::remove_all(folder, ec);
  }
  return 0;
}
