// Figures for `stipple render` (issues 4 and 18): wall time per stage (load, field, sample,
// sift, edges, write) and in total, best of N, for
//   jpeg512  a 512 x 512 JPEG (camera.png as JPEG quality 90) to PNG + SVG + PDF,
//   camera   camera.png (512 x 512) to PNG + SVG + PDF,
//   a4       a 4000 x 3000 JPEG (rocket.jpg upscaled, quality 90) to A4 landscape at 300 dpi,
//   a3       a 24-megapixel JPEG (6000 x 4000) to A3 landscape at 300 dpi,
//   poster   a 24-megapixel JPEG (4000 x 6000) to an A0 page (841 x 1189 mm) at 600 dpi with
//            a 0.4 mm spacing, in a child process whose peak resident memory (ru_maxrss) is
//            reported with its dot count,
// then the tone error on camera.png and astronaut.png (tone) and pen travel in Hilbert order
// against random order (travel). `bench_render [CASE...] [--runs N]` runs the named cases (all
// by default), N runs each (default 5; the poster once).
// Renders as `stipple render` does, in this process: the style (default preset plus the flags'
// keys) -> pipeline::render_photo -> renderer::write_outputs, with the command's heap policy.
// The times are those of the work, without the process's start. The inputs are made at bench
// time with oiiotool (openimageio-tools) in the temporary folder.

#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <string>
#include <string_view>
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

extern char** environ;

namespace fs = std::filesystem;
using namespace stipple;

namespace {

struct Render {
  pipeline::RenderResult result;
  double seconds = 0;   // style, render and writing
  std::string summary;  // what `stipple render -v` prints
};

// `stipple render PHOTO -o ...` with `keys` as the flags' style assignments (the command's
// precedence: preset < keys), and --paper-tone when !match_tone.
Render render(const fs::path& photo, const std::vector<fs::path>& outputs,
              const std::vector<std::string>& keys, bool match_tone = true,
              double max_points = 5e6) {
  Render r;
  const auto start = std::chrono::steady_clock::now();
  styles::Style style = styles::load_style(styles::default_style_name);
  styles::apply_overrides(style, keys);
  pipeline::RenderSettings base;
  base.match_tone = match_tone;
  base.max_points = max_points;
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
      "%zu dots (%s), %zu edge strokes, %.0f x %.0f mm, style %s, %.3f s\n"
      "  image %d x %d px, rmin %.3g px; stages (s): load %.3f, field %.3f, sample "
      "%.3f, sift %.3f, edges %.3f, write %.3f\n",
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

std::string quoted(const fs::path& p) {
  return "'" + p.string() + "'";
}

// `target`, made once by `oiiotool SOURCE ARGS -o TARGET`; exits when oiiotool fails.
fs::path made_with_oiiotool(const fs::path& source, const std::string& args,
                            const fs::path& target) {
  if (!fs::exists(target)) {
    const fs::path partial =
        fs::path(target).replace_filename("partial-" + target.filename().string());
    const std::string make = "oiiotool " + quoted(source) + " " + args + " -o " + quoted(partial);
    if (std::system(make.c_str()) != 0) {
      std::fprintf(stderr, "oiiotool failed: %s\n", make.c_str());
      std::exit(1);
    }
    fs::rename(partial, target);
  }
  return target;
}

// Renders `photo` `runs` times and prints the best run's total and stages, and the median.
void best_of(const char* title, int runs, const fs::path& photo,
             const std::vector<fs::path>& outputs, const std::vector<std::string>& keys) {
  std::vector<double> times;
  std::string best_summary;
  for (int i = 0; i < runs; ++i) {
    const Render r = render(photo, outputs, keys);
    times.push_back(r.seconds);
    if (times.back() == *std::min_element(times.begin(), times.end())) best_summary = r.summary;
  }
  std::sort(times.begin(), times.end());
  std::printf("%s: %.3f s (best of %d; median %.3f s)\n  %s", title, times.front(), runs,
              times[times.size() / 2], best_summary.c_str());
  std::fflush(stdout);
}

const std::vector<std::string> kPosterKeys = {"page.width=841",      "page.height=1189",
                                              "page.unit=mm",        "page.dpi=600",
                                              "density.spacing=0.4", "density.unit=mm"};

// The poster, in this process (the child of run_poster).
int poster_child(const fs::path& photo, const fs::path& tmp) {
  const Render r =
      render(photo, {tmp / "a0.png", tmp / "a0.svg", tmp / "a0.pdf"}, kPosterKeys, true, 2e7);
  std::printf("%s", r.summary.c_str());
  for (const char* name : {"a0.png", "a0.svg", "a0.pdf"})
    std::printf("  %s: %.1f MB\n", name, double(fs::file_size(tmp / name)) / 1e6);
  for (const char* name : {"a0.png", "a0.svg", "a0.pdf"}) fs::remove(tmp / name);
  return 0;
}

// The poster in a child process (this program again), whose peak resident set the parent
// reads from wait4: the figure that a user's `stipple render` would reach.
void run_poster(const fs::path& photo, const fs::path& tmp) {
  std::printf(
      "24 MP (4000x6000) -> A0 (841 x 1189 mm) at 600 dpi, spacing 0.4 mm, "
      "PNG+SVG+PDF (child process):\n");
  std::fflush(stdout);
  std::string self = fs::read_symlink("/proc/self/exe").string();
  std::string flag = "--poster-child", photo_arg = photo.string(), tmp_arg = tmp.string();
  char* argv[] = {self.data(), flag.data(), photo_arg.data(), tmp_arg.data(), nullptr};
  const auto start = std::chrono::steady_clock::now();
  pid_t pid;
  if (posix_spawn(&pid, self.c_str(), nullptr, nullptr, argv, environ) != 0) {
    std::fprintf(stderr, "cannot start %s\n", self.c_str());
    std::exit(1);
  }
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "the poster's child process failed\n");
    std::exit(1);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("  peak memory (ru_maxrss) %.2f GB; process %.2f s wall, %.2f s user, %.2f s sys\n",
              double(usage.ru_maxrss) * 1024 / 1e9, seconds,
              double(usage.ru_utime.tv_sec) + 1e-6 * double(usage.ru_utime.tv_usec),
              double(usage.ru_stime.tv_sec) + 1e-6 * double(usage.ru_stime.tv_usec));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  app::use_fast_heap(256ul << 20);  // as stipple's main()
  // The bundled copies of the shared images (the same files), found from any checkout.
  const fs::path images = fs::path(STIPPLE_SOURCE_DIR) / "gallery" / "photos";
  const fs::path tmp = fs::temp_directory_path() / "stipple-bench-render";
  fs::create_directories(tmp);
  if (argc == 4 && std::string_view(argv[1]) == "--poster-child")
    return poster_child(argv[2], argv[3]);

  int runs = 5;
  std::vector<std::string> cases;
  for (int i = 1; i < argc; ++i) {
    if (std::string_view(argv[i]) == "--runs" && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else {
      cases.emplace_back(argv[i]);
    }
  }
  const auto wanted = [&](std::string_view name) {
    return cases.empty() || std::find(cases.begin(), cases.end(), name) != cases.end();
  };
  auto number = [](double v) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", v);
    return std::string(text);
  };
  const auto three = [&](const char* stem) {
    return std::vector<fs::path>{tmp / (std::string(stem) + ".png"),
                                 tmp / (std::string(stem) + ".svg"),
                                 tmp / (std::string(stem) + ".pdf")};
  };

  if (wanted("jpeg512")) {
    const fs::path jpeg = made_with_oiiotool(images / "camera.png", "--compression jpeg:90",
                                             tmp / "camera-512-q90.jpg");
    best_of("512x512 JPEG (camera.png, q90) -> PNG+SVG+PDF (default 200 mm, 300 dpi)", runs, jpeg,
            three("jpeg512"), {});
  }
  if (wanted("camera")) {
    best_of("512x512 camera.png -> PNG+SVG+PDF (default 200 mm, 300 dpi)", runs,
            images / "camera.png", three("camera"), {});
  }
  if (wanted("a4")) {
    const fs::path jpeg = made_with_oiiotool(
        images / "rocket.jpg", "--resize 4000x3000 --compression jpeg:90", tmp / "4000x3000.jpg");
    best_of("4000x3000 JPEG (rocket.jpg upscaled, q90) -> A4 landscape at 300 dpi, PNG+SVG+PDF",
            runs, jpeg, three("a4"),
            {"page.width=297", "page.height=210", "page.unit=mm", "page.dpi=300"});
  }
  if (wanted("a3")) {
    const fs::path jpeg = made_with_oiiotool(images / "hubble_deep_field.jpg", "--resize 6000x4000",
                                             tmp / "24mp.jpg");
    best_of("24 MP (6000x4000) -> A3 landscape at 300 dpi, PNG+SVG+PDF", std::min(runs, 3), jpeg,
            three("a3"), {"page.width=420", "page.height=297", "page.unit=mm", "page.dpi=300"});
  }
  if (wanted("poster")) {
    const fs::path jpeg = made_with_oiiotool(images / "rocket.jpg",
                                             "--rotate 90 --resize 4000x6000 --compression "
                                             "jpeg:90",
                                             tmp / "24mp-portrait.jpg");
    run_poster(jpeg, tmp);
  }

  // Tone error: render at the photo's own pixel grid, blur both (sigma 2 px), compare.
  std::vector<Sample> last_samples;  // the final dots of the last render (its points file)
  if (wanted("tone") || wanted("travel")) {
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
        std::printf("tone error %-14s%-14s %zu dots: %.3f\n", name, variant.flag,
                    last_samples.size(), error);
      }
    }
  }

  // Pen travel: Hilbert order against a random order of the same dots.
  if (wanted("travel")) {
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
  return 0;
}
