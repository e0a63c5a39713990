#include "stipple/sizing/separation.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "stipple/sampling/types.hpp"

namespace stipple::sizing {

namespace {

constexpr int kMaxInks = 16;
constexpr int kMaxWeights = kMaxInks + 1;  // the paper is weight 0
constexpr double kTikhonov = 1e-6;
constexpr int kGrid = 33;                         // nodes per axis of the table
constexpr std::uint32_t kGcrPiece = 0x80000000u;  // marks the cmyk model's exact pieces

void check_color(const std::array<double, 3>& c, const std::string& what) {
  for (double v : c) {
    if (!std::isfinite(v) || v < 0 || v > 1)
      throw InvalidArgument(what + " must have 3 components in [0, 1]");
  }
}

std::string lower(std::string s) {
  for (char& ch : s) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

// Solves A z = b for a dense m x m system (m <= kMaxWeights + 1) by Gaussian elimination with
// partial pivoting; A and b are overwritten. False if A is singular to working precision.
constexpr int kMaxKkt = kMaxWeights + 1;
bool solve_dense(int m, double (&a)[kMaxKkt][kMaxKkt], double (&b)[kMaxKkt], double tiny) {
  for (int col = 0; col < m; ++col) {
    int pivot = col;
    for (int r = col + 1; r < m; ++r)
      if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
    if (std::abs(a[pivot][col]) <= tiny) return false;
    if (pivot != col) {
      for (int c = 0; c < m; ++c) std::swap(a[col][c], a[pivot][c]);
      std::swap(b[col], b[pivot]);
    }
    for (int r = col + 1; r < m; ++r) {
      const double f = a[r][col] / a[col][col];
      if (f == 0) continue;
      for (int c = col; c < m; ++c) a[r][c] -= f * a[col][c];
      b[r] -= f * b[col];
    }
  }
  for (int r = m - 1; r >= 0; --r) {
    double s = b[r];
    for (int c = r + 1; c < m; ++c) s -= a[r][c] * b[c];
    b[r] = s / a[r][r];
  }
  return true;
}

// The separation problem for one set of inks, with everything that does not depend on the
// colour precomputed. Weights w (n = inks + 1 of them, w_0 the bare paper) lie on the simplex
// w >= 0, sum w = 1; the colour they show is E w (E's columns: paper, ink_1, ...).
class Separator {
 public:
  Separator(std::span<const SeparationInk> inks, const std::array<double, 3>& paper,
            const SeparationOptions& options)
      : n_(int(inks.size()) + 1), gcr_(options.gcr) {
    for (int c = 0; c < 3; ++c) {
      e_[c][0] = paper[c];
      for (int k = 1; k < n_; ++k) e_[c][k] = inks[k - 1].rgb[c];
    }
    // Q = E^T E + Tikhonov on the inks (not on the paper); lin = Tikhonov / 2 on the inks:
    // 1/2 w^T Q w + (lin - E^T x)^T w is half the objective documented in the header.
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j < n_; ++j) {
        q_[i][j] = e_[0][i] * e_[0][j] + e_[1][i] * e_[1][j] + e_[2][i] * e_[2][j];
      }
      if (i > 0) q_[i][i] += kTikhonov;
      lin_[i] = i > 0 ? kTikhonov / 2 : 0.0;
    }
    if (options.model == SeparationModel::cmyk) setup_gcr();
  }

  int inks() const { return n_ - 1; }

  // Writes the coverages of colour x (clamped to [0, 1]) into c (inks() values); returns an
  // identifier of the piece of colour space on which the solution is affine in x.
  // `hints` are pieces where the solution may lie (those of the grid cell's corners): trying
  // them first usually saves the iterations of the active-set method.
  std::uint32_t solve(const double (&xin)[3], double* c,
                      std::span<const std::uint32_t> hints = {}) const {
    double x[3];
    for (int i = 0; i < 3; ++i) x[i] = std::isnan(xin[i]) ? 0.0 : std::clamp(xin[i], 0.0, 1.0);
    double w[kMaxWeights];
    std::uint32_t piece = 0;
    if (!gcr_usable_ || !solve_gcr(x, w, piece)) {
      double g[kMaxWeights];
      gradient_at_zero(x, g);
      bool solved = false;
      for (std::uint32_t hint : hints) {
        if ((hint & kGcrPiece) == 0 && optimal_on(hint, g, w)) {
          piece = hint;
          solved = true;
          break;
        }
      }
      if (!solved) piece = solve_qp(g, w);
    }
    for (int k = 1; k < n_; ++k) c[k - 1] = std::clamp(w[k], 0.0, 1.0);
    return piece;
  }

 private:
  // Primal active-set method (Nocedal & Wright, Algorithm 16.3) for
  //   min 1/2 w^T Q w + g^T w   subject to  w >= 0, sum w = 1,
  // with g = lin - E^T x. Q is positive definite on the simplex's directions (sum d = 0:
  // d^T Q d >= Tikhonov sum_{k>0} d_k^2 > 0 unless d = 0), so every equality-constrained
  // subproblem has a unique solution and the minimum is unique. Returns the free set.
  std::uint32_t solve_qp(const double (&g)[kMaxWeights], double (&w)[kMaxWeights]) const {
    std::fill(w, w + kMaxWeights, 0.0);
    w[0] = 1.0;  // all paper: feasible
    std::uint32_t free = 1;
    for (int iter = 0; iter < 8 * n_ + 16; ++iter) {
      int f[kMaxWeights];
      double z[kMaxKkt];
      const int m = solve_subproblem(free, g, f, z);
      // Step towards the subproblem's solution; stop at the first weight that reaches 0.
      double t = 1.0;
      int blocking = -1;
      for (int r = 0; r < m; ++r) {
        if (z[r] < 0) {
          const double tr = w[f[r]] / (w[f[r]] - z[r]);
          if (tr < t) {
            t = tr;
            blocking = f[r];
          }
        }
      }
      if (blocking >= 0) {
        for (int r = 0; r < m; ++r) w[f[r]] += t * (z[r] - w[f[r]]);
        w[blocking] = 0.0;
        free &= ~(1u << blocking);
        continue;
      }
      for (int r = 0; r < m; ++r) w[f[r]] = z[r];
      const int enter = most_violated_bound(free, g, f, m, w, z[m]);
      if (enter < 0) break;
      free |= 1u << enter;
    }
    return free;
  }

  // g = lin - E^T x: the objective's gradient at w = 0.
  void gradient_at_zero(const double (&x)[3], double (&g)[kMaxWeights]) const {
    for (int i = 0; i < n_; ++i)
      g[i] = lin_[i] - (e_[0][i] * x[0] + e_[1][i] * x[1] + e_[2][i] * x[2]);
  }

  // The minimum over {sum w = 1, w_i = 0 outside `free`}: z[r] is the weight of index f[r],
  // z[m] the multiplier of the sum. Returns m, the size of the free set.
  int solve_subproblem(std::uint32_t free, const double (&g)[kMaxWeights], int (&f)[kMaxWeights],
                       double (&z)[kMaxKkt]) const {
    int m = 0;
    for (int i = 0; i < n_; ++i)
      if (free >> i & 1u) f[m++] = i;
    double a[kMaxKkt][kMaxKkt];
    for (int r = 0; r < m; ++r) {
      for (int s = 0; s < m; ++s) a[r][s] = q_[f[r]][f[s]];
      a[r][m] = 1.0;
      a[m][r] = 1.0;
      z[r] = -g[f[r]];
    }
    a[m][m] = 0.0;
    z[m] = 1.0;
    [[maybe_unused]] const bool ok = solve_dense(m + 1, a, z, 1e-300);
    assert(ok);
    return m;
  }

  // The bound w_i >= 0 (i outside `free`) with the most negative multiplier (Q w + g)_i + nu,
  // or -1 if none is negative: then w is optimal.
  int most_violated_bound(std::uint32_t free, const double (&g)[kMaxWeights],
                          const int (&f)[kMaxWeights], int m, const double (&w)[kMaxWeights],
                          double nu) const {
    int enter = -1;
    double most = -1e-13;
    for (int i = 0; i < n_; ++i) {
      if (free >> i & 1u) continue;
      double mult = g[i] + nu;
      for (int r = 0; r < m; ++r) mult += q_[i][f[r]] * w[f[r]];
      if (mult < most) {
        most = mult;
        enter = i;
      }
    }
    return enter;
  }

  // Whether the minimum lies on `free`: the subproblem's solution is non-negative and no
  // bound's multiplier is negative (the KKT conditions, which the unique minimum alone
  // meets). If so, w is that minimum.
  bool optimal_on(std::uint32_t free, const double (&g)[kMaxWeights],
                  double (&w)[kMaxWeights]) const {
    if (free == 0 || free >> n_ != 0) return false;
    int f[kMaxWeights];
    double z[kMaxKkt];
    const int m = solve_subproblem(free, g, f, z);
    for (int r = 0; r < m; ++r)
      if (z[r] < 0) return false;
    std::fill(w, w + kMaxWeights, 0.0);
    for (int r = 0; r < m; ++r) w[f[r]] = z[r];
    return most_violated_bound(free, g, f, m, w, z[m]) < 0;
  }

  // The cmyk model's exact solutions: with M = [E; 1 ... 1] of rank 4, the solutions of
  // M w = (x, 1) are w0 + t n (w0 = M^+ (x, 1), n spanning M's null space); w >= 0 bounds t to
  // an interval, on which c_K = w[4] is linear in t and gcr picks the point.
  void setup_gcr() {
    double m[4][5];
    for (int j = 0; j < 5; ++j) {
      for (int r = 0; r < 3; ++r) m[r][j] = e_[r][j];
      m[3][j] = 1.0;
    }
    // P = M^T (M M^T)^-1, column by column.
    double p[5][4];
    for (int col = 0; col < 4; ++col) {
      double a[kMaxKkt][kMaxKkt], b[kMaxKkt];
      for (int r = 0; r < 4; ++r) {
        for (int s = 0; s < 4; ++s) {
          double v = 0;
          for (int j = 0; j < 5; ++j) v += m[r][j] * m[s][j];
          a[r][s] = v;
        }
        b[r] = r == col ? 1.0 : 0.0;
      }
      if (!solve_dense(4, a, b, 1e-9)) return;  // inks and paper span less than 3-D
      for (int j = 0; j < 5; ++j) {
        p[j][col] = 0;
        for (int r = 0; r < 4; ++r) p[j][col] += m[r][j] * b[r];
      }
    }
    // N = I - P M projects onto the null space (rank 1): take its largest column.
    double best = 0;
    for (int col = 0; col < 5; ++col) {
      double v[5], norm = 0;
      for (int j = 0; j < 5; ++j) {
        v[j] = (j == col ? 1.0 : 0.0);
        for (int r = 0; r < 4; ++r) v[j] -= p[j][r] * m[r][col];
        norm += v[j] * v[j];
      }
      if (norm > best) {
        best = norm;
        for (int j = 0; j < 5; ++j) null_[j] = v[j] / std::sqrt(norm);
      }
    }
    // A black that does not move along the segment leaves gcr nothing to choose.
    if (best < 1e-12 || std::abs(null_[4]) < 1e-6) return;
    if (null_[4] < 0)
      for (double& v : null_) v = -v;  // c_K grows with t
    std::memcpy(pinv_, p, sizeof p);
    gcr_usable_ = true;
  }

  bool solve_gcr(const double (&x)[3], double (&w)[kMaxWeights], std::uint32_t& piece) const {
    const double rhs[4] = {x[0], x[1], x[2], 1.0};
    double w0[5];
    for (int j = 0; j < 5; ++j) {
      w0[j] = 0;
      for (int r = 0; r < 4; ++r) w0[j] += pinv_[j][r] * rhs[r];
    }
    double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
    int lo_at = -1, hi_at = -1;
    for (int j = 0; j < 5; ++j) {
      if (std::abs(null_[j]) < 1e-12) {
        if (w0[j] < -1e-12) return false;
        continue;
      }
      const double bound = -w0[j] / null_[j];
      if (null_[j] > 0 && bound > lo) {
        lo = bound;
        lo_at = j;
      } else if (null_[j] < 0 && bound < hi) {
        hi = bound;
        hi_at = j;
      }
    }
    // Out of gamut (no exact solution): least squares. The tolerance lets colours on the
    // gamut's surface, whose interval is one point, through.
    if (!(lo <= hi + 1e-12)) return false;
    const double t = lo > hi ? 0.5 * (lo + hi) : lo + gcr_ * (hi - lo);
    double sum = 0;
    for (int j = 0; j < 5; ++j) {
      w[j] = std::max(0.0, w0[j] + t * null_[j]);
      sum += w[j];
    }
    for (int j = 0; j < 5; ++j) w[j] /= sum;
    // On a piece with the same two binding bounds, w is affine in x. Bit 31 keeps these ids
    // apart from the least-squares free sets.
    piece = kGcrPiece | std::uint32_t(lo_at + 1) | std::uint32_t(hi_at + 1) << 4;
    return true;
  }

  int n_;
  double gcr_;
  double e_[3][kMaxWeights] = {};
  double q_[kMaxWeights][kMaxWeights] = {};
  double lin_[kMaxWeights] = {};
  bool gcr_usable_ = false;
  double pinv_[5][4] = {};
  double null_[5] = {};
};

void check_arguments(std::span<const SeparationInk> inks, const std::array<double, 3>& paper,
                     const SeparationOptions& options) {
  if (inks.empty()) throw InvalidArgument("a separation needs at least one ink");
  if (inks.size() > std::size_t(kMaxInks))
    throw InvalidArgument("a separation takes at most 16 inks, not " + std::to_string(inks.size()));
  for (const SeparationInk& ink : inks) check_color(ink.rgb, "ink '" + ink.name + "'");
  check_color(paper, "the paper colour");
  if (!std::isfinite(options.gcr) || options.gcr < 0 || options.gcr > 1)
    throw InvalidArgument("gcr must be in [0, 1]");
  if (options.mixing == Mixing::overprint && options.model != SeparationModel::cmyk)
    throw InvalidArgument("overprinted inks need the cmyk separation");
  if (options.model != SeparationModel::cmyk) return;
  if (inks.size() != 4)
    throw InvalidArgument("cmyk separation needs 4 inks (cyan, magenta, yellow, black), not " +
                          std::to_string(inks.size()));
  static const char* const names[4][3] = {{"cyan", "c", nullptr},
                                          {"magenta", "m", nullptr},
                                          {"yellow", "y", nullptr},
                                          {"black", "k", "key"}};
  static const char* const roles[4] = {"cyan", "magenta", "yellow", "black"};
  static const double primaries[4][3] = {{0, 1, 1}, {1, 0, 1}, {1, 1, 0}, {0, 0, 0}};
  for (int k = 0; k < 4; ++k) {
    const std::string name = lower(inks[k].name);
    bool named = false;
    for (const char* alias : names[k]) named = named || (alias && name == alias);
    if (named) continue;
    int nearest = 0;
    double nearest_d = std::numeric_limits<double>::infinity();
    for (int p = 0; p < 4; ++p) {
      double d = 0;
      for (int c = 0; c < 3; ++c)
        d += (inks[k].rgb[c] - primaries[p][c]) * (inks[k].rgb[c] - primaries[p][c]);
      if (d < nearest_d) {
        nearest_d = d;
        nearest = p;
      }
    }
    if (nearest != k)
      throw InvalidArgument(
          "cmyk separation needs the inks in the order cyan, magenta, yellow, "
          "black; ink " +
          std::to_string(k + 1) + " '" + inks[k].name + "' is not " + roles[k]);
  }
}


/// The overprint model's solution for one colour (separation.hpp, Mixing::overprint), for
/// the inks cyan, magenta, yellow, black in that order (check_arguments has checked it).
class OverprintSolver {
 public:
  OverprintSolver(std::span<const SeparationInk> inks, const std::array<double, 3>& paper,
                  double gcr)
      : gcr_(gcr) {
    for (int c = 0; c < 3; ++c) paper_[c] = paper[c];
    for (int k = 0; k < 4; ++k) {
      for (int c = 0; c < 3; ++c) {
        // A paper channel of 0 stays 0 whatever the inks: nothing to absorb there.
        const double tau = paper[c] > 0 ? std::clamp(inks[k].rgb[c] / paper[c], 0.0, 1.0) : 1.0;
        d_[k][c] = 1 - tau;
      }
    }
  }

  void solve(const double (&color)[3], double (&out)[4]) const {
    double t[3];
    for (int c = 0; c < 3; ++c)
      t[c] = paper_[c] > 0 ? std::clamp(color[c] / paper_[c], kFloor, 1.0) : 1.0;
    // Black: gcr of the most it can take, the share that leaves every channel reachable.
    double k_max = 1;
    for (int c = 0; c < 3; ++c)
      if (d_[3][c] > 0) k_max = std::min(k_max, (1 - t[c]) / d_[3][c]);
    k_max = std::max(0.0, k_max);
    double k = gcr_ * k_max;
    double a[3];
    if (!solve_cmy(t, k, a)) {
      // Inks that are not ideal: cyan, magenta and yellow cannot print every remainder that
      // black leaves. The blacks that can be completed form an interval; take its point
      // nearest to gcr's choice, found from the nearest of 33 trial blacks by bisection.
      double feasible = -1;
      for (int i = 0; i <= 32; ++i) {
        const double trial = k_max * i / 32;
        double b[3];
        if (solve_cmy(t, trial, b) && (feasible < 0 || std::abs(trial - k) < std::abs(feasible - k)))
          feasible = trial;
      }
      if (feasible >= 0) {
        double lo = feasible, hi = k;  // lo is feasible, hi is not
        for (int i = 0; i < 50; ++i) {
          const double mid = 0.5 * (lo + hi);
          double b[3];
          (solve_cmy(t, mid, b) ? lo : hi) = mid;
        }
        k = lo;
        solve_cmy(t, k, a);
      }
      // Else out of gamut: gcr's black and the clamped rest.
    }
    for (int j = 0; j < 3; ++j) out[j] = std::clamp(a[j], 0.0, 1.0);
    out[3] = k;
  }

  /// Cyan, magenta and yellow for the remainder of t after black k: sum_j ln(1 - a_j d_jc) =
  /// ln r_c, c = R, G, B, by Newton's method from the ideal-ink solution (ink j filters
  /// mostly channel j). True when it converges inside [0, 1]^3; a holds the last iterate.
  bool solve_cmy(const double (&t)[3], double k, double (&a)[3]) const {
    double r[3];
    for (int c = 0; c < 3; ++c) r[c] = std::clamp(t[c] / (1 - k * d_[3][c]), kFloor, 1.0);
    for (int j = 0; j < 3; ++j) a[j] = d_[j][j] > 0 ? (1 - r[j]) / d_[j][j] : 0.0;
    for (int iteration = 0; iteration < 30; ++iteration) {
      double f[3], jac[3][3];
      double worst = 0;
      for (int c = 0; c < 3; ++c) {
        f[c] = -std::log(r[c]);
        for (int j = 0; j < 3; ++j) {
          const double m = std::max(kFloor * kFloor, 1 - a[j] * d_[j][c]);
          f[c] += std::log(m);
          jac[c][j] = -d_[j][c] / m;
        }
        worst = std::max(worst, std::abs(f[c]));
      }
      if (worst < 1e-13) break;
      double step[3];
      if (!solve3(jac, f, step)) return false;
      for (int j = 0; j < 3; ++j) {
        // Never through the point where an ink would absorb all of a channel.
        double bound = 2;
        for (int c = 0; c < 3; ++c)
          if (d_[j][c] > 0) bound = std::min(bound, (1 - 1e-9) / d_[j][c]);
        a[j] = std::clamp(a[j] - step[j], -1.0, bound);
      }
    }
    constexpr double slack = 1e-9;
    for (int j = 0; j < 3; ++j)
      if (!(a[j] >= -slack && a[j] <= 1 + slack)) return false;
    // Converged?
    for (int c = 0; c < 3; ++c) {
      double product = 1;
      for (int j = 0; j < 3; ++j) product *= 1 - std::clamp(a[j], 0.0, 1.0) * d_[j][c];
      if (std::abs(product - r[c]) > 1e-9) return false;
    }
    return true;
  }

 private:
  // The darkest transmittance solved for, so that logarithms stay finite (a millionth of
  // the paper: full coverage comes back within 1e-6).
  static constexpr double kFloor = 1e-6;

  // x = m^-1 v by Cramer's rule; false when m is singular.
  static bool solve3(const double (&m)[3][3], const double (&v)[3], double (&x)[3]) {
    const auto det3 = [](const double (&a)[3][3]) {
      return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
             a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
             a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    };
    const double det = det3(m);
    if (!(std::abs(det) > 1e-12)) return false;
    for (int j = 0; j < 3; ++j) {
      double mj[3][3];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) mj[r][c] = c == j ? v[r] : m[r][c];
      x[j] = det3(mj) / det;
    }
    return true;
  }

  double gcr_;
  double paper_[3];
  double d_[4][3];
};

}  // namespace

std::array<double, 3> mix_inks(std::span<const double> coverage,
                               std::span<const SeparationInk> inks, std::array<double, 3> paper,
                               Mixing mixing) {
  if (coverage.size() != inks.size()) throw InvalidArgument("mix_inks needs one coverage per ink");
  std::array<double, 3> color = paper;
  if (mixing == Mixing::overprint) {
    for (std::size_t k = 0; k < inks.size(); ++k) {
      for (int c = 0; c < 3; ++c) {
        const double tau = paper[c] > 0 ? std::clamp(inks[k].rgb[c] / paper[c], 0.0, 1.0) : 1.0;
        color[c] *= 1 - coverage[k] * (1 - tau);
      }
    }
    return color;
  }
  for (std::size_t k = 0; k < inks.size(); ++k)
    for (int c = 0; c < 3; ++c) color[c] += coverage[k] * (inks[k].rgb[c] - paper[c]);
  return color;
}

std::vector<double> separate_color(std::array<double, 3> color, std::span<const SeparationInk> inks,
                                   std::array<double, 3> paper, const SeparationOptions& options) {
  check_arguments(inks, paper, options);
  const double x[3] = {color[0], color[1], color[2]};
  if (options.mixing == Mixing::overprint) {
    double c[4];
    OverprintSolver(inks, paper, options.gcr).solve(x, c);
    return {c, c + 4};
  }
  const Separator separator(inks, paper, options);
  std::vector<double> c(inks.size());
  separator.solve(x, c.data());
  return c;
}

namespace {

// Mixing::overprint: each pixel solved on its own (a closed form for black and three Newton
// steps or so for the rest), in parallel by rows; the result does not depend on the split.
std::vector<std::vector<float>> separate_overprint(const RgbImage& image,
                                                   std::span<const SeparationInk> inks,
                                                   std::array<double, 3> paper,
                                                   const SeparationOptions& options) {
  const OverprintSolver solver(inks, paper, options.gcr);
  const std::size_t width = std::size_t(image.width), rows = std::size_t(image.height);
  std::vector<std::vector<float>> maps(4);
  tbb::parallel_for(0, 4, [&](int k) { maps[k].resize(width * rows); });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows), [&](const auto& range) {
    float last[3] = {-1, -1, -1};
    double c[4] = {};
    for (std::size_t y = range.begin(); y != range.end(); ++y) {
      for (std::size_t x = 0; x < width; ++x) {
        const std::size_t i = y * width + x;
        const float* px = image.values.data() + i * 3;
        if (std::memcmp(px, last, sizeof last) != 0) {
          double color[3];
          for (int a = 0; a < 3; ++a)
            color[a] = std::isnan(px[a]) ? 0.0 : std::clamp(double(px[a]), 0.0, 1.0);
          solver.solve(color, c);
          std::memcpy(last, px, sizeof last);
        }
        for (int k = 0; k < 4; ++k) maps[k][i] = float(c[k]);
      }
    }
  });
  return maps;
}

}  // namespace

std::vector<std::vector<float>> separate(const RgbImage& image, std::span<const SeparationInk> inks,
                                         std::array<double, 3> paper,
                                         const SeparationOptions& options) {
  check_arguments(inks, paper, options);
  if (image.width < 0 || image.height < 0 ||
      image.values.size() != std::size_t(image.width) * std::size_t(image.height) * 3)
    throw InvalidArgument("an RGB image needs 3 values per pixel");
  if (options.mixing == Mixing::overprint) return separate_overprint(image, inks, paper, options);
  const Separator separator(inks, paper, options);
  const int nk = separator.inks();
  const std::size_t pixels = std::size_t(image.width) * std::size_t(image.height);
  // The maps are zeroed (their pages touched) one per thread: on large images that costs
  // as much as the separation.
  std::vector<std::vector<float>> maps(nk);
  tbb::parallel_for(0, nk, [&](int k) { maps[k].resize(pixels); });
  if (pixels == 0) return maps;

  // The table: coverages and piece ids at the nodes, node (r, g, b) at index
  // (r * kGrid + g) * kGrid + b. Each node is solved on its own, so the table does not
  // depend on how TBB splits the work.
  constexpr int nodes = kGrid * kGrid * kGrid;
  std::vector<float> table(std::size_t(nodes) * nk);
  std::vector<std::uint32_t> piece(nodes);
  tbb::parallel_for(tbb::blocked_range<int>(0, kGrid * kGrid), [&](const auto& range) {
    double c[kMaxInks];
    for (int rg = range.begin(); rg != range.end(); ++rg) {
      for (int b = 0; b < kGrid; ++b) {
        const int node = rg * kGrid + b;
        const double x[3] = {double(rg / kGrid) / (kGrid - 1), double(rg % kGrid) / (kGrid - 1),
                             double(b) / (kGrid - 1)};
        piece[node] = separator.solve(x, c);
        for (int k = 0; k < nk; ++k) table[std::size_t(node) * nk + k] = float(c[k]);
      }
    }
  });
  // A cell is affine when its eight corners lie on one piece: pieces are convex, so the whole
  // cell does and trilinear interpolation is exact there.
  constexpr int cells_per_axis = kGrid - 1;
  std::vector<std::uint8_t> affine(cells_per_axis * cells_per_axis * cells_per_axis);
  for (int r = 0; r < cells_per_axis; ++r) {
    for (int g = 0; g < cells_per_axis; ++g) {
      for (int b = 0; b < cells_per_axis; ++b) {
        const int base = (r * kGrid + g) * kGrid + b;
        const std::uint32_t id = piece[base];
        bool same = true;
        for (int corner = 1; corner < 8; ++corner) {
          const int node =
              base + (corner >> 2) * kGrid * kGrid + (corner >> 1 & 1) * kGrid + (corner & 1);
          same = same && piece[node] == id;
        }
        affine[(r * cells_per_axis + g) * cells_per_axis + b] = same;
      }
    }
  }

  const std::size_t rows = std::size_t(image.height), width = std::size_t(image.width);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows), [&](const auto& range) {
    // The last exactly solved colour: photos repeat colours in runs.
    float last[3] = {-1, -1, -1};
    double last_c[kMaxInks] = {};
    double c[kMaxInks];
    for (std::size_t y = range.begin(); y != range.end(); ++y) {
      for (std::size_t x = 0; x < width; ++x) {
        const std::size_t i = y * width + x;
        const float* px = image.values.data() + i * 3;
        int cell[3];
        double f[3];
        for (int a = 0; a < 3; ++a) {
          const float v = std::isnan(px[a]) ? 0.0f : std::clamp(px[a], 0.0f, 1.0f);
          const double s = double(v) * cells_per_axis;
          cell[a] = std::min(int(s), cells_per_axis - 1);
          f[a] = s - cell[a];
        }
        if (affine[(cell[0] * cells_per_axis + cell[1]) * cells_per_axis + cell[2]]) {
          const int base = (cell[0] * kGrid + cell[1]) * kGrid + cell[2];
          std::fill(c, c + nk, 0.0);
          for (int corner = 0; corner < 8; ++corner) {
            const int dr = corner >> 2, dg = corner >> 1 & 1, db = corner & 1;
            const double weight =
                (dr ? f[0] : 1 - f[0]) * (dg ? f[1] : 1 - f[1]) * (db ? f[2] : 1 - f[2]);
            const float* node =
                table.data() + std::size_t(base + dr * kGrid * kGrid + dg * kGrid + db) * nk;
            for (int k = 0; k < nk; ++k) c[k] += weight * node[k];
          }
        } else {
          if (std::memcmp(px, last, sizeof last) != 0) {
            const double xc[3] = {px[0], px[1], px[2]};
            const int base = (cell[0] * kGrid + cell[1]) * kGrid + cell[2];
            std::uint32_t hints[8];
            int nh = 0;
            for (int corner = 0; corner < 8; ++corner) {
              const std::uint32_t id = piece[base + (corner >> 2) * kGrid * kGrid +
                                             (corner >> 1 & 1) * kGrid + (corner & 1)];
              if (std::find(hints, hints + nh, id) == hints + nh) hints[nh++] = id;
            }
            separator.solve(xc, last_c, std::span(hints, nh));
            std::memcpy(last, px, sizeof last);
          }
          std::copy(last_c, last_c + nk, c);
        }
        double sum = 0;
        for (int k = 0; k < nk; ++k) sum += c[k];
        const double scale = sum > 1 ? 1 / sum : 1.0;
        for (int k = 0; k < nk; ++k) maps[k][i] = float(std::clamp(c[k] * scale, 0.0, 1.0));
      }
    }
  });
  return maps;
}

void cover_for_overlap(std::vector<std::vector<float>>& coverage) {
  if (coverage.empty()) return;
  const std::size_t n = coverage.front().size();
  for (const auto& map : coverage)
    if (map.size() != n) throw InvalidArgument("cover_for_overlap: maps of different sizes");
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1 << 14),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        double later = 0;  // the share the later inks show
                        for (std::size_t k = coverage.size(); k-- > 0;) {
                          const double c = std::clamp(double(coverage[k][i]), 0.0, 1.0);
                          const double free = 1.0 - later;
                          coverage[k][i] = float(free > 1e-9 ? std::min(1.0, c / free) : 0.0);
                          later = std::min(1.0, later + c);
                        }
                      }
                    });
}

}  // namespace stipple::sizing
