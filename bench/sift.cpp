// Figures of sifting (paper section 5): interior density before and after, the reduction on
// the paper's stippling field of camera.png, speed against MPS generation, linearity from
// 100k to 4M points, peak bytes per point, and the pair-order / placement table with spectra.
// Usage: bench_sift [density|camera|speed|table|threads]... [--quick]   (no section: all but
//        threads; threads: the block path's sift of a ~500k-dot photo field at 1 and 2 threads,
//        wall time, and whether 1, 2 and 8 threads give the same bytes: exit status 1 if not)
//        bench_sift digest DIR [FILTER]: hashes of the outputs of many configurations (all three
//        paths, every order and placement; FILTER: part of "name/oORDERpPLACEMENT"), inputs
//        cached in DIR so that a change of the sampler does not change them: run before and
//        after a change of sift to show byte-identical output.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <optional>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "memory_counter.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sampling/sift.hpp"
#if __has_include("stipple/sizing/stippling_sizing.hpp")
#include "stipple/sizing/gray_image.hpp"
#include "stipple/sizing/stippling_sizing.hpp"
#define STIPPLE_BENCH_HAS_SIZING 1
#endif

using namespace stipple;

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// CPU time of this thread: the machine the figures come from is shared and loaded, and both
// MPS and sifting run on the calling thread only, so their ratio is comparable across loads.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// CPU time of the whole process (every thread), user and system.
double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// N r^2 / area over the interior, `margin` away from the border (the border has its own
// density: voids there are cut by the rectangle).
double interior_density(const std::vector<Sample>& s, Domain d, double r, double margin) {
  std::size_t n = 0;
  for (const Sample& p : s) {
    n += p.x > margin && p.y > margin && p.x < d.width - margin && p.y < d.height - margin;
  }
  return double(n) * r * r / ((d.width - 2 * margin) * (d.height - 2 * margin));
}

void density(bool quick) {
  std::printf("== constant r: interior density N r^2 / area (margin 4r) ==\n");
  const double side = quick ? 150 : 400, r = 1;
  ConstantSizing field(Domain{side, side}, r);
  std::printf("%6s %9s %9s %9s %9s %9s\n", "seed", "N mps", "N sifted", "rho mps", "rho sift",
              "fewer");
  double sum_before = 0, sum_after = 0;
  const int seeds = 3;
  for (int seed = 1; seed <= seeds; ++seed) {
    MpsOptions mps;
    mps.seed = seed;
    const auto in = maximal_poisson_disk_sample(field, mps);
    SiftOptions options;
    options.seed = seed;
    const auto out = sift(in, field, options);
    const double b = interior_density(in, field.domain(), r, 4);
    const double a = interior_density(out, field.domain(), r, 4);
    sum_before += b;
    sum_after += a;
    std::printf("%6d %9zu %9zu %9.4f %9.4f %8.1f%%\n", seed, in.size(), out.size(), b, a,
                100 * (1 - a / b));
  }
  std::printf(
      "mean: rho %.4f -> %.4f, %.1f%% fewer interior points (paper: 0.70 -> 0.51, 27%%;"
      " limit 0.385)\n\n",
      sum_before / seeds, sum_after / seeds, 100 * (1 - sum_after / sum_before));
}

void camera() {
#if STIPPLE_BENCH_HAS_SIZING
  std::printf("== camera.png, r = sqrt(2) (1 + 9 g^2) (paper: 16%% fewer) ==\n");
  const std::string path = std::string(STIPPLE_SHARED_DIR) + "/images/camera.png";
  const sizing::GrayImage image = sizing::load_gray_image(path);
  const GridSizing field = sizing::stippling_sizing_field(image, std::sqrt(2.0), 9);
  double t0 = cpu_seconds();
  const auto in = maximal_poisson_disk_sample(field, {});
  const double t_mps = cpu_seconds() - t0;
  SiftStats stats;
  t0 = cpu_seconds();
  const auto out = sift(in, field, {}, &stats);
  const double t_sift = cpu_seconds() - t0;
  const char* method = stats.method == SiftMethod::grid     ? "grid"
                       : stats.method == SiftMethod::blocks ? "blocks"
                                                            : "triangulation";
  std::printf(
      "%dx%d px: %zu -> %zu points, %.1f%% fewer, %zu pairs tried, %zu passes, %zu redundant "
      "dropped; %s path; CPU s: MPS %.2f, sift %.2f; lists of N: %zu gathers, %zu overflowed "
      "(%.3f%%)\n\n",
      image.width, image.height, in.size(), out.size(),
      100.0 * (1 - double(out.size()) / double(in.size())), stats.pairs_tried, stats.passes,
      stats.hidden_dropped, method, t_mps, t_sift, stats.near_list_gathers,
      stats.near_list_overflows,
      100.0 * double(stats.near_list_overflows) /
          double(std::max<std::size_t>(1, stats.near_list_gathers)));
#else
  std::printf("== camera.png: skipped (stipple::sizing not built) ==\n\n");
#endif
}

void speed(bool quick) {
  // The machine the figures come from is shared: its speed moves by 10-25% within seconds,
  // which one run of each would put into the ratio. So each size is sampled and sifted in
  // turns, several times (the same input each time: the sampler is deterministic), and the
  // fastest of each is compared; the single turns' ratios are printed too. The first turn is
  // what one run of the program sees: its sampling is the slowest (the process's memory is
  // fresh: at 100k points 0.18 s against 0.14 s in later turns) while sifting, which reuses
  // the sampler's freed memory, is not; the best of the turns compares both warm.
  std::printf(
      "== speed (constant r = 1, one thread; times are this thread's CPU seconds, best "
      "of the turns) ==\n");
  std::printf("%9s %9s %9s %9s %12s %10s %10s %10s  %s\n", "N", "MPS s", "sift s", "sift/MPS",
              "sift pts/s", "us/point", "bytes/pt", "fewer", "turns: sift/MPS each");
  struct Size {
    double n;
    int turns;
  };
  const std::vector<Size> sizes = quick ? std::vector<Size>{{1e5, 2}, {4e5, 2}}
                                        : std::vector<Size>{{1e5, 5}, {1e6, 3}, {4e6, 2}};
  for (const Size& size : sizes) {
    const double side = std::sqrt(size.n / 0.7);
    ConstantSizing field(Domain{side, side}, 1);
    double best_mps = 1e300, best_sift = 1e300, bytes = 0;
    std::vector<double> ratios;
    std::size_t points = 0, kept = 0;
    SiftStats stats;
    for (int turn = 0; turn < size.turns; ++turn) {
      double t0 = cpu_seconds();
      auto in = maximal_poisson_disk_sample(field, {});
      const double t_mps = cpu_seconds() - t0;
      const std::size_t base = bench::reset_peak();
      t0 = cpu_seconds();
      const auto out = sift(in, field, {}, &stats);
      const double t_sift = cpu_seconds() - t0;
      // Peak while sifting, beyond the input already held, less the output that is returned.
      bytes = double(bench::peak_bytes.load() - base) / double(in.size());
      best_mps = std::min(best_mps, t_mps);
      best_sift = std::min(best_sift, t_sift);
      ratios.push_back(t_sift / t_mps);
      points = in.size();
      kept = out.size();
    }
    std::string turns;
    for (double r : ratios) {
      char text[16];
      std::snprintf(text, sizeof text, "%s%.2f", turns.empty() ? "" : " ", r);
      turns += text;
    }
    std::printf("%9zu %9.2f %9.2f %9.2f %12.0f %10.3f %10.0f %9.1f%%  %s\n", points, best_mps,
                best_sift, best_sift / best_mps, double(points) / best_sift,
                1e6 * best_sift / double(points), bytes,
                100.0 * (1 - double(kept) / double(points)), turns.c_str());
    std::printf(
        "%9s pairs tried %.2f per point, replaced %.1f%%, passes %zu\n", "",
        double(stats.pairs_tried) / double(points),
        100.0 * double(stats.pairs_replaced) / double(std::max<std::size_t>(1, stats.pairs_tried)),
        stats.passes);
    auto rate = [](std::size_t hits, std::size_t lookups) {
      return 100.0 * double(hits) / double(std::max<std::size_t>(1, lookups));
    };
    std::printf(
        "%9s private-corner cache: %.1f%% of %zu lookups hit; neighbour lists: %.1f%% of %zu\n", "",
        rate(stats.corner_cache_hits, stats.corner_cache_lookups), stats.corner_cache_lookups,
        rate(stats.neighbour_list_hits, stats.neighbour_list_lookups),
        stats.neighbour_list_lookups);
  }
  std::printf("\n");
}

// The periodogram P(f) = |sum exp(-2 pi i f.x)|^2 / N of the points in a window of side L,
// at f = k / L for integer k in [-K, K]^2, summarised: the low-frequency energy (mean P for
// 0 < |f| < 0.35 / r: blue noise has almost none), the radial peak, and the anisotropy (the
// spread of P over 36 angle sectors around the peak: rings or spikes of a regular pattern
// raise it; an isotropic spectrum has about 1/sqrt(samples per sector)).
struct Spectrum {
  double low = 0, peak_f = 0, peak = 0, anisotropy = 0, spike = 0;
};

Spectrum spectrum(const std::vector<Sample>& s, double x0, double y0, double L) {
  std::vector<Point2> pts;
  for (const Sample& p : s) {
    if (p.x >= x0 && p.y >= y0 && p.x < x0 + L && p.y < y0 + L) pts.push_back({p.x - x0, p.y - y0});
  }
  const int K = int(std::round(1.6 * L));  // up to 1.6 cycles per r (r = 1)
  const int M = 2 * K + 1;
  std::vector<std::complex<double>> sum(std::size_t(M) * (K + 1));  // ky >= 0 (P is symmetric)
  std::vector<std::complex<double>> ex(M), ey(K + 1);
  for (const Point2& p : pts) {
    const std::complex<double> wx = std::polar(1.0, -2 * M_PI * p.x / L);
    const std::complex<double> wy = std::polar(1.0, -2 * M_PI * p.y / L);
    ex[K] = 1;
    for (int k = 1; k <= K; ++k) {
      ex[K + k] = ex[K + k - 1] * wx;
      ex[K - k] = std::conj(ex[K + k]);
    }
    ey[0] = 1;
    for (int k = 1; k <= K; ++k) ey[k] = ey[k - 1] * wy;
    for (int ky = 0; ky <= K; ++ky) {
      std::complex<double>* row = &sum[std::size_t(ky) * M];
      for (int kx = 0; kx < M; ++kx) row[kx] += ex[kx] * ey[ky];
    }
  }
  const double n = double(pts.size());
  const int bins = K;
  std::vector<double> radial(bins, 0), count(bins, 0);
  auto power = [&](int kx, int ky) { return std::norm(sum[std::size_t(ky) * M + kx + K]) / n; };
  Spectrum out;
  double low_sum = 0, low_n = 0;
  for (int ky = 0; ky <= K; ++ky) {
    for (int kx = -K; kx <= K; ++kx) {
      if (ky == 0 && kx <= 0) continue;
      const double f = std::hypot(kx, ky) / L;
      const int b = int(std::hypot(kx, ky));
      if (b >= bins) continue;
      radial[b] += power(kx, ky);
      count[b] += 1;
      if (f < 0.35) {
        low_sum += power(kx, ky);
        low_n += 1;
      }
    }
  }
  out.low = low_sum / std::max(1.0, low_n);
  int best = 1;
  for (int b = 1; b < bins; ++b) {
    if (count[b] > 0 && radial[b] / count[b] > radial[best] / std::max(1.0, count[best])) best = b;
  }
  out.peak_f = best / L;
  out.peak = radial[best] / std::max(1.0, count[best]);
  // Anisotropy around the peak: sector means over the annulus |k| in [best - 3, best + 3].
  const int sectors = 36;
  std::vector<double> sec(sectors, 0), secn(sectors, 0);
  double ring_max = 0, ring_sum = 0, ring_n = 0;
  for (int ky = 0; ky <= K; ++ky) {
    for (int kx = -K; kx <= K; ++kx) {
      if (ky == 0 && kx <= 0) continue;
      const double k = std::hypot(kx, ky);
      if (k < best - 3 || k > best + 3) continue;
      const int a = std::min(sectors - 1, int(std::atan2(ky, kx) / M_PI * sectors));
      sec[a] += power(kx, ky);
      secn[a] += 1;
      ring_max = std::max(ring_max, power(kx, ky));
      ring_sum += power(kx, ky);
      ring_n += 1;
    }
  }
  double mean = 0, var = 0;
  for (int a = 0; a < sectors; ++a) mean += sec[a] / secn[a] / sectors;
  for (int a = 0; a < sectors; ++a) var += std::pow(sec[a] / secn[a] - mean, 2) / sectors;
  out.anisotropy = std::sqrt(var) / mean;
  out.spike = ring_max / (ring_sum / ring_n);
  return out;
}

void table(bool quick) {
  std::printf("== pair order x placement (constant r = 1, %s) ==\n",
              quick ? "80 x 80, 1 seed" : "200 x 200, 3 seeds");
  const double side = quick ? 80 : 200;
  const int seeds = quick ? 1 : 3;
  ConstantSizing field(Domain{side, side}, 1);
  const double L = quick ? 60 : 100, x0 = (side - L) / 2;
  std::printf("%-15s %-10s %8s %8s %9s %8s | %8s %7s %7s %7s %7s\n", "order", "placement", "rho",
              "fewer", "tried", "sift s", "low E", "peak f", "peak", "aniso", "spike");
  struct Row {
    const char* name;
    PairOrder order;
  };
  const Row orders[] = {{"random", PairOrder::random},
                        {"shortest_first", PairOrder::shortest_first},
                        {"sweep", PairOrder::sweep}};
  std::vector<std::vector<Sample>> inputs;
  double rho_in = 0;
  Spectrum s_in{};
  for (int seed = 1; seed <= seeds; ++seed) {
    MpsOptions mps;
    mps.seed = seed;
    inputs.push_back(maximal_poisson_disk_sample(field, mps));
    rho_in += interior_density(inputs.back(), field.domain(), 1, 4) / seeds;
    const Spectrum s = spectrum(inputs.back(), x0, x0, L);
    s_in.low += s.low / seeds;
    s_in.peak_f += s.peak_f / seeds;
    s_in.peak += s.peak / seeds;
    s_in.anisotropy += s.anisotropy / seeds;
    s_in.spike += s.spike / seeds;
  }
  std::printf("%-15s %-10s %8.4f %8s %9s %8s | %8.4f %7.3f %7.3f %7.3f %7.2f\n", "(MPS input)", "-",
              rho_in, "-", "-", "-", s_in.low, s_in.peak_f, s_in.peak, s_in.anisotropy, s_in.spike);
  for (const Row& row : orders) {
    for (Placement placement : {Placement::uniform, Placement::max_slack}) {
      double rho = 0, tried = 0, seconds = 0;
      Spectrum sp{};
      for (int seed = 1; seed <= seeds; ++seed) {
        SiftOptions options;
        options.seed = seed;
        options.order = row.order;
        options.placement = placement;
        SiftStats stats;
        const double t0 = now_seconds();
        const auto out = sift(inputs[seed - 1], field, options, &stats);
        seconds += (now_seconds() - t0) / seeds;
        rho += interior_density(out, field.domain(), 1, 4) / seeds;
        tried += double(stats.pairs_tried) / seeds;
        const Spectrum s = spectrum(out, x0, x0, L);
        sp.low += s.low / seeds;
        sp.peak_f += s.peak_f / seeds;
        sp.peak += s.peak / seeds;
        sp.anisotropy += s.anisotropy / seeds;
        sp.spike += s.spike / seeds;
      }
      std::printf("%-15s %-10s %8.4f %7.1f%% %9.0f %8.3f | %8.4f %7.3f %7.3f %7.3f %7.2f\n",
                  row.name, placement == Placement::uniform ? "uniform" : "max_slack", rho,
                  100 * (1 - rho / rho_in), tried, seconds, sp.low, sp.peak_f, sp.peak,
                  sp.anisotropy, sp.spike);
    }
  }
  std::printf(
      "(low E: mean periodogram for |f| < 0.35/r, white noise = 1; aniso: spread of the"
      " 36 sector means around the peak; spike: max / mean on that ring)\n\n");
}

// --- threads: the block path on one core and on two -----------------------------------------

#if STIPPLE_BENCH_HAS_SIZING
// camera.png scaled up `factor` times (bilinear): a photo's tones on a field of many dots.
sizing::GrayImage scaled_up(const sizing::GrayImage& image, double factor) {
  sizing::GrayImage out;
  out.width = int(std::lround(image.width * factor));
  out.height = int(std::lround(image.height * factor));
  out.values.resize(std::size_t(out.width) * std::size_t(out.height));
  for (int y = 0; y < out.height; ++y) {
    const double fy = std::clamp((y + 0.5) / factor - 0.5, 0.0, image.height - 1.0);
    const int y0 = std::min(int(fy), image.height - 2);
    const double ty = fy - y0;
    for (int x = 0; x < out.width; ++x) {
      const double fx = std::clamp((x + 0.5) / factor - 0.5, 0.0, image.width - 1.0);
      const int x0 = std::min(int(fx), image.width - 2);
      const double tx = fx - x0;
      const double top = (1 - tx) * image.at(x0, y0) + tx * image.at(x0 + 1, y0);
      const double bottom = (1 - tx) * image.at(x0, y0 + 1) + tx * image.at(x0 + 1, y0 + 1);
      out.values[std::size_t(y) * std::size_t(out.width) + std::size_t(x)] =
          float((1 - ty) * top + ty * bottom);
    }
  }
  return out;
}
#endif

// The block path's sift of a variable photo field with 1 and 2 threads, in turns (the machine
// is shared: the turns interleave the two, and the fastest of each counts), wall time. Every
// output is compared byte for byte with the first one-thread output, and once more at 8
// threads: false when any differs.
bool threads(bool quick) {
#if STIPPLE_BENCH_HAS_SIZING
  const double factor = quick ? 1.0 : 3.4;
  std::printf("== threads: block-path sift of camera.png x %.1f, r = sqrt(2) (1 + 9 g^2) ==\n",
              factor);
  const std::string path = std::string(STIPPLE_SHARED_DIR) + "/images/camera.png";
  const sizing::GrayImage image = scaled_up(sizing::load_gray_image(path), factor);
  const GridSizing field = sizing::stippling_sizing_field(image, std::sqrt(2.0), 9);
  const auto in = maximal_poisson_disk_sample(field, {});
  const int turns = quick ? 3 : 5;
  const std::size_t counts[] = {1, 2};
  double best[2] = {1e300, 1e300};
  std::vector<Sample> reference;
  SiftStats stats;
  bool identical = true;
  // The process's CPU seconds in the last run: against its wall time, how many cores it had
  // (the machine is shared: a 2-thread run with CPU = wall found the other core taken).
  double cpu = 0;
  // Each run in a task arena of n threads.
  auto run = [&](std::size_t n) {
    tbb::task_arena arena(static_cast<int>(n));
    const double c0 = process_cpu_seconds(), t0 = now_seconds();
    std::vector<Sample> out;
    arena.execute([&] { out = sift(in, field, {}, &stats); });
    const double t = now_seconds() - t0;
    cpu = process_cpu_seconds() - c0;
    if (reference.empty()) {
      reference = out;
    } else if (out.size() != reference.size() ||
               std::memcmp(out.data(), reference.data(), out.size() * sizeof(Sample)) != 0) {
      identical = false;
      std::printf("  %zu threads: output differs (%zu points, first run %zu)\n", n, out.size(),
                  reference.size());
    }
    return t;
  };
  for (int turn = 0; turn < turns; ++turn) {
    std::printf("  turn %d:", turn + 1);
    for (int k = 0; k < 2; ++k) {
      const double t = run(counts[k]);
      best[k] = std::min(best[k], t);
      std::printf(" %zu thread%s %.3f s (CPU %.3f s)", counts[k], counts[k] == 1 ? "" : "s", t,
                  cpu);
    }
    std::printf("\n");
  }
  run(8);
  const char* method = stats.method == SiftMethod::blocks ? "blocks" : "not the block path";
  std::printf(
      "%dx%d px, %zu -> %zu points (%s, %zu regions, %zu passes): 1 thread %.3f s (%.0f pts/s),"
      " 2 threads %.3f s (%.0f pts/s), 1/2 = %.2fx; 1, 2, 8 threads byte-identical: %s\n\n",
      image.width, image.height, in.size(), reference.size(), method, stats.regions, stats.passes,
      best[0], double(in.size()) / best[0], best[1], double(in.size()) / best[1], best[0] / best[1],
      identical ? "yes" : "NO");
  if (!identical) std::fprintf(stderr, "bench_sift threads: outputs differ across threads\n");
  return identical && stats.method == SiftMethod::blocks;
#else
  (void)quick;
  std::printf("== threads: skipped (stipple::sizing not built) ==\n\n");
  return true;
#endif
}

// --- digest: FNV-1a of the outputs, inputs cached in a directory ----------------------------

std::uint64_t fnv(const std::vector<Sample>& s) {
  std::uint64_t h = 1469598103934665603ull;
  const auto* bytes = reinterpret_cast<const unsigned char*>(s.data());
  for (std::size_t i = 0; i < s.size() * sizeof(Sample); ++i) {
    h = (h ^ bytes[i]) * 1099511628211ull;
  }
  return h;
}

std::vector<Sample> cached_input(const std::string& dir, const std::string& name,
                                 const SizingField& field, std::uint64_t seed) {
  const std::string path = dir + "/" + name + ".bin";
  std::vector<Sample> in;
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    std::fseek(f, 0, SEEK_END);
    const long bytes = std::ftell(f);
    std::fseek(f, 0, SEEK_SET);
    in.resize(std::size_t(bytes) / sizeof(Sample));
    const std::size_t got = std::fread(in.data(), sizeof(Sample), in.size(), f);
    std::fclose(f);
    if (got == in.size()) return in;
  }
  MpsOptions mps;
  mps.seed = seed;
  in = maximal_poisson_disk_sample(field, mps);
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(in.data(), sizeof(Sample), in.size(), f);
    std::fclose(f);
  }
  return in;
}

std::string digest_filter;  // bench_sift digest DIR FILTER: only the names containing FILTER

void digest_one(const std::string& dir, const std::string& name, const SizingField& field,
                std::uint64_t seed, const SiftOptions& options) {
  const std::string label = name + "/o" + std::to_string(int(options.order)) + "p" +
                            std::to_string(int(options.placement));
  if (label.find(digest_filter) == std::string::npos) return;
  const auto in = cached_input(dir, name, field, seed);
  SiftStats stats;
  const double t0 = cpu_seconds();
  const auto out = sift(in, field, options, &stats);
  const double t = cpu_seconds() - t0;
  std::printf("%-34s order %d placement %d: %8zu -> %8zu  tried %9zu  method %d  %016llx  %.2f s\n",
              name.c_str(), int(options.order), int(options.placement), in.size(), out.size(),
              stats.pairs_tried, int(stats.method), static_cast<unsigned long long>(fnv(out)), t);
}

void digest(const std::string& dir) {
  std::printf("== digest (inputs cached in %s) ==\n", dir.c_str());
  for (PairOrder order : {PairOrder::sweep, PairOrder::random, PairOrder::shortest_first}) {
    for (Placement placement : {Placement::uniform, Placement::max_slack}) {
      for (int seed = 1; seed <= 3; ++seed) {
        ConstantSizing field(Domain{40 + 7.0 * seed, 30 + 3.0 * seed}, 1);
        SiftOptions options;
        options.seed = seed;
        options.order = order;
        options.placement = placement;
        digest_one(dir, "const-small-" + std::to_string(seed), field, seed, options);
      }
    }
  }
  {
    const double side = std::sqrt(1e6 / 0.7);
    ConstantSizing field(Domain{side, side}, 1);
    digest_one(dir, "const-1M", field, 1, {});
  }
  {
    const double side = std::sqrt(1e5 / 0.7);
    ConstantSizing field(Domain{side, 0.5 * side}, 0.7);
    SiftOptions options;
    options.seed = 9;
    digest_one(dir, "const-100k", field, 9, options);
  }
  // Variable radii on a smooth synthetic field (blocks path) and a wide one (triangulation).
  for (double span : {9.0, 100.0}) {
    const int columns = 300, rows = 200;
    std::vector<float> radii(std::size_t(columns) * rows);
    for (int j = 0; j < rows; ++j) {
      for (int i = 0; i < columns; ++i) {
        const double g = 0.5 + 0.5 * std::sin(0.11 * i) * std::cos(0.07 * j);
        radii[std::size_t(j) * columns + i] = float(0.5 * (1 + span * g * g * g * g));
      }
    }
    GridSizing field(columns, rows, 1.0, 1.0, radii);
    for (PairOrder order : {PairOrder::sweep, PairOrder::random, PairOrder::shortest_first}) {
      for (Placement placement : {Placement::uniform, Placement::max_slack}) {
        SiftOptions options;
        options.seed = 5;
        options.order = order;
        options.placement = placement;
        digest_one(dir, "var-" + std::to_string(int(span)), field, 5, options);
        if (span > 100) break;
      }
      if (span > 100) break;
    }
  }
#if STIPPLE_BENCH_HAS_SIZING
  const std::string path = std::string(STIPPLE_SHARED_DIR) + "/images/camera.png";
  const sizing::GrayImage image = sizing::load_gray_image(path);
  const GridSizing field = sizing::stippling_sizing_field(image, std::sqrt(2.0), 9);
  for (PairOrder order : {PairOrder::sweep, PairOrder::random, PairOrder::shortest_first}) {
    for (Placement placement : {Placement::uniform, Placement::max_slack}) {
      SiftOptions options;
      options.order = order;
      options.placement = placement;
      digest_one(dir, "camera", field, 1, options);
    }
  }
#endif
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  // One thread for every section but threads: the sampler would otherwise run its rounds on
  // every core, and the figures (sift/MPS above all) compare one thread's CPU time. (A
  // global_control limit is the smallest of those alive: threads runs first, without it.)
  std::optional<tbb::global_control> one_thread;
  bool quick = false;
  std::vector<std::string> sections;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[i], "digest") == 0 && i + 1 < argc) {
      const std::string dir = argv[++i];
      if (i + 1 < argc) digest_filter = argv[++i];
      digest(dir);
      return 0;
    } else {
      sections.push_back(argv[i]);
    }
  }
  if (sections.empty()) sections = {"density", "camera", "speed", "table"};
  std::stable_partition(sections.begin(), sections.end(),
                        [](const std::string& s) { return s == "threads"; });
  for (const std::string& s : sections) {
    if (s != "threads" && !one_thread) {
      one_thread.emplace(tbb::global_control::max_allowed_parallelism, 1);
    }
    if (s == "density") {
      density(quick);
    } else if (s == "camera") {
      camera();
    } else if (s == "speed") {
      speed(quick);
    } else if (s == "table") {
      table(quick);
    } else if (s == "threads") {
      if (!threads(quick)) return 1;
    } else {
      std::fprintf(stderr, "bench_sift: unknown section %s\n", s.c_str());
      return 2;
    }
  }
  return 0;
}
