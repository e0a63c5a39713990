// The tone metric (issue 15, stipple/metrics/tone_metric.hpp) of every bundled photo
// (gallery/photos) rendered with the default preset at 300 dpi on its default page (the long
// side 200 mm), against the targets: MAE <= 0.040, |bias| <= 0.015 and MAE near edges
// <= 1.25 x MAE elsewhere (no halos).
//
// The renders run the real binary (STIPPLE_BINARY) for now; this switches to the render
// pipeline library's call once that library exists, with the same photos, preset and page.
//
// bench_tone [--keep FOLDER]: FOLDER keeps the renders (default: a temporary folder, removed).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "stipple/metrics/tone_metric.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kMaxMae = 0.040;
constexpr double kMaxBias = 0.015;
constexpr double kMaxNearToElsewhere = 1.25;

// Appended rather than "'" + string, on which GCC 12 warns falsely (-Wrestrict).
std::string q(const fs::path& path) {
  std::string quoted(1, '\'');
  quoted += path.string();
  quoted += '\'';
  return quoted;
}

/// Runs the stipple binary; exits the benchmark with its output if it fails.
void run_stipple(const std::string& args) {
  const std::string command = std::string("'") + STIPPLE_BINARY + "' " + args + " 2>&1";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  std::string text;
  char buffer[4096];
  std::size_t n;
  while (pipe && (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) text.append(buffer, n);
  const int status = pipe ? ::pclose(pipe) : -1;
  if (status != 0) {
    std::fprintf(stderr, "failed: %s\n%s", command.c_str(), text.c_str());
    std::exit(1);
  }
}

/// Rows of a points file after its header: the dots drawn.
std::size_t count_dots(const fs::path& points) {
  std::ifstream in(points);
  std::string line;
  std::size_t rows = 0;
  while (std::getline(in, line)) rows += !line.empty();
  return rows > 0 ? rows - 1 : 0;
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

}  // namespace

int main(int argc, char** argv) {
  fs::path keep;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--keep" && i + 1 < argc) {
      keep = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_tone [--keep FOLDER]\n");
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

  std::printf(
      "tone metric, default preset, default page, 300 dpi; targets: MAE <= %.3f, "
      "|bias| <= %.3f, near <= %.2f x elsewhere\n",
      kMaxMae, kMaxBias, kMaxNearToElsewhere);
  std::printf("%-20s %11s %7s %7s %8s %7s %7s %6s  %-4s %-4s %-4s %6s\n", "photo", "render px",
              "dots", "MAE", "bias", "near", "else", "ratio", "MAE", "bias", "halo", "s");
  int passed = 0;
  for (const fs::path& photo : inputs) {
    const std::string stem = photo.stem().string();
    const fs::path render = folder / (stem + ".png");
    const fs::path points = folder / (stem + ".csv");
    const auto start = std::chrono::steady_clock::now();
    run_stipple("render " + q(photo) + " -o " + q(render) + " --points " + q(points) +
                " --dpi 300 -q");
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const stipple::metrics::DarknessMap drawn = stipple::metrics::load_darkness(render);
    const stipple::metrics::ToneFigures f =
        stipple::metrics::tone_metric(stipple::metrics::load_darkness(photo), drawn);
    const double ratio = f.mae_near_edges / f.mae_elsewhere;
    const bool mae_ok = f.mae <= kMaxMae;
    const bool bias_ok = std::abs(f.bias) <= kMaxBias;
    const bool halo_ok = !(ratio > kMaxNearToElsewhere);  // NaN (no edges) has no halo
    passed += mae_ok && bias_ok && halo_ok;
    const std::string size = std::to_string(drawn.width) + "x" + std::to_string(drawn.height);
    std::printf("%-20s %11s %7zu %7.4f %+8.4f %7.4f %7.4f %6.2f  %-4s %-4s %-4s %6.2f\n",
                photo.filename().string().c_str(), size.c_str(), count_dots(points), f.mae, f.bias,
                f.mae_near_edges, f.mae_elsewhere, ratio, verdict(mae_ok), verdict(bias_ok),
                verdict(halo_ok), seconds);
    std::fflush(stdout);
  }
  std::printf("%d of %zu photos meet all three targets\n", passed, inputs.size());
  if (keep.empty()) {
    std::error_code ec;
    fs::remove_all(folder, ec);
  }
  return 0;
}
