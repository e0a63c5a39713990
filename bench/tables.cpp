// The Sifted Disks paper's Table 1 (densities of MPS, DR, ODR and their sifted versions),
// Table 2 (mesh quality before and after sifting) and Figure 9b (time per point), measured,
// with the paper's values beside ours.
//
//   bench_tables [--seeds N] [--side L] [--max-points N] [--no-table1] [--no-table2]
//                [--no-timing]
//
// Densities are N r^2 / area over the interior: a band of 2r along the sides is left out,
// because every generator packs points more densely against the border (DR seeds the sides
// at spacing <= sqrt(3) r, MPS and sifting see half-empty neighborhoods there).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "stipple/sampling/analysis.hpp"
#include "stipple/sampling/checks.hpp"
#include "stipple/sampling/delaunay_refinement.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sampling/sift.hpp"
#include "stipple/sampling/sizing_field.hpp"

using namespace stipple;

namespace {

struct Config {
  int seeds = 5;
  double side = 100;  // in units of r
  double max_points = 4e6;
  bool table1 = true, table2 = true, timing = true;
};

enum class Method { mps, dr, odr };
const char* name(Method m) {
  return m == Method::mps ? "MPS" : m == Method::dr ? "DR" : "ODR";
}

std::vector<Sample> generate(Method m, const Domain& d, double r, std::uint64_t seed,
                             RefinementOrder order = RefinementOrder::fifo) {
  if (m == Method::mps) {
    MpsOptions o;
    o.seed = seed;
    return maximal_poisson_disk_sample(ConstantSizing(d, r), o);
  }
  DelaunayRefinementOptions o;
  o.off_centers = m == Method::odr;
  o.seed = seed;
  o.order = order;
  return delaunay_refinement_sample(d, r, o);
}

std::vector<Sample> sifted(const std::vector<Sample>& s, const Domain& d, double r,
                           std::uint64_t seed, PairOrder order = SiftOptions{}.order) {
  SiftOptions o;
  o.seed = seed;
  o.order = order;
  return sift(s, ConstantSizing(d, r), o);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct Stats {
  std::vector<double> values;
  void add(double v) { values.push_back(v); }
  double mean() const {
    double s = 0;
    for (double v : values) s += v;
    return values.empty() ? NAN : s / values.size();
  }
  double stddev() const {
    if (values.size() < 2) return 0;
    const double m = mean();
    double s = 0;
    for (double v : values) s += (v - m) * (v - m);
    return std::sqrt(s / (values.size() - 1));
  }
  double min() const {
    double m = INFINITY;
    for (double v : values) m = std::min(m, v);
    return m;
  }
  double max() const {
    double m = -INFINITY;
    for (double v : values) m = std::max(m, v);
    return m;
  }
};

/// Asserts what the tables rely on: every set measured is conflict-free and maximal.
void require_valid(const std::vector<Sample>& s, const Domain& d, const char* what) {
  if (!find_conflicts(s).empty() || !uncovered_power_vertices(s, d).covered()) {
    std::fprintf(stderr, "bench_tables: %s is not conflict-free and maximal\n", what);
    std::exit(1);
  }
}

AnalysisOptions quality_options(double r) {
  AnalysisOptions o;
  o.border = 2 * r;
  o.spectrum = false;
  return o;
}

void table1(const Config& c) {
  const double r = 1;
  const Domain d{c.side, c.side};
  std::printf(
      "Table 1: interior density N r^2 / area (band 2r excluded), %g r x %g r, %d seeds\n"
      "(DR and ODR use the fifo queue, so their seeds give the same set: sd 0)\n",
      c.side, c.side, c.seeds);
  std::printf("%-6s %8s %8s %8s %8s %8s %7s %8s %16s  %s\n", "set", "paper", "ours", "+-sd", "diff",
              "rel.", "paper", "whole", "edges/r", "verdict");
  const double paper_before[] = {0.70, 0.75, 0.64}, paper_after[] = {0.51, 0.57, 0.51};
  const double paper_rel_before[] = {1.82, 1.95, 1.66}, paper_rel_after[] = {1.33, 1.48, 1.33};
  for (int pass = 0; pass < 2; ++pass) {
    for (Method m : {Method::mps, Method::dr, Method::odr}) {
      Stats density, whole, edge_min, edge_max;
      for (int seed = 1; seed <= c.seeds; ++seed) {
        std::vector<Sample> s = generate(m, d, r, seed);
        if (pass == 1) s = sifted(s, d, r, seed);
        require_valid(s, d, name(m));
        const PointSetAnalysis a = analyze_point_set(s, d, quality_options(r));
        density.add(a.interior.normalized);
        whole.add(a.whole.normalized);
        edge_min.add(a.min_edge_ratio);
        edge_max.add(a.max_edge_ratio);
      }
      const int i = int(m);
      const double paper = pass ? paper_after[i] : paper_before[i];
      const double diff = density.mean() - paper;
      char verdict_text[64];
      std::snprintf(verdict_text, sizeof verdict_text, "ours %s by %.3f",
                    diff < 0 ? "sparser" : "denser", std::abs(diff));
      const std::string verdict = std::abs(diff) <= 0.02 ? "within 0.02" : verdict_text;
      std::printf("%s%-*s %8.2f %8.4f %8.4f %+8.4f %8.3f %7.2f %8.4f   [%.3f, %.3f]  %s\n",
                  pass ? "s" : "", pass ? 5 : 6, name(m), paper, density.mean(), density.stddev(),
                  diff, density.mean() / sparsest_maximal_density,
                  pass ? paper_rel_after[i] : paper_rel_before[i], whole.mean(), edge_min.min(),
                  edge_max.max(), verdict.c_str());
    }
  }
  // The limit, measured by the same code on a periodic patch of the lattice.
  {
    std::vector<Sample> lattice;
    const double a = std::sqrt(3.0) * r, row = a * std::sqrt(3.0) / 2;
    const int columns = 60, rows = 70;
    for (int j = 0; j < rows; ++j)
      for (int k = 0; k < columns; ++k) lattice.push_back({(k + (j % 2) * 0.5) * a, j * row, r});
    const Domain ld{columns * a, rows * row};
    const PointSetAnalysis la = analyze_point_set(lattice, ld, quality_options(r));
    std::printf("%-6s %8.3f %8.4f %8s %+8.4f %8.3f %7.2f %8.4f   [%.3f, %.3f]\n", "tri-3r", 0.385,
                la.interior.normalized, "-", la.interior.normalized - sparsest_maximal_density,
                la.interior.relative, 1.0, la.whole.normalized, la.min_edge_ratio,
                la.max_edge_ratio);
  }
  // DR and ODR densities depend on the refinement order (paper, end of section 5): measure it.
  std::printf("\nDR / ODR interior density by refinement queue order (seed 1; default: fifo)\n");
  std::printf("%-15s %8s %8s\n", "order", "DR", "ODR");
  double closest[2] = {INFINITY, INFINITY};
  const char* closest_order[2] = {"", ""};
  const std::pair<const char*, RefinementOrder> orders[] = {
      {"fifo", RefinementOrder::fifo},
      {"lifo", RefinementOrder::lifo},
      {"random", RefinementOrder::random},
      {"largest_first", RefinementOrder::largest_first},
      {"smallest_first", RefinementOrder::smallest_first}};
  for (const auto& [label, order] : orders) {
    double values[2];
    for (Method m : {Method::dr, Method::odr}) {
      const auto s = generate(m, d, r, 1, order);
      values[m == Method::odr] = analyze_point_set(s, d, quality_options(r)).interior.normalized;
    }
    std::printf("%-15s %8.4f %8.4f\n", label, values[0], values[1]);
    for (int k = 0; k < 2; ++k) {
      const double off = values[k] - (k ? 0.64 : 0.75);
      if (std::abs(off) < std::abs(closest[k])) closest[k] = off, closest_order[k] = label;
    }
  }
  std::printf(
      "closest to the paper: DR %s (%+.4f), ODR %s (%+.4f). The paper does not give its\n"
      "queue order (\"results are given for the most common settings\").\n",
      closest_order[0], closest[0], closest_order[1], closest[1]);
  // Sifted densities depend on the order the pairs are tried in (ALGORITHM.md): measure it.
  std::printf("\nSifted interior density by sifting pair order (seed 1; default: %s)\n",
              SiftOptions{}.order == PairOrder::random           ? "random"
              : SiftOptions{}.order == PairOrder::shortest_first ? "shortest_first"
                                                                 : "sweep");
  std::printf("%-15s %8s %8s %8s\n", "pair order", "sMPS", "sDR", "sODR");
  const std::pair<const char*, PairOrder> pair_orders[] = {
      {"random", PairOrder::random},
      {"shortest_first", PairOrder::shortest_first},
      {"sweep", PairOrder::sweep}};
  for (const auto& [label, order] : pair_orders) {
    std::printf("%-15s", label);
    for (Method m : {Method::mps, Method::dr, Method::odr}) {
      const auto s = sifted(generate(m, d, r, 1), d, r, 1, order);
      std::printf(" %8.4f", analyze_point_set(s, d, quality_options(r)).interior.normalized);
    }
    std::printf("\n");
  }
  std::printf("\n");
}

void table2(const Config& c) {
  // The paper meshes a uniform square with about 580 interior points: a side of 32.8 r with a
  // band of 2 r holds (28.8 r)^2 * 0.70 / r^2 = 580 MPS points.
  const double r = 1, side = 32.8;
  const Domain d{side, side};
  std::printf(
      "Table 2: mesh quality, %.1f r square, interior = band of 2r excluded, mean over "
      "%d seeds (paper in brackets)\n",
      side, c.seeds);
  struct Column {
    const char* label;
    Method m;
    bool sift;
    double paper[6];  // interior points, reduction, min angle, max angle, min/max Voronoi ratio
  };
  const Column columns[] = {{"MPS", Method::mps, false, {580, 0, 30.6, 115.5, 1.30, 1.994}},
                            {"sMPS", Method::mps, true, {419, 27, 30.5, 114.7, 1.23, 1.998}},
                            {"DR", Method::dr, false, {580, 0, 31.7, 110.7, 1.26, 1.982}},
                            {"sDR", Method::dr, true, {417, 28, 30.6, 115.5, 1.24, 1.998}},
                            {"ODR", Method::odr, false, {NAN, NAN, NAN, NAN, NAN, NAN}},
                            {"sODR", Method::odr, true, {NAN, NAN, NAN, NAN, NAN, NAN}}};
  Stats values[6][6];
  for (int k = 0; k < 6; ++k) {
    for (int seed = 1; seed <= c.seeds; ++seed) {
      std::vector<Sample> s = generate(columns[k].m, d, r, seed);
      const double before = analyze_point_set(s, d, quality_options(r)).interior.points;
      if (columns[k].sift) s = sifted(s, d, r, seed);
      require_valid(s, d, columns[k].label);
      const PointSetAnalysis a = analyze_point_set(s, d, quality_options(r));
      values[k][0].add(a.interior.points);
      values[k][1].add(100 * (1 - a.interior.points / before));
      values[k][2].add(a.min_angle_degrees);
      values[k][3].add(a.max_angle_degrees);
      values[k][4].add(a.min_voronoi_aspect);
      values[k][5].add(a.max_voronoi_aspect);
    }
  }
  const char* rows[] = {"interior points", "... reduction %", "min angle",
                        "max angle",       "min Vor ratio",   "max Vor ratio"};
  const char* formats[] = {"%7.0f", "%7.1f", "%7.2f", "%7.2f", "%7.3f", "%7.3f"};
  std::printf("%-16s", "");
  for (const Column& col : columns) std::printf(" %18s", col.label);
  std::printf("\n");
  for (int row = 0; row < 6; ++row) {
    std::printf("%-16s", rows[row]);
    for (int k = 0; k < 6; ++k) {
      char ours[32], paper[32] = "[  -  ]";
      // Worst case over the seeds for the extremes, the mean for counts.
      const double v = row == 2 || row == 4   ? values[k][row].min()
                       : row == 3 || row == 5 ? values[k][row].max()
                                              : values[k][row].mean();
      std::snprintf(ours, sizeof ours, formats[row], v);
      if (!std::isnan(columns[k].paper[row]) && (row != 1 || columns[k].sift))
        std::snprintf(paper, sizeof paper, row >= 4 ? "[%.3f]" : "[%.1f]", columns[k].paper[row]);
      std::printf(" %9s %8s", row == 1 && !columns[k].sift ? "-" : ours, paper);
    }
    std::printf("\n");
  }
  std::printf("(min angle and min Vor ratio: smallest over the seeds; max: largest)\n\n");
}

void timing(const Config& c) {
  std::printf("Figure 9b: time per point, MPS and sifting (r = 1, square sides sqrt(N / 0.7))\n");
  std::printf("%10s %10s %10s %12s %12s %10s %10s\n", "target N", "MPS N", "sifted N", "MPS s/pt",
              "sift s/pt", "sift/MPS", "reduction");
  for (double n = 1e4; n <= c.max_points * 1.0001; n *= (n < 1e6 ? std::sqrt(10.0) : 2)) {
    const double side = std::sqrt(n / 0.7);
    const Domain d{side, side};
    auto start = std::chrono::steady_clock::now();
    MpsOptions o;
    o.seed = 1;
    const auto s = maximal_poisson_disk_sample(ConstantSizing(d, 1.0), o);
    const double t_mps = seconds_since(start);
    start = std::chrono::steady_clock::now();
    const auto t = sifted(s, d, 1.0, 1);
    const double t_sift = seconds_since(start);
    std::printf("%10.0f %10zu %10zu %12.3e %12.3e %10.2f %9.1f%%\n", n, s.size(), t.size(),
                t_mps / s.size(), t_sift / s.size(), t_sift / t_mps,
                100.0 * (1 - double(t.size()) / s.size()));
    std::fflush(stdout);
  }
  std::printf("(paper: about 40 s per million sifted points on 2013 hardware, 4x MPS, linear)\n");
}

}  // namespace

int main(int argc, char** argv) {
  Config c;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> double {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_tables: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return std::atof(argv[++i]);
    };
    if (a == "--seeds")
      c.seeds = int(value());
    else if (a == "--side")
      c.side = value();
    else if (a == "--max-points")
      c.max_points = value();
    else if (a == "--no-table1")
      c.table1 = false;
    else if (a == "--no-table2")
      c.table2 = false;
    else if (a == "--no-timing")
      c.timing = false;
    else {
      std::fprintf(stderr,
                   "usage: bench_tables [--seeds N] [--side L] [--max-points N] [--no-table1] "
                   "[--no-table2] [--no-timing]\n");
      return 2;
    }
  }
  if (c.seeds < 1 || !(c.side >= 8) || !(c.max_points >= 1e4)) {
    std::fprintf(stderr, "bench_tables: need --seeds >= 1, --side >= 8, --max-points >= 1e4\n");
    return 2;
  }
  if (c.table1) table1(c);
  if (c.table2) table2(c);
  if (c.timing) timing(c);
  return 0;
}
