// Figures for `stipple render` (issue 4): end-to-end time of a 512 x 512 photo to PNG + SVG +
// PDF, a 24-megapixel photo to A3 at 300 dpi with stage times, the tone error on camera.png
// and astronaut.png, and pen travel in Hilbert order against random order.
// Renders as `stipple render` does, in this process: the style (paper preset plus the flags'
// keys) -> pipeline::render_photo -> renderer::write_outputs, with the command's heap policy.
// The times are those of the work, without the process's start. Needs oiiotool
// (openimageio-tools) for the 24 MP input.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include "memory_policy.hpp"
#include "stipple/pipeline/render_photo.hpp"
#include "stipple/pipeline/style_settings.hpp"
#include "stipple/renderer/outputs.hpp"
#include "stipple/renderer/pen_order.hpp"
#include "stipple/sampling/random.hpp"
#include "stipple/sizing/gray_image.hpp"
#include "stipple/styles/load.hpp"

namespace fs = std::filesystem;
using namespace stipple;

namespace {

struct Render {
  pipeline::RenderResult result;
  double seconds = 0;   // style, render and writing
  std::string summary;  // what `stipple render -v` prints
};

// `stipple render PHOTO -o ... --style paper` with `keys` as the flags' style assignments (the
// command's precedence: preset < keys), and --paper-tone when !match_tone.
Render render(const fs::path& photo, const std::vector<fs::path>& outputs,
              const std::vector<std::string>& keys, bool match_tone = true) {
  Render r;
  const auto start = std::chrono::steady_clock::now();
  styles::Style style = styles::load_style(styles::default_style_name);
  styles::apply_overrides(style, keys);
  pipeline::RenderSettings base;
  base.match_tone = match_tone;
  const pipeline::RenderSettings settings = pipeline::settings_from_style(style, base);
  r.result = pipeline::render_photo(photo, settings);
  const auto write_start = std::chrono::steady_clock::now();
  renderer::write_outputs(
      r.result.drawing, r.result.page, r.result.outputs(), outputs,
      std::max<std::size_t>(
          1, tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
  const auto end = std::chrono::steady_clock::now();
  r.result.times.write = std::chrono::duration<double>(end - write_start).count();
  r.seconds = std::chrono::duration<double>(end - start).count();

  const pipeline::RenderResult& x = r.result;
  const pipeline::StageTimes& t = x.times;
  const double sifted = x.sampled ? 100.0 * (1.0 - double(x.samples.size()) / x.sampled) : 0.0;
  char text[600];
  std::snprintf(
      text, sizeof text,
      "%zu dots (%s), %zu edge strokes, %.0f x %.0f mm, style %s, %.2f s\n"
      "image %d x %d px, rmin %.3g px; stages (s): load %.3f, field %.3f, sample "
      "%.3f, sift %.3f, edges+order %.3f, write %.3f\n",
      x.drawing.dots.size(),
      settings.style.sampling.sift ? ("sifted " + std::to_string(int(std::lround(sifted))) +
                                      "% from " + std::to_string(x.sampled))
                                         .c_str()
                                   : "not sifted",
      x.drawing.strokes.size(), x.page.width_mm, x.page.height_mm, style.name.c_str(), r.seconds,
      x.image_width, x.image_height, x.rmin, t.load, t.field, t.sample, t.sift, t.edges, t.write);
  r.summary = text;
  return r;
}

std::vector<renderer::Dot> dots_of(const std::vector<Sample>& samples) {
  std::vector<renderer::Dot> dots;
  dots.reserve(samples.size());
  for (const Sample& s : samples) dots.push_back({s.x, s.y, s.r});
  return dots;
}

// Darkness 1 - v of the sRGB-encoded gray values (what the eye and the photo's pixels say).
std::vector<float> darkness(const sizing::GrayImage& image) {
  std::vector<float> d(image.values.size());
  for (std::size_t i = 0; i < d.size(); ++i)
    d[i] = float(1.0 - sizing::linear_to_srgb(image.values[i]));
  return d;
}

std::vector<float> gaussian_blur(const std::vector<float>& v, int w, int h, double sigma) {
  const int radius = int(std::ceil(3 * sigma));
  std::vector<double> k(2 * radius + 1);
  for (int i = -radius; i <= radius; ++i) k[i + radius] = std::exp(-0.5 * i * i / (sigma * sigma));
  const double sum = std::accumulate(k.begin(), k.end(), 0.0);
  for (double& x : k) x /= sum;
  auto clampi = [](int x, int n) { return x < 0 ? 0 : (x >= n ? n - 1 : x); };
  std::vector<float> tmp(v.size()), out(v.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double s = 0;
      for (int i = -radius; i <= radius; ++i) s += k[i + radius] * v[y * w + clampi(x + i, w)];
      tmp[y * w + x] = float(s);
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double s = 0;
      for (int i = -radius; i <= radius; ++i) s += k[i + radius] * tmp[clampi(y + i, h) * w + x];
      out[y * w + x] = float(s);
    }
  return out;
}

}  // namespace

int main() {
  app::use_fast_heap(256ul << 20);  // as stipple's main()
  // The bundled copies of the shared images (the same files), found from any checkout.
  const fs::path images = fs::path(STIPPLE_SOURCE_DIR) / "gallery" / "photos";
  const fs::path tmp = fs::temp_directory_path() / "stipple-bench-render";
  fs::create_directories(tmp);
  auto q = [](const fs::path& p) { return "'" + p.string() + "'"; };
  auto number = [](double v) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", v);
    return std::string(text);
  };

  // 1. 512 x 512 to PNG + SVG + PDF, 5 runs: the best and the median (the machine is shared).
  {
    std::vector<double> times;
    std::string summary, best_summary;
    for (int i = 0; i < 5; ++i) {
      const Render r =
          render(images / "camera.png", {tmp / "cam.png", tmp / "cam.svg", tmp / "cam.pdf"}, {});
      times.push_back(r.seconds);
      summary = r.summary;
      if (times.back() == *std::min_element(times.begin(), times.end())) best_summary = summary;
    }
    std::sort(times.begin(), times.end());
    std::printf(
        "512x512 camera.png -> PNG+SVG+PDF (default 200 mm, 300 dpi): %.3f s "
        "(best of 5; median %.3f s)\n  %s",
        times.front(), times[times.size() / 2], best_summary.c_str());
  }

  // 2. Tone error: render at the photo's own pixel grid, blur both (sigma 2 px), compare.
  std::vector<Sample> last_samples;  // the final dots of the last render (its points file)
  for (const char* name : {"camera.png", "astronaut.png"}) {
    const auto photo = sizing::load_gray_image(images / name);
    // --size WxHpx --dpi 300
    const std::vector<std::string> size = {"page.width=" + number(photo.width),
                                           "page.height=" + number(photo.height), "page.unit=px",
                                           "page.dpi=300"};
    struct Variant {
      const char* flag;
      bool edges, match_tone;
    };
    for (const Variant& variant :
         {Variant{" default", true, true}, Variant{" --no-edges", false, true},
          Variant{" --paper-tone", true, false}}) {
      std::vector<std::string> keys = size;
      if (!variant.edges) keys.push_back("edges.enabled=false");
      const Render r = render(images / name, {tmp / "tone.png"}, keys, variant.match_tone);
      last_samples = r.result.samples;
      const auto drawn = sizing::load_gray_image(tmp / "tone.png");
      const auto a = gaussian_blur(darkness(photo), photo.width, photo.height, 2.0);
      const auto b = gaussian_blur(darkness(drawn), drawn.width, drawn.height, 2.0);
      double error = 0;
      for (std::size_t i = 0; i < a.size(); ++i) error += std::abs(a[i] - b[i]);
      error /= double(a.size());
      std::printf("tone error %-14s%-14s %zu dots: %.3f\n", name, variant.flag, last_samples.size(),
                  error);
    }
  }

  // 3. Pen travel: Hilbert order against a random order of the same dots.
  {
    const auto dots = dots_of(last_samples);
    const auto hilbert = renderer::hilbert_order(dots, 512, 512);
    std::vector<std::size_t> random(dots.size());
    std::iota(random.begin(), random.end(), 0);
    Rng rng(1);
    for (std::size_t i = random.size(); i > 1; --i) std::swap(random[i - 1], random[rng.below(i)]);
    const double h = renderer::travel_length(dots, hilbert);
    const double r = renderer::travel_length(dots, random);
    std::printf("pen travel, %zu dots: Hilbert %.0f px, random %.0f px (%.1fx shorter)\n",
                dots.size(), h, r, r / h);
  }

  // 4. A 24-megapixel photo to A3 at 300 dpi.
  {
    const fs::path big = tmp / "24mp.jpg";
    if (!fs::exists(big)) {
      const std::string make =
          "oiiotool " + q(images / "hubble_deep_field.jpg") + " --resize 6000x4000 -o " + q(big);
      if (std::system(make.c_str()) != 0) {
        std::fprintf(stderr, "oiiotool failed\n");
        return 1;
      }
    }
    const Render r = render(big, {tmp / "a3.png", tmp / "a3.svg", tmp / "a3.pdf"},
                            {"page.width=420", "page.height=297", "page.unit=mm", "page.dpi=300"});
    std::printf("24 MP (6000x4000) -> A3 landscape at 300 dpi, PNG+SVG+PDF: %.2f s\n  %s",
                r.seconds, r.summary.c_str());
  }
  return 0;
}
