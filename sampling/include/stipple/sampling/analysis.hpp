#pragma once
// Point-set analysis as in the Sifted Disks paper, sections 5 and 6.2: densities (Table 1),
// Delaunay and Voronoi quality of the interior (Table 2, Figure 8), Delaunay edge orientation
// (Figure 9a), and the periodogram with its radial statistics as in PSA (Schlomer; Figure 7).

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "stipple/sampling/types.hpp"

namespace stipple {

/// 2 / (3 sqrt 3): N r^2 / area of the sparsest maximal lattice, the triangular lattice of side
/// sqrt(3) r. Relative density is N r^2 / area over this.
inline constexpr double sparsest_maximal_density = 0.38490017945975050;

struct AnalysisOptions {
  /// Width of the band along the sides that the interior figures leave out (the border makes
  /// samples denser and cells clipped). Negative: twice the largest radius.
  double border = -1;
  double angle_bin_degrees = 1;  // angle histogram over [0, 180]
  double edge_bin = 0.02;        // edge length over r histogram over [0, 3]
  double aspect_bin = 0.02;      // Voronoi aspect ratio histogram over [1, 3]
  int orientation_bins = 18;     // edge directions over [0, 180) degrees
  bool spectrum = true;
  /// The spectrum of the interior points only, over the interior box as the torus (default), or
  /// of every point over the domain. Every maximal sample is denser along the sides (the border
  /// must be covered too); over the whole domain that band adds low-frequency energy (MPS of
  /// 60 r x 60 r: 0.09 instead of 0.07 below 0.4 principal frequencies), which is not the
  /// blue-noise property the paper's PSA figures measure.
  bool spectrum_interior_only = true;
  /// Frequencies up to this many principal frequencies are computed (the grid grows with its
  /// square times N).
  double spectrum_max_frequency = 2.5;
};

struct Histogram {
  double lo = 0;
  double bin_width = 1;
  std::vector<std::size_t> counts;
  std::size_t total() const;
};

struct DensityFigures {
  std::size_t points = 0;
  double area = 0;
  double per_area = 0;    // N / area
  double normalized = 0;  // sum of r_i^2 / area; N r^2 / area for a constant r
  double relative = 0;    // normalized / sparsest_maximal_density
};

/// The periodogram P(k) = |sum_j exp(-2 pi i k . x_j)|^2 / N over the frequencies
/// k = (u / width, v / height), u in [-U, U], v in [-V, V] (the domain as a torus, so a uniform
/// density leaks nothing into k != 0). White noise has E[P] = 1 at every k != 0.
/// Computed by a non-uniform FFT (Gaussian gridding, Greengard and Lee 2004) accurate to about
/// 1e-9 relative to N; tests compare it with the direct sum.
struct SpectrumFigures {
  bool computed = false;
  /// Of the densest triangular lattice with N points over the area: sqrt(2 N / (sqrt(3) A)),
  /// in cycles per unit length. Blue noise has its first peak near it.
  double principal_frequency = 0;
  int half_u = 0, half_v = 0;      // U and V
  std::vector<float> periodogram;  // row-major, (2V + 1) rows of (2U + 1); k = 0 is set to 0
  /// Annuli of |k| of width radial_bin_width (one frequency step of a square domain), from 0.
  double radial_bin_width = 0;
  std::vector<double> radial_power;   // mean P over the annulus (NaN if empty)
  std::vector<double> anisotropy_db;  // 10 log10(variance / mean^2); 0 dB for one white set
  /// Mean P over 0 < |k| < principal_frequency: about 1 for white noise, small for blue noise.
  double low_frequency_energy = 0;
  /// The largest f such that every annulus below f has mean power < 0.1 (Heck et al. 2013),
  /// over the principal frequency.
  double effective_nyquist = 0;
  double peak_frequency = 0;  // of the highest annulus, over the principal frequency
  double peak_power = 0;
};

struct PointSetAnalysis {
  Domain domain;
  double border = 0;  // the band actually left out
  double r_min = 0, r_max = 0;
  DensityFigures whole;
  DensityFigures interior;  // points in [b, W - b] x [b, H - b], over that area

  /// Over every Delaunay edge: min |x_i - x_j| / min(r_i, r_j). At least 1 iff conflict-free.
  double min_separation = 0;
  /// Over the Delaunay triangles whose circumcenter lies in the domain: max circumradius over
  /// the smallest radius of the three vertices. Below 1 for a covered constant-radius sample
  /// (the boundary is not included: see checks.hpp for the exact test).
  double max_empty_circle = 0;

  /// Triangles with all three vertices interior.
  std::size_t interior_triangles = 0;
  double min_angle_degrees = 0, max_angle_degrees = 0;
  Histogram angles_degrees;
  /// Edges with both ends interior, length over min(r_i, r_j).
  std::size_t interior_edges = 0;
  double min_edge_ratio = 0, max_edge_ratio = 0;
  Histogram edge_ratio;
  /// Interior points: farthest Voronoi vertex over closest Voronoi edge (segment) distance.
  std::size_t voronoi_cells = 0;
  double min_voronoi_aspect = 0, max_voronoi_aspect = 0;
  Histogram voronoi_aspect;
  /// Directions of interior edges in [0, 180) degrees; Pearson's chi-square against uniform,
  /// its degrees of freedom and p-value (small p: a directional bias).
  Histogram orientation_degrees;
  double orientation_chi_square = 0;
  int orientation_dof = 0;
  double orientation_p_value = 0;

  SpectrumFigures spectrum;  // see AnalysisOptions::spectrum_interior_only
};

/// Analyzes `samples` over `domain`. Empty sets give zero counts and NaN extremes.
/// Throws InvalidArgument on a domain without positive finite sides, or a sample outside it or
/// with r <= 0. Deterministic.
PointSetAnalysis analyze_point_set(std::span<const Sample> samples, const Domain& domain,
                                   const AnalysisOptions& options = {});

/// Only the spectrum part, of every sample over `domain` as the torus.
SpectrumFigures point_set_spectrum(std::span<const Sample> samples, const Domain& domain,
                                   double max_frequency_over_principal);

/// The periodogram at one frequency by the direct sum (for tests and cross-checks).
double periodogram_direct(std::span<const Sample> samples, const Domain& domain, int u, int v);

/// The upper regularized incomplete gamma Q(a, x): the chi-square p-value is Q(dof/2, x/2).
double regularized_gamma_q(double a, double x);

}  // namespace stipple
