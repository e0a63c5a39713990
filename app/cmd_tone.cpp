// stipple tone: how faithfully a render reproduces its photo's tone (the metric of issue 15,
// defined in stipple/metrics/tone_metric.hpp) or, with --color, its colours (the DE2000 error
// of issue 16, stipple/metrics/color_metric.hpp), as readable lines or JSON.

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "command.hpp"
#include "stipple/metrics/color_metric.hpp"
#include "stipple/metrics/tone_metric.hpp"

namespace stipple::app {
namespace {

struct ToneArgs {
  std::string photo;
  std::string render;
  bool json = false;
  bool color = false;
};

std::string json_string(const std::string& text) {
  std::string quoted = "\"";
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      quoted += '\\';
      quoted += c;
    } else if (u < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", unsigned(u));
      quoted += escaped;
    } else {
      quoted += c;
    }
  }
  return quoted + "\"";
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

/// Four decimals, or "n/a" for the mean of an empty set (NaN) or an infinite ratio.
std::string figure(double v, bool sign = false) {
  if (!std::isfinite(v)) return "n/a";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, sign ? "%+.4f" : "%.4f", v);
  return buffer;
}

int run_color(const ToneArgs& args) {
  metrics::ColorFigures f;
  try {
    f = metrics::color_error(args.photo, args.render);
  } catch (const metrics::ToneError& e) {
    throw CommandError(exit_input, e.what());
  }
  if (args.json) {
    std::printf(
        "{\n  \"photo\": %s,\n  \"render\": %s,\n  \"width\": %d,\n  \"height\": %d,\n"
        "  \"mean_delta_e\": %s,\n  \"p95_delta_e\": %s,\n  \"mean_abs_delta_l\": %s,\n"
        "  \"lightness_bias\": %s\n}\n",
        json_string(args.photo).c_str(), json_string(args.render).c_str(), f.width, f.height,
        json_number(f.mean_delta_e).c_str(), json_number(f.p95_delta_e).c_str(),
        json_number(f.mean_abs_delta_l).c_str(), json_number(f.lightness_bias).c_str());
    return exit_ok;
  }
  std::printf("dE2000 mean %s  p95 %s  |dL*| %s  L* bias %s\n", figure(f.mean_delta_e).c_str(),
              figure(f.p95_delta_e).c_str(), figure(f.mean_abs_delta_l).c_str(),
              figure(f.lightness_bias, true).c_str());
  std::printf("on %d x %d photo pixels\n", f.width, f.height);
  return exit_ok;
}

int run_tone(const ToneArgs& args) {
  if (args.color) return run_color(args);
  metrics::ToneFigures f;
  try {
    f = metrics::tone_metric(args.photo, args.render);
  } catch (const metrics::ToneError& e) {
    throw CommandError(exit_input, e.what());
  }
  // Not finite when a set is empty or nothing differs elsewhere: n/a in text, null in JSON.
  const double ratio = f.mae_near_edges / f.mae_elsewhere;
  if (args.json) {
    std::printf(
        "{\n  \"photo\": %s,\n  \"render\": %s,\n  \"width\": %d,\n  \"height\": %d,\n"
        "  \"mae\": %s,\n  \"bias\": %s,\n  \"mae_near_edges\": %s,\n  \"mae_elsewhere\": %s,\n"
        "  \"near_to_elsewhere\": %s,\n  \"near_pixels\": %zu,\n  \"far_pixels\": %zu\n}\n",
        json_string(args.photo).c_str(), json_string(args.render).c_str(), f.width, f.height,
        json_number(f.mae).c_str(), json_number(f.bias).c_str(),
        json_number(f.mae_near_edges).c_str(), json_number(f.mae_elsewhere).c_str(),
        json_number(ratio).c_str(), f.near_pixels, f.far_pixels);
    return exit_ok;
  }
  std::printf("MAE %s  bias %s  near edges %s  elsewhere %s\n", figure(f.mae).c_str(),
              figure(f.bias, true).c_str(), figure(f.mae_near_edges).c_str(),
              figure(f.mae_elsewhere).c_str());
  std::printf("near/elsewhere %s  on %d x %d photo pixels: %zu near edges, %zu elsewhere\n",
              figure(ratio).c_str(), f.width, f.height, f.near_pixels, f.far_pixels);
  return exit_ok;
}

const CommandRegistration registration{Command{
    "tone",
    "How faithfully a render reproduces a photo's tone (blurred darkness) or colours (--color)", 65,
    [](CLI::App& sub) -> CommandRun {
      auto args = std::make_shared<ToneArgs>();
      sub.add_option("photo", args->photo, "The photo the render was made from")->required();
      sub.add_option("render", args->render, "The render (PNG or any raster format)")->required();
      sub.add_flag("--json", args->json, "Print one JSON object instead of two lines");
      sub.add_flag("--color", args->color,
                   "Measure colour instead: the mean and 95th percentile of CIE DE2000, the mean "
                   "|dL*| and the L* bias (> 0: the render is too light)");
      sub.footer(
          "Darkness is 1 - the BT.601 luma of the sRGB values (over white where there is alpha). "
          "The render is resized to the photo's pixels by area averaging, both are blurred by a "
          "Gaussian of sigma 2 photo pixels, and the error is render - photo: a positive bias "
          "means the render is too dark. 'Near edges' is within 6 px (city-block) of the "
          "photo's 5% strongest Sobel gradients; 'elsewhere' is the rest. With --color, both "
          "images go to CIELAB (sRGB, D65) after the same resize, L*, a* and b* are blurred "
          "alike, and the error is DE2000 per photo pixel.");
      return [args] { return run_tone(*args); };
    }}};

}  // namespace
}  // namespace stipple::app
