// Figures for `stipple render` (issue 4): end-to-end time of a 512 x 512 photo to PNG + SVG +
// PDF, a 24-megapixel photo to A3 at 300 dpi with stage times, the tone error on camera.png
// and astronaut.png, and pen travel in Hilbert order against random order.
// Runs the real binary (STIPPLE_BINARY); needs oiiotool (openimageio-tools) for the 24 MP input.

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

#include "stipple/renderer/pen_order.hpp"
#include "stipple/sampling/random.hpp"
#include "stipple/sizing/gray_image.hpp"

namespace fs = std::filesystem;
using namespace stipple;

namespace {

double run(const std::string& args, std::string* output = nullptr) {
  const auto start = std::chrono::steady_clock::now();
  const std::string command = std::string("'") + STIPPLE_BINARY + "' " + args + " 2>&1";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  std::string text;
  char buffer[4096];
  std::size_t n;
  while (pipe && (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) text.append(buffer, n);
  const int status = pipe ? ::pclose(pipe) : -1;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (status != 0) {
    std::fprintf(stderr, "failed: %s\n%s", command.c_str(), text.c_str());
    std::exit(1);
  }
  if (output) *output = text;
  return seconds;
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

std::vector<renderer::Dot> read_dots(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<renderer::Dot> dots;
  while (std::getline(in, line)) {
    renderer::Dot d;
    char c;
    std::istringstream ss(line);
    ss >> d.x >> c >> d.y >> c >> d.radius;
    dots.push_back(d);
  }
  return dots;
}

}  // namespace

int main() {
  const fs::path images = fs::path(STIPPLE_SHARED_DIR) / "images";
  const fs::path tmp = fs::temp_directory_path() / "stipple-bench-render";
  fs::create_directories(tmp);
  auto q = [](const fs::path& p) { return "'" + p.string() + "'"; };

  // 1. 512 x 512 to PNG + SVG + PDF, 5 runs: the best and the median (the machine is shared).
  {
    std::vector<double> times;
    std::string summary, best_summary;
    for (int i = 0; i < 5; ++i) {
      times.push_back(run("render " + q(images / "camera.png") + " -o " + q(tmp / "cam.png") +
                              " -o " + q(tmp / "cam.svg") + " -o " + q(tmp / "cam.pdf") + " -v",
                          &summary));
      if (times.back() == *std::min_element(times.begin(), times.end())) best_summary = summary;
    }
    std::sort(times.begin(), times.end());
    std::printf(
        "512x512 camera.png -> PNG+SVG+PDF (default 200 mm, 300 dpi): %.3f s wall "
        "(best of 5; median %.3f s)\n  %s",
        times.front(), times[times.size() / 2], best_summary.c_str());
  }

  // 2. Tone error: render at the photo's own pixel grid, blur both (sigma 2 px), compare.
  for (const char* name : {"camera.png", "astronaut.png"}) {
    const auto photo = sizing::load_gray_image(images / name);
    const std::string size =
        std::to_string(photo.width) + "x" + std::to_string(photo.height) + "px";
    for (const char* variant : {"", " --no-edges", " --paper-tone"}) {
      std::string summary;
      run("render " + q(images / name) + " -o " + q(tmp / "tone.png") + " --points " +
              q(tmp / "tone.csv") + " --size " + size + " --dpi 300 -q" + variant,
          &summary);
      const auto render = sizing::load_gray_image(tmp / "tone.png");
      const auto a = gaussian_blur(darkness(photo), photo.width, photo.height, 2.0);
      const auto b = gaussian_blur(darkness(render), render.width, render.height, 2.0);
      double error = 0;
      for (std::size_t i = 0; i < a.size(); ++i) error += std::abs(a[i] - b[i]);
      error /= double(a.size());
      std::printf("tone error %-14s%-14s %zu dots: %.3f\n", name, *variant ? variant : " default",
                  read_dots(tmp / "tone.csv").size(), error);
    }
  }

  // 3. Pen travel: Hilbert order against a random order of the same dots.
  {
    const auto dots = read_dots(tmp / "tone.csv");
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
    std::string summary;
    const double seconds =
        run("render " + q(big) + " -o " + q(tmp / "a3.png") + " -o " + q(tmp / "a3.svg") + " -o " +
                q(tmp / "a3.pdf") + " --size 420x297mm --dpi 300 -v",
            &summary);
    std::printf("24 MP (6000x4000) -> A3 landscape at 300 dpi, PNG+SVG+PDF: %.2f s wall\n  %s",
                seconds, summary.c_str());
  }
  return 0;
}
