// Known answers of the point-set analysis: lattices, white noise, and MPS against the exact
// checks.

#include "stipple/sampling/analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "stipple/sampling/checks.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sampling/random.hpp"
#include "stipple/sampling/sizing_field.hpp"

namespace stipple {
namespace {

/// Triangular lattice of side `side` filling [0, columns * side) x [0, rows * side sqrt3/2):
/// periodic on that torus when rows is even.
std::vector<Sample> triangular_lattice(int columns, int rows, double side, double r) {
  std::vector<Sample> samples;
  const double row_height = side * std::sqrt(3.0) / 2;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i)
      samples.push_back({(i + (j % 2 ? 0.5 : 0.0)) * side, j * row_height, r});
  return samples;
}

std::vector<Sample> square_lattice(int n, double side, double r) {
  std::vector<Sample> samples;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) samples.push_back({i * side, j * side, r});
  return samples;
}

std::vector<Sample> uniform_random(std::size_t n, const Domain& d, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Sample> samples;
  for (std::size_t i = 0; i < n; ++i)
    samples.push_back({rng.uniform() * d.width, rng.uniform() * d.height, 1.0});
  return samples;
}

TEST(Analysis, SparsestTriangularLatticeHasRelativeDensityOneAndSixtyDegrees) {
  const double r = 1, side = std::sqrt(3.0) * r;
  const int columns = 40, rows = 46;
  const Domain domain{columns * side, rows * side * std::sqrt(3.0) / 2};
  const auto samples = triangular_lattice(columns, rows, side, r);
  AnalysisOptions options;
  options.spectrum = false;
  const PointSetAnalysis a = analyze_point_set(samples, domain, options);
  // On the torus the lattice has exactly one point per cell of area side^2 sqrt3/2.
  EXPECT_NEAR(a.whole.relative, 1.0, 1e-12);
  EXPECT_NEAR(a.interior.relative, 1.0, 0.03);  // a window cuts lattice rows
  EXPECT_NEAR(a.min_angle_degrees, 60, 1e-9);
  EXPECT_NEAR(a.max_angle_degrees, 60, 1e-9);
  EXPECT_NEAR(a.min_voronoi_aspect, 2 / std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(a.max_voronoi_aspect, 2 / std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(a.min_edge_ratio, std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(a.max_edge_ratio, std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(a.min_separation, std::sqrt(3.0), 1e-9);
  EXPECT_GT(a.voronoi_cells, 1000u);
  // Three directions only: maximally non-uniform.
  EXPECT_LT(a.orientation_p_value, 1e-10);
  // Every angle is in the 60-degree bin.
  EXPECT_EQ(a.angles_degrees.counts[60] + a.angles_degrees.counts[59], 3 * a.interior_triangles);
}

TEST(Analysis, SquareLatticeHasFortyFiveAndNinetyDegrees) {
  const auto samples = square_lattice(30, 1.0, 1.0);
  AnalysisOptions options;
  options.spectrum = false;
  const PointSetAnalysis a = analyze_point_set(samples, {29, 29}, options);
  EXPECT_NEAR(a.min_angle_degrees, 45, 1e-9);
  EXPECT_NEAR(a.max_angle_degrees, 90, 1e-9);
  EXPECT_NEAR(a.min_voronoi_aspect, std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(a.max_voronoi_aspect, std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(a.min_edge_ratio, 1, 1e-12);
  EXPECT_NEAR(a.max_edge_ratio, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(a.whole.normalized, 900.0 / (29 * 29), 1e-12);
}

TEST(Analysis, HistogramsCountEveryInteriorItem) {
  const Domain d{30, 30};
  const auto samples = uniform_random(2000, d, 5);
  const PointSetAnalysis a = analyze_point_set(samples, d);
  EXPECT_EQ(a.angles_degrees.total(), 3 * a.interior_triangles);
  EXPECT_EQ(a.edge_ratio.total(), a.interior_edges);
  EXPECT_EQ(a.orientation_degrees.total(), a.interior_edges);
  EXPECT_EQ(a.voronoi_aspect.total(), a.voronoi_cells);
  EXPECT_GT(a.interior_triangles, 1000u);
}

TEST(Spectrum, NonUniformFftAgreesWithTheDirectSum) {
  const Domain d{3.0, 2.0};  // not square: U != V
  const auto samples = uniform_random(3000, d, 11);
  const SpectrumFigures s = point_set_spectrum(samples, d, 2.0);
  ASSERT_TRUE(s.computed);
  const int mu = 2 * s.half_u + 1;
  Rng rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const int u = int(rng.below(mu)) - s.half_u;
    const int v = int(rng.below(2 * s.half_v + 1)) - s.half_v;
    if (u == 0 && v == 0) continue;
    const double direct = periodogram_direct(samples, d, u, v);
    const double fast = s.periodogram[std::size_t(v + s.half_v) * mu + (u + s.half_u)];
    // float storage: 1e-6 relative, plus the NUFFT's error relative to N.
    EXPECT_NEAR(fast, direct, 1e-5 * direct + 1e-6) << u << "," << v;
  }
}

TEST(Spectrum, WhiteNoiseIsFlat) {
  const Domain d{1, 1};
  const auto samples = uniform_random(20000, d, 21);
  const SpectrumFigures s = point_set_spectrum(samples, d, 2.0);
  EXPECT_NEAR(s.low_frequency_energy, 1.0, 0.05);
  // Annuli of thousands of frequencies average to 1 within a few percent, and the periodogram
  // of one white set is exponential: variance = mean^2, 0 dB.
  double sum = 0;
  int bins = 0;
  for (std::size_t b = s.radial_power.size() / 2; b < s.radial_power.size(); ++b) {
    EXPECT_NEAR(s.radial_power[b], 1.0, 0.15) << b;
    EXPECT_NEAR(s.anisotropy_db[b], 0.0, 1.5) << b;
    sum += s.radial_power[b], ++bins;
  }
  EXPECT_NEAR(sum / bins, 1.0, 0.03);
  EXPECT_LT(s.effective_nyquist, 0.02);  // no blue-noise gap: the first annulus is above 0.1
}

TEST(Spectrum, TriangularLatticePeaksAtThePrincipalFrequency) {
  const int columns = 24, rows = 28;
  const double side = 1;
  const Domain domain{columns * side, rows * side * std::sqrt(3.0) / 2};
  const SpectrumFigures s =
      point_set_spectrum(triangular_lattice(columns, rows, side, 1), domain, 1.5);
  EXPECT_NEAR(s.peak_frequency, 1.0, 1.5 * s.radial_bin_width / s.principal_frequency);
  EXPECT_LT(s.low_frequency_energy, 1e-9);
  EXPECT_GT(s.effective_nyquist, 0.95);
  EXPECT_GT(s.peak_power, 10.0);
}

TEST(Analysis, MpsAgreesWithTheExactChecks) {
  const Domain d{40, 40};
  MpsOptions mps;
  mps.seed = 3;
  auto samples = maximal_poisson_disk_sample(ConstantSizing(d, 1.0), mps);
  AnalysisOptions options;
  options.spectrum = false;
  PointSetAnalysis a = analyze_point_set(samples, d, options);
  ASSERT_TRUE(find_conflicts(samples).empty());
  ASSERT_TRUE(uncovered_power_vertices(samples, d).covered());
  EXPECT_GE(a.min_separation, 1.0);
  EXPECT_LT(a.max_empty_circle, 1.0);
  EXPECT_LT(a.max_voronoi_aspect, 2.0);         // farthest vertex < r, closest edge >= r/2
  EXPECT_GT(a.min_angle_degrees, 30.0 - 1e-9);  // edges >= r, circumradius < r
  EXPECT_GT(a.interior.normalized, 0.6);
  EXPECT_LT(a.interior.normalized, 0.8);
  EXPECT_GT(a.orientation_p_value, 1e-4);  // no directional bias

  // Remove an interior point: both the analysis and the exact check see the hole.
  std::size_t center = 0;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (std::hypot(samples[i].x - 20, samples[i].y - 20) <
        std::hypot(samples[center].x - 20, samples[center].y - 20))
      center = i;
  samples.erase(samples.begin() + center);
  a = analyze_point_set(samples, d, options);
  EXPECT_FALSE(uncovered_power_vertices(samples, d).covered());
  EXPECT_GE(a.max_empty_circle, 1.0);

  // Add a point in conflict: both see it.
  samples.push_back({samples[0].x + (samples[0].x < 20 ? 0.5 : -0.5), samples[0].y, 1.0});
  a = analyze_point_set(samples, d, options);
  EXPECT_FALSE(find_conflicts(samples).empty());
  EXPECT_LT(a.min_separation, 1.0);
}

TEST(Spectrum, InteriorOnlyLeavesTheBorderBandOut) {
  // MPS is denser along the sides; over the whole domain that band is low-frequency energy.
  const Domain d{60, 60};
  MpsOptions mps;
  mps.seed = 8;
  const auto samples = maximal_poisson_disk_sample(ConstantSizing(d, 1.0), mps);
  AnalysisOptions options;
  const SpectrumFigures inner = analyze_point_set(samples, d, options).spectrum;
  options.spectrum_interior_only = false;
  const SpectrumFigures whole = analyze_point_set(samples, d, options).spectrum;
  auto low = [](const SpectrumFigures& s) {
    double sum = 0;
    int n = 0;
    for (std::size_t b = 0; (b + 1) * s.radial_bin_width < 0.4 * s.principal_frequency; ++b)
      if (std::isfinite(s.radial_power[b])) sum += s.radial_power[b], ++n;
    return sum / n;
  };
  EXPECT_LT(low(inner), 0.1);  // MPS: about 0.07 here (the floor of a saturated packing)
  EXPECT_LT(low(inner), 0.85 * low(whole));  // about 0.74; the noise of the mean is ~0.003
}

TEST(Analysis, ChiSquarePValues) {
  EXPECT_NEAR(regularized_gamma_q(1, 2.5), std::exp(-2.5), 1e-13);
  EXPECT_NEAR(regularized_gamma_q(0.5, 0.3), std::erfc(std::sqrt(0.3)), 1e-13);
  EXPECT_NEAR(regularized_gamma_q(0.5, 9), std::erfc(3.0), 1e-15);
  EXPECT_NEAR(regularized_gamma_q(8.5, 8.5), 0.4544, 1e-3);  // chi2 median, 17 dof ~ 16.34
}

TEST(Analysis, EmptyAndInvalidInput) {
  const PointSetAnalysis a = analyze_point_set({}, {1, 1});
  EXPECT_EQ(a.whole.points, 0u);
  EXPECT_TRUE(std::isnan(a.min_angle_degrees));
  EXPECT_FALSE(a.spectrum.computed);
  const std::vector<Sample> outside{{2, 0.5, 1}};
  EXPECT_THROW(analyze_point_set(outside, {1, 1}), InvalidArgument);
  const std::vector<Sample> no_radius{{0.5, 0.5, 0}};
  EXPECT_THROW(analyze_point_set(no_radius, {1, 1}), InvalidArgument);
  EXPECT_THROW(analyze_point_set({}, {0, 1}), InvalidArgument);
}

}  // namespace
}  // namespace stipple
