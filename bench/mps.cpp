// Figures of the maximal Poisson-disk sampler: interior density, speed against a Bridson
// sampler, peak bytes per point, and points per second from 100k to 4M points.
// The figures are for one thread; a last section shows the parallel wall time.
// Usage: bench_mps [--quick | --variable] (--variable: only the variable-radius sections)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>
#include <memory>
#include <vector>

#include <malloc.h>
#include <unistd.h>

#include <tbb/global_control.h>
#include <tbb/info.h>

#include "memory_counter.hpp"
#include "stipple/sampling/checks.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sampling/random.hpp"
#include "stipple/sizing/gray_image.hpp"

using namespace stipple;

namespace {

/// CPU seconds of this process: the benchmarks run on one thread, and on a shared machine the
/// CPU time is the steadier measure (on an idle one it equals the wall time).
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Bridson 2007: active list, k = 30 tries in the annulus [r, 2r] around an active point.
/// Not maximal (it leaves holes); the usual fast sampler to beat.
std::vector<Sample> bridson(Domain d, double r, std::uint64_t seed, int tries = 30) {
  Rng rng(seed);
  const double cell = r / std::sqrt(2.0);
  const int nx = int(std::ceil(d.width / cell)), ny = int(std::ceil(d.height / cell));
  std::vector<std::int32_t> grid(std::size_t(nx) * ny, -1);
  std::vector<Sample> samples;
  std::vector<std::uint32_t> active;
  auto add = [&](double x, double y) {
    grid[std::size_t(int(y / cell)) * nx + int(x / cell)] = std::int32_t(samples.size());
    active.push_back(std::uint32_t(samples.size()));
    samples.push_back({x, y, r});
  };
  auto fits = [&](double x, double y) {
    if (x < 0 || y < 0 || x >= d.width || y >= d.height) return false;
    const int i = int(x / cell), j = int(y / cell);
    for (int jj = std::max(0, j - 2); jj <= std::min(ny - 1, j + 2); ++jj) {
      for (int ii = std::max(0, i - 2); ii <= std::min(nx - 1, i + 2); ++ii) {
        const std::int32_t k = grid[std::size_t(jj) * nx + ii];
        if (k < 0) continue;
        const double dx = samples[k].x - x, dy = samples[k].y - y;
        if (dx * dx + dy * dy < r * r) return false;
      }
    }
    return true;
  };
  add(rng.uniform() * d.width, rng.uniform() * d.height);
  while (!active.empty()) {
    const std::size_t a = rng.below(active.size());
    const Sample s = samples[active[a]];
    bool found = false;
    for (int t = 0; t < tries && !found; ++t) {
      const double angle = 2 * M_PI * rng.uniform();
      const double radius = r * std::sqrt(1 + 3 * rng.uniform());  // uniform in the annulus
      const double x = s.x + radius * std::cos(angle), y = s.y + radius * std::sin(angle);
      if (fits(x, y)) {
        add(x, y);
        found = true;
      }
    }
    if (!found) {
      active[a] = active.back();
      active.pop_back();
    }
  }
  return samples;
}

struct Run {
  std::size_t points;
  double seconds;  // CPU
  double wall;
  double bytes_per_point;
};

Run run_mps(const SizingField& field, std::uint64_t seed) {
  MpsOptions options;
  options.seed = seed;
  const std::size_t baseline = bench::reset_peak();
  const double w0 = now_seconds(), t0 = cpu_seconds();
  const auto samples = maximal_poisson_disk_sample(field, options);
  const double t1 = cpu_seconds(), w1 = now_seconds();
  const double peak = double(bench::peak_bytes.load() - baseline);
  return {samples.size(), t1 - t0, w1 - w0, peak / double(samples.size())};
}

/// run_mps in a new process (this program again, with --run), as `stipple sample` runs: the
/// memory is fresh, so every size pays for its page faults. (In one process, glibc reuses a
/// small run's freed arrays for the next run but unmaps arrays of more than 32 MiB, so small
/// sizes would run warm and large ones cold; a fork would copy-on-write the parent's heap.)
Run run_mps_fresh(const SizingField& field, std::uint64_t seed) {
  const Domain d = field.domain();
  char command[256];
  std::snprintf(command, sizeof command, "/proc/%d/exe --run %.17g %.17g %llu", int(getpid()),
                d.width, d.height, static_cast<unsigned long long>(seed));
  FILE* pipe = popen(command, "r");
  Run r{};
  const bool ok = pipe && std::fscanf(pipe, "%zu %lf %lf %lf", &r.points, &r.seconds, &r.wall,
                                      &r.bytes_per_point) == 4;
  if (pipe) pclose(pipe);
  if (!ok) {
    std::fprintf(stderr, "bench_mps: the run in a new process failed: %s\n", command);
    std::exit(1);
  }
  return r;
}

/// The fastest of `runs` runs (other seeds), as benchmarks usually report.
Run best_of(const SizingField& field, std::uint64_t seed, int runs, bool fresh) {
  const auto run = fresh ? run_mps_fresh : run_mps;
  Run best = run(field, seed);
  for (int k = 1; k < runs; ++k) {
    const Run r = run(field, seed + std::uint64_t(k));
    if (r.points / r.seconds > best.points / best.seconds) best = r;
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const bool variable_only = argc > 1 && std::strcmp(argv[1], "--variable") == 0;
  if (argc == 5 && std::strcmp(argv[1], "--run") == 0) {  // one run, for run_mps_fresh
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    ConstantSizing field({std::atof(argv[2]), std::atof(argv[3])}, 1);
    const Run r = run_mps(field, std::strtoull(argv[4], nullptr, 10));
    std::printf("%zu %.17g %.17g %.17g\n", r.points, r.seconds, r.wall, r.bytes_per_point);
    return 0;
  }
  auto one_thread =
      std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, 1);
  // In this process every array comes from the heap and stays there once freed, so that
  // repeated runs are warm at every size (glibc would unmap arrays of more than 32 MiB, and
  // only large runs would pay for fresh pages again).
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());

  if (!variable_only) {
    std::printf("== interior density, r = 1 (paper MPS: 0.70; RSA saturation 0.697)\n");
    {
      const double side = quick ? 150 : 400, band = 5;
      ConstantSizing field({side, side}, 1);
      double sum = 0, sum2 = 0;
      const int seeds = quick ? 3 : 8;
      for (int seed = 1; seed <= seeds; ++seed) {
        MpsOptions options;
        options.seed = seed;
        std::size_t inside = 0;
        for (const Sample& s : maximal_poisson_disk_sample(field, options)) {
          inside += s.x >= band && s.y >= band && s.x < side - band && s.y < side - band;
        }
        const double density = double(inside) / ((side - 2 * band) * (side - 2 * band));
        sum += density, sum2 += density * density;
      }
      const double mean = sum / seeds;
      std::printf("density N r^2 / area (interior): %.4f +- %.4f over %d seeds of %gx%g\n", mean,
                  std::sqrt(std::max(0.0, sum2 / seeds - mean * mean)), seeds, side, side);
    }

    std::printf("\n== speed, r = 1 on 1000 x 1000, one thread\n");
    {
      const double side = quick ? 400 : 1000;
      ConstantSizing field({side, side}, 1);
      const Run mps = run_mps(field, 1);
      const double t0 = cpu_seconds();
      const auto b = bridson({side, side}, 1, 1);
      const double t1 = cpu_seconds();
      const auto coverage = uncovered_power_vertices(b, {side, side});
      std::printf(
          "mps:     %zu points in %.3f s CPU (%.3f s wall) = %.0f points/s, %.1f peak "
          "bytes/point\n",
          mps.points, mps.seconds, mps.wall, mps.points / mps.seconds, mps.bytes_per_point);
      std::printf(
          "bridson: %zu points in %.3f s CPU = %.0f points/s (30 tries, not maximal: %zu "
          "uncovered power vertices)\n",
          b.size(), t1 - t0, b.size() / (t1 - t0), coverage.uncovered);
      std::printf("ratio mps/bridson time: %.2f\n", mps.seconds / (t1 - t0));
    }

    std::printf(
        "\n== linearity, r = 1 (points/s should stay within 25%%; CPU time, best of 3 "
        "at each size, each run in a new process as the command line runs; in brackets "
        "the same in this one process, where every size reuses warm memory)\n");
    {
      std::vector<double> targets = {1e5, 1e6, 4e6};
      if (quick) targets = {1e5, 4e5};
      double first = 0, first_warm = 0;
      for (double n : targets) {
        const double side = std::sqrt(n / 0.70);
        ConstantSizing field({side, side}, 1);
        const Run run = best_of(field, 7, 3, true);
        const Run warm = best_of(field, 7, 3, false);
        const double rate = run.points / run.seconds, warm_rate = warm.points / warm.seconds;
        if (first == 0) first = rate, first_warm = warm_rate;
        std::printf(
            "%8zu points: %.3f s CPU (%.3f s wall), %.0f points/s (%.2f of the first), "
            "%.1f bytes/point  [%.0f points/s, %.2f of the first]\n",
            run.points, run.seconds, run.wall, rate, rate / first, run.bytes_per_point, warm_rate,
            warm_rate / first_warm);
      }
    }
  }
  std::printf("\n== variable radius: r = sqrt2 (1 + 9 g^2) on a synthetic 1024 x 1024 photo\n");
  {
    const int n = quick ? 512 : 1024;
    std::vector<float> radii(std::size_t(n) * n);
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        const double g = 0.5 + 0.5 * std::sin(x / 37.0) * std::cos(y / 23.0);
        radii[std::size_t(y) * n + x] = float(std::sqrt(2.0) * (1 + 9 * g * g));
      }
    }
    GridSizing field(n, n, 1, 1, radii);
    const Run run = run_mps(field, 3);
    std::printf("%zu points in %.3f s CPU (%.3f s wall) = %.0f points/s, %.1f peak bytes/point\n",
                run.points, run.seconds, run.wall, run.points / run.seconds, run.bytes_per_point);
  }
  std::printf(
      "\n== variable radius, photo: r = sqrt2 (1 + 5 g^2) (ratio 6) per pixel of "
      "camera.png upscaled for about %s points, one thread, best of 3\n",
      quick ? "250k" : "1M");
  {
    const auto photo =
        sizing::load_gray_image(std::string(STIPPLE_SOURCE_DIR) + "/gallery/photos/camera.png");
    const auto field_at = [&](int scale) {
      // Bilinear upscaling, so that the radius changes smoothly from pixel to pixel as in a
      // render of a large photo at rmin = one pixel's diagonal.
      const int w = photo.width * scale, h = photo.height * scale;
      std::vector<float> radii(std::size_t(w) * std::size_t(h));
      for (int y = 0; y < h; ++y) {
        const double fy = std::clamp((y + 0.5) / scale - 0.5, 0.0, photo.height - 1.0);
        const int y0 = std::min(int(fy), photo.height - 2);
        for (int x = 0; x < w; ++x) {
          const double fx = std::clamp((x + 0.5) / scale - 0.5, 0.0, photo.width - 1.0);
          const int x0 = std::min(int(fx), photo.width - 2);
          const double tx = fx - x0, ty = fy - y0;
          const double g = (1 - ty) * ((1 - tx) * photo.at(x0, y0) + tx * photo.at(x0 + 1, y0)) +
                           ty * ((1 - tx) * photo.at(x0, y0 + 1) + tx * photo.at(x0 + 1, y0 + 1));
          radii[std::size_t(y) * std::size_t(w) + std::size_t(x)] =
              float(std::sqrt(2.0) * (1 + 5 * g * g));
        }
      }
      return GridSizing(w, h, 1, 1, std::move(radii));
    };
    const double target = quick ? 2.5e5 : 1e6;
    const double at_one = estimate_sample_count(field_at(1));
    const int scale = std::max(1, int(std::lround(std::sqrt(target / at_one))));
    const GridSizing field = field_at(scale);
    const Run run = best_of(field, 5, 3, false);
    std::printf(
        "%d x %d px: %zu points in %.3f s CPU (%.3f s wall) = %.0f points/s, %.1f peak "
        "bytes/point\n",
        photo.width * scale, photo.height * scale, run.points, run.seconds, run.wall,
        run.points / run.seconds, run.bytes_per_point);
  }
  if (variable_only) return 0;
  std::printf("\n== threads: r = 1, wall time (the same points whatever the thread count)\n");
  {
    const double n = quick ? 4e5 : 4e6;
    const double side = std::sqrt(n / 0.70);
    ConstantSizing field({side, side}, 1);
    const Run one = run_mps(field, 7);
    one_thread.reset();
    const int threads = tbb::info::default_concurrency();
    const Run all = run_mps(field, 7);
    std::printf("%zu points: 1 thread %.3f s, %d threads %.3f s wall (%.2fx)\n", one.points,
                one.wall, threads, all.wall, one.wall / all.wall);
  }
  return 0;
}
