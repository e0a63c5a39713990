// Point-set analysis (see the header). The triangulation comes from mesh.cpp, so no CGAL here.

#include "stipple/sampling/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <string>

#include "stipple/sampling/mesh.hpp"

namespace stipple {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double pi = std::numbers::pi;

double distance(Point2 a, Point2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

double distance_to_segment(Point2 p, Point2 a, Point2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double length2 = dx * dx + dy * dy;
  double t = length2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / length2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return distance(p, {a.x + t * dx, a.y + t * dy});
}

/// Circumcenter, relative to a for accuracy. Degenerate triangles give a far point.
Point2 circumcenter(Point2 a, Point2 b, Point2 c) {
  const double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
  const double d = 2 * (bx * cy - by * cx);
  const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  return {a.x + (cy * b2 - by * c2) / d, a.y + (bx * c2 - cx * b2) / d};
}

/// Angle at a of the triangle a b c, in degrees; atan2 keeps small angles accurate.
double angle_degrees(Point2 a, Point2 b, Point2 c) {
  const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - a.x, vy = c.y - a.y;
  return std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy) * 180 / pi;
}

Histogram make_histogram(double lo, double hi, double bin_width) {
  if (!(bin_width > 0) || !std::isfinite(bin_width))
    throw InvalidArgument("histogram bin width must be > 0");
  Histogram h;
  h.lo = lo;
  h.bin_width = bin_width;
  h.counts.assign(static_cast<std::size_t>(std::ceil((hi - lo) / bin_width - 1e-9)), 0);
  return h;
}

void add(Histogram& h, double value) {
  if (h.counts.empty() || !std::isfinite(value)) return;
  const double bin = std::floor((value - h.lo) / h.bin_width);
  const std::size_t last = h.counts.size() - 1;
  ++h.counts[bin < 0 ? 0 : std::min(last, static_cast<std::size_t>(bin))];
}

struct MinMax {
  double min = nan, max = nan;
  void add(double v) {
    if (!(v >= min)) min = std::isnan(min) ? v : std::min(min, v);
    if (!(v <= max)) max = std::isnan(max) ? v : std::max(max, v);
  }
};

DensityFigures density(std::size_t points, double sum_r2, double area) {
  DensityFigures d;
  d.points = points;
  d.area = area;
  d.per_area = area > 0 ? points / area : nan;
  d.normalized = area > 0 ? sum_r2 / area : nan;
  d.relative = d.normalized / sparsest_maximal_density;
  return d;
}

// --- spectrum -----------------------------------------------------------------------------

using Complex = std::complex<double>;

/// In-place forward FFT (exp(-i ...)), size a power of two.
void fft(std::vector<Complex>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::size_t half = len / 2;
    std::vector<Complex> w(half);
    for (std::size_t k = 0; k < half; ++k) w[k] = std::polar(1.0, -2 * pi * double(k) / len);
    for (std::size_t i = 0; i < n; i += len) {
      for (std::size_t k = 0; k < half; ++k) {
        const Complex t = w[k] * a[i + k + half];
        a[i + k + half] = a[i + k] - t;
        a[i + k] += t;
      }
    }
  }
}

/// One dimension of the Gaussian gridding: `modes` = 2U + 1 frequencies, an oversampled grid of
/// `grid` >= 2 modes points (a power of two), and the Gaussian's tau (Greengard and Lee 2004).
struct Gridding {
  static constexpr int spread = 12;  // half-width in grid points: truncation below 1e-12
  int modes = 0;
  int grid = 0;
  double tau = 0;

  explicit Gridding(int half) : modes(2 * half + 1) {
    grid = 16;
    while (grid < 2 * modes) grid *= 2;
    const double ratio = double(grid) / modes;
    tau = pi * spread / (double(modes) * modes * ratio * (ratio - 0.5));
  }
  /// Weights of the grid points first, first + 1, ..., first + 2 spread - 1 (mod grid) for the
  /// point at angle theta in [0, 2 pi].
  int weights(double theta, double* w) const {
    const double h = 2 * pi / grid;
    const int first = static_cast<int>(std::floor(theta / h)) - spread + 1;
    for (int l = 0; l < 2 * spread; ++l) {
      const double d = theta - (first + l) * h;
      w[l] = std::exp(-d * d / (4 * tau));
    }
    return first;
  }
  int wrap(int m) const { return ((m % grid) + grid) % grid; }
  /// Undoes the Gaussian at mode k and the grid normalization.
  double deconvolution(int k) const {
    return std::sqrt(pi / tau) * std::exp(double(k) * k * tau) / grid;
  }
};

}  // namespace

std::size_t Histogram::total() const {
  std::size_t sum = 0;
  for (std::size_t c : counts) sum += c;
  return sum;
}

double regularized_gamma_q(double a, double x) {
  if (!(a > 0) || !(x >= 0)) return nan;
  if (x == 0) return 1;
  const double log_prefix = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1) {  // series for P
    double term = 1 / a, sum = term;
    for (int n = 1; n < 1000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-15) break;
    }
    return std::max(0.0, 1 - sum * std::exp(log_prefix));
  }
  // Continued fraction for Q (modified Lentz).
  const double tiny = 1e-300;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1) < 1e-15) break;
  }
  return std::exp(log_prefix) * h;
}

double periodogram_direct(std::span<const Sample> samples, const Domain& domain, int u, int v) {
  if (samples.empty()) return 0;
  double re = 0, im = 0;
  for (const Sample& s : samples) {
    const double phase = 2 * pi * (u * s.x / domain.width + v * s.y / domain.height);
    re += std::cos(phase);
    im -= std::sin(phase);
  }
  return (re * re + im * im) / samples.size();
}

SpectrumFigures point_set_spectrum(std::span<const Sample> samples, const Domain& domain,
                                   double max_frequency_over_principal) {
  SpectrumFigures s;
  const std::size_t n = samples.size();
  if (n == 0) return s;
  if (!(max_frequency_over_principal > 0) || !std::isfinite(max_frequency_over_principal))
    throw InvalidArgument("spectrum: the maximum frequency must be > 0");
  const double area = domain.area();
  s.principal_frequency = std::sqrt(2.0 * n / (std::sqrt(3.0) * area));
  const double f_max = max_frequency_over_principal * s.principal_frequency;
  s.half_u = std::max(1, static_cast<int>(std::ceil(f_max * domain.width)));
  s.half_v = std::max(1, static_cast<int>(std::ceil(f_max * domain.height)));
  const Gridding gx(s.half_u), gy(s.half_v);
  if (double(gx.grid) * gy.grid > double(1 << 26))
    throw InvalidArgument("spectrum: " + std::to_string(gx.grid) + " x " + std::to_string(gy.grid) +
                          " grid is too large; lower the maximum frequency or skip the spectrum");

  // Spread every point onto the oversampled grid (rows: y, columns: x).
  std::vector<double> grid(std::size_t(gx.grid) * gy.grid, 0.0);
  double wx[2 * Gridding::spread], wy[2 * Gridding::spread];
  for (const Sample& p : samples) {
    const int fx = gx.weights(2 * pi * p.x / domain.width, wx);
    const int fy = gy.weights(2 * pi * p.y / domain.height, wy);
    for (int ly = 0; ly < 2 * Gridding::spread; ++ly) {
      double* row = grid.data() + std::size_t(gy.wrap(fy + ly)) * gx.grid;
      for (int lx = 0; lx < 2 * Gridding::spread; ++lx) row[gx.wrap(fx + lx)] += wy[ly] * wx[lx];
    }
  }
  // Rows first, keeping only the wanted x modes, then columns.
  const int mu = gx.modes, mv = gy.modes;
  std::vector<Complex> partial(std::size_t(gy.grid) * mu);
  std::vector<Complex> buffer(gx.grid);
  for (int y = 0; y < gy.grid; ++y) {
    for (int x = 0; x < gx.grid; ++x) buffer[x] = grid[std::size_t(y) * gx.grid + x];
    fft(buffer);
    for (int u = -s.half_u; u <= s.half_u; ++u)
      partial[std::size_t(y) * mu + (u + s.half_u)] = buffer[gx.wrap(u)];
  }
  std::vector<double>().swap(grid);
  s.periodogram.assign(std::size_t(mu) * mv, 0.0f);
  buffer.resize(gy.grid);
  for (int u = -s.half_u; u <= s.half_u; ++u) {
    for (int y = 0; y < gy.grid; ++y) buffer[y] = partial[std::size_t(y) * mu + (u + s.half_u)];
    fft(buffer);
    const double cu = gx.deconvolution(u);
    for (int v = -s.half_v; v <= s.half_v; ++v) {
      const Complex f = buffer[gy.wrap(v)] * (cu * gy.deconvolution(v));
      const double p = (u == 0 && v == 0) ? 0.0 : std::norm(f) / n;
      s.periodogram[std::size_t(v + s.half_v) * mu + (u + s.half_u)] = static_cast<float>(p);
    }
  }

  // Radial statistics over the disk |k| < f_max (the grid's corners would bias the outer bins).
  s.radial_bin_width = 1 / std::sqrt(area);
  const std::size_t bins = static_cast<std::size_t>(std::ceil(f_max / s.radial_bin_width));
  std::vector<double> sum(bins, 0), sum2(bins, 0);
  std::vector<std::size_t> count(bins, 0);
  double low_sum = 0;
  std::size_t low_count = 0;
  for (int v = -s.half_v; v <= s.half_v; ++v) {
    for (int u = -s.half_u; u <= s.half_u; ++u) {
      if (u == 0 && v == 0) continue;
      const double f = std::hypot(u / domain.width, v / domain.height);
      if (f >= f_max) continue;
      const double p = s.periodogram[std::size_t(v + s.half_v) * mu + (u + s.half_u)];
      const std::size_t bin = std::min(bins - 1, static_cast<std::size_t>(f / s.radial_bin_width));
      sum[bin] += p, sum2[bin] += p * p, ++count[bin];
      if (f < s.principal_frequency) low_sum += p, ++low_count;
    }
  }
  s.radial_power.assign(bins, nan);
  s.anisotropy_db.assign(bins, nan);
  bool below = true;
  s.effective_nyquist = max_frequency_over_principal;
  for (std::size_t b = 0; b < bins; ++b) {
    if (count[b] == 0) continue;
    const double mean = sum[b] / count[b];
    s.radial_power[b] = mean;
    if (count[b] > 1 && mean > 0) {
      const double variance = std::max(0.0, sum2[b] / count[b] - mean * mean);
      s.anisotropy_db[b] = 10 * std::log10(variance / (mean * mean));
    }
    if (below && mean >= 0.1) {
      below = false;
      s.effective_nyquist = b * s.radial_bin_width / s.principal_frequency;
    }
    if (!(mean <= s.peak_power)) {
      s.peak_power = mean;
      s.peak_frequency = (b + 0.5) * s.radial_bin_width / s.principal_frequency;
    }
  }
  s.low_frequency_energy = low_count ? low_sum / low_count : nan;
  s.computed = true;
  return s;
}

PointSetAnalysis analyze_point_set(std::span<const Sample> samples, const Domain& domain,
                                   const AnalysisOptions& options) {
  if (!(domain.width > 0) || !(domain.height > 0) || !std::isfinite(domain.width) ||
      !std::isfinite(domain.height))
    throw InvalidArgument("analysis needs a domain with finite sides > 0");
  PointSetAnalysis a;
  a.domain = domain;
  a.r_min = samples.empty() ? nan : INFINITY;
  a.r_max = samples.empty() ? nan : 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    if (!domain.contains(s.x, s.y) || !(s.r > 0) || !std::isfinite(s.r))
      throw InvalidArgument("analysis: sample " + std::to_string(i) +
                            " is outside the domain or has no positive radius");
    a.r_min = std::min(a.r_min, s.r);
    a.r_max = std::max(a.r_max, s.r);
  }
  a.border = options.border >= 0 ? options.border : (samples.empty() ? 0 : 2 * a.r_max);
  const double b = a.border;
  auto is_interior = [&](Point2 p) {
    return p.x >= b && p.y >= b && p.x <= domain.width - b && p.y <= domain.height - b;
  };

  double sum_r2 = 0, interior_r2 = 0;
  std::size_t interior_points = 0;
  std::vector<char> interior(samples.size(), 0);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    sum_r2 += s.r * s.r;
    if (is_interior({s.x, s.y})) {
      interior[i] = 1;
      ++interior_points;
      interior_r2 += s.r * s.r;
    }
  }
  a.whole = density(samples.size(), sum_r2, domain.area());
  const double interior_area =
      std::max(0.0, domain.width - 2 * b) * std::max(0.0, domain.height - 2 * b);
  a.interior = density(interior_points, interior_r2, interior_area);

  a.angles_degrees = make_histogram(0, 180, options.angle_bin_degrees);
  a.edge_ratio = make_histogram(0, 3, options.edge_bin);
  a.voronoi_aspect = make_histogram(1, 3, options.aspect_bin);
  if (options.orientation_bins < 2) throw InvalidArgument("orientation needs at least 2 bins");
  a.orientation_degrees = make_histogram(0, 180, 180.0 / options.orientation_bins);

  const TriangleMesh mesh = delaunay_mesh(samples);
  const auto& v = mesh.vertices;
  const std::size_t triangles = mesh.triangles.size();
  std::vector<Point2> centers(triangles);
  for (std::size_t t = 0; t < triangles; ++t) {
    const auto& tri = mesh.triangles[t];
    centers[t] = circumcenter(v[tri[0]], v[tri[1]], v[tri[2]]);
  }

  MinMax separation, empty_circle, angle, edge, aspect;
  std::vector<double> farthest(samples.size(), 0.0), closest(samples.size(), INFINITY);
  std::vector<char> on_hull(samples.size(), 0);
  for (std::size_t t = 0; t < triangles; ++t) {
    const auto& tri = mesh.triangles[t];
    const Point2 c = centers[t];
    if (domain.contains(c.x, c.y)) {
      const double r = std::min({samples[tri[0]].r, samples[tri[1]].r, samples[tri[2]].r});
      empty_circle.add(distance(c, v[tri[0]]) / r);
    }
    for (int i = 0; i < 3; ++i)
      farthest[tri[i]] = std::max(farthest[tri[i]], distance(c, v[tri[i]]));
    if (interior[tri[0]] && interior[tri[1]] && interior[tri[2]]) {
      ++a.interior_triangles;
      for (int i = 0; i < 3; ++i) {
        const double deg = angle_degrees(v[tri[i]], v[tri[(i + 1) % 3]], v[tri[(i + 2) % 3]]);
        angle.add(deg);
        add(a.angles_degrees, deg);
      }
    }
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t n = mesh.neighbors[t][i];
      const std::uint32_t p = tri[(i + 1) % 3], q = tri[(i + 2) % 3];
      if (n == TriangleMesh::no_neighbor) {
        on_hull[p] = on_hull[q] = 1;
      } else {
        // The Voronoi edge dual to p q joins the two circumcenters.
        closest[p] = std::min(closest[p], distance_to_segment(v[p], c, centers[n]));
        closest[q] = std::min(closest[q], distance_to_segment(v[q], c, centers[n]));
      }
      if (n != TriangleMesh::no_neighbor && n < t) continue;  // each edge once
      const double length = distance(v[p], v[q]);
      const double ratio = length / std::min(samples[p].r, samples[q].r);
      separation.add(ratio);
      if (interior[p] && interior[q]) {
        ++a.interior_edges;
        edge.add(ratio);
        add(a.edge_ratio, ratio);
        double direction = std::atan2(v[q].y - v[p].y, v[q].x - v[p].x) * 180 / pi;
        if (direction < 0) direction += 180;
        if (direction >= 180) direction -= 180;
        add(a.orientation_degrees, direction);
      }
    }
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!interior[i] || on_hull[i] || !std::isfinite(closest[i]) || !(closest[i] > 0)) continue;
    ++a.voronoi_cells;
    const double ratio = farthest[i] / closest[i];
    aspect.add(ratio);
    add(a.voronoi_aspect, ratio);
  }
  a.min_separation = separation.min;
  a.max_empty_circle = empty_circle.max;
  a.min_angle_degrees = angle.min, a.max_angle_degrees = angle.max;
  a.min_edge_ratio = edge.min, a.max_edge_ratio = edge.max;
  a.min_voronoi_aspect = aspect.min, a.max_voronoi_aspect = aspect.max;

  const std::size_t directions = a.orientation_degrees.total();
  a.orientation_dof = options.orientation_bins - 1;
  if (directions > 0) {
    const double expected = double(directions) / options.orientation_bins;
    double chi2 = 0;
    for (std::size_t c : a.orientation_degrees.counts) chi2 += (c - expected) * (c - expected);
    a.orientation_chi_square = chi2 / expected;
    a.orientation_p_value = regularized_gamma_q(0.5 * a.orientation_dof, 0.5 * chi2 / expected);
  } else {
    a.orientation_chi_square = a.orientation_p_value = nan;
  }

  if (options.spectrum) {
    if (options.spectrum_interior_only && interior_area > 0 && b > 0) {
      std::vector<Sample> inner;
      inner.reserve(interior_points);
      for (std::size_t i = 0; i < samples.size(); ++i)
        if (interior[i]) inner.push_back({samples[i].x - b, samples[i].y - b, samples[i].r});
      a.spectrum = point_set_spectrum(inner, {domain.width - 2 * b, domain.height - 2 * b},
                                      options.spectrum_max_frequency);
    } else {
      a.spectrum = point_set_spectrum(samples, domain, options.spectrum_max_frequency);
    }
  }
  return a;
}

}  // namespace stipple
