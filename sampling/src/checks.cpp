// The exact checks. This is one of the few translation units that sees CGAL.

#include "stipple/sampling/checks.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Regular_triangulation_face_base_2.h>
#include <CGAL/Regular_triangulation_vertex_base_2.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace stipple {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<
    std::size_t, Kernel, CGAL::Regular_triangulation_vertex_base_2<Kernel>>;
using FaceBase = CGAL::Regular_triangulation_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using RegularTriangulation = CGAL::Regular_triangulation_2<Kernel, Tds>;
using WeightedPoint = RegularTriangulation::Weighted_point;
using BarePoint = Kernel::Point_2;

/// A uniform grid over the samples' bounding box, in compressed rows (cells sorted).
class PointGrid {
 public:
  explicit PointGrid(std::span<const Sample> samples) : samples_(samples) {
    if (samples.empty()) return;
    double min_r = std::numeric_limits<double>::infinity();
    x0_ = y0_ = std::numeric_limits<double>::infinity();
    double x1 = -x0_, y1 = -y0_;
    for (const Sample& s : samples) {
      x0_ = std::min(x0_, s.x), y0_ = std::min(y0_, s.y);
      x1 = std::max(x1, s.x), y1 = std::max(y1, s.y);
      min_r = std::min(min_r, s.r);
    }
    const double spread = std::max(x1 - x0_, y1 - y0_);
    // About one sample a cell for a dense set, never more cells than samples times four.
    cell_ = std::max(min_r, std::sqrt((x1 - x0_) * (y1 - y0_) / double(samples.size())));
    cell_ = std::max({cell_, spread / 4096.0, 1e-300});
    columns_ = static_cast<int>((x1 - x0_) / cell_) + 1;
    rows_ = static_cast<int>((y1 - y0_) / cell_) + 1;
    start_.assign(std::size_t(columns_) * rows_ + 1, 0);
    std::vector<std::uint32_t> cell_of(samples.size());
    for (std::size_t k = 0; k < samples.size(); ++k) {
      cell_of[k] = static_cast<std::uint32_t>(std::size_t(row_of(samples[k].y)) * columns_ +
                                              column_of(samples[k].x));
      ++start_[cell_of[k] + 1];
    }
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    order_.resize(samples.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < samples.size(); ++k) {
      order_[fill[cell_of[k]]++] = static_cast<std::uint32_t>(k);
    }
  }

  /// Calls f(j) for every sample j within the square of half-side `reach` around (x, y).
  template <class F>
  void for_each_near(double x, double y, double reach, F&& f) const {
    if (samples_.empty()) return;
    const int i0 = column_of(x - reach), i1 = column_of(x + reach);
    const int j0 = row_of(y - reach), j1 = row_of(y + reach);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const std::size_t cell = std::size_t(j) * columns_ + i;
        for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) f(order_[k]);
      }
    }
  }

 private:
  int column_of(double x) const {
    const double c = std::floor((x - x0_) / cell_);
    return c < 0 ? 0 : (c >= columns_ ? columns_ - 1 : static_cast<int>(c));
  }
  int row_of(double y) const {
    const double c = std::floor((y - y0_) / cell_);
    return c < 0 ? 0 : (c >= rows_ ? rows_ - 1 : static_cast<int>(c));
  }

  std::span<const Sample> samples_;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  int columns_ = 0, rows_ = 0;
  std::vector<std::uint32_t> start_, order_;
};

bool in_conflict(const Sample& a, const Sample& b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  const double m = std::min(a.r, b.r);
  return dx * dx + dy * dy < m * m;
}

double power(double px, double py, const Sample& s) {
  const double dx = px - s.x, dy = py - s.y;
  return dx * dx + dy * dy - s.r * s.r;
}

/// The power center of three weighted points (equal power to all three), relative to `a`
/// for accuracy. Returns false for (numerically) collinear centers.
bool power_center(const Sample& a, const Sample& b, const Sample& c, double& x, double& y) {
  const double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
  const double det = 2 * (bx * cy - by * cx);
  if (det == 0) return false;
  const double kb = bx * bx + by * by - b.r * b.r + a.r * a.r;
  const double kc = cx * cx + cy * cy - c.r * c.r + a.r * a.r;
  x = a.x + (kb * cy - kc * by) / det;
  y = a.y + (bx * kc - cx * kb) / det;
  return std::isfinite(x) && std::isfinite(y);
}

class CoverageChecker {
 public:
  CoverageChecker(std::span<const Sample> samples, const Domain& domain)
      : samples_(samples), domain_(domain) {}

  CoverageReport run() {
    std::vector<std::pair<WeightedPoint, std::size_t>> points;
    points.reserve(samples_.size());
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      const Sample& s = samples_[k];
      points.emplace_back(WeightedPoint(BarePoint(s.x, s.y), s.r * s.r), k);
    }
    RegularTriangulation rt(points.begin(), points.end());
    report_.hidden = samples_.size() - rt.number_of_vertices();

    // The four corners, owned by their nearest vertex in power distance.
    const double corners[4][2] = {
        {0, 0}, {domain_.width, 0}, {0, domain_.height}, {domain_.width, domain_.height}};
    for (const auto& c : corners) {
      if (rt.number_of_vertices() == 0) {
        check(c[0], c[1], nullptr);
        continue;
      }
      const auto v = rt.nearest_power_vertex(BarePoint(c[0], c[1]));
      check(c[0], c[1], &samples_[v->info()]);
    }
    if (rt.dimension() == 2) {
      for (auto f = rt.finite_faces_begin(); f != rt.finite_faces_end(); ++f) {
        const Sample& a = samples_[f->vertex(0)->info()];
        double x, y;
        if (power_center(a, samples_[f->vertex(1)->info()], samples_[f->vertex(2)->info()], x,
                         y) &&
            domain_.contains(x, y)) {
          check(x, y, &a);
        }
      }
    }
    if (rt.dimension() >= 1) {
      for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
        check_edge_crossings(rt, *e);
      }
    }
    return report_;
  }

 private:
  void check(double x, double y, const Sample* owner) {
    ++report_.vertices_checked;
    if (owner && power(x, y, *owner) < 0) return;
    ++report_.uncovered;
    if (report_.examples.size() < 16) report_.examples.push_back({x, y});
  }

  /// The dual of edge (a, b) is the part of their power bisector between the power centers
  /// of the two faces beside it (a ray for a hull edge, a line in dimension 1). Every point
  /// where it crosses a side of the domain is a vertex of both clipped cells.
  void check_edge_crossings(const RegularTriangulation& rt, const RegularTriangulation::Edge& e) {
    const auto f = e.first;
    const int i = e.second;
    const Sample& a = samples_[f->vertex(rt.ccw(i))->info()];
    const Sample& b = samples_[f->vertex(rt.cw(i))->info()];
    const double vx = b.x - a.x, vy = b.y - a.y;
    const double len2 = vx * vx + vy * vy;
    if (len2 == 0) return;
    // A point of the bisector on the line ab, and the bisector's direction (left of a->b).
    const double t = 0.5 + (a.r * a.r - b.r * b.r) / (2 * len2);
    const double px = a.x + t * vx, py = a.y + t * vy;
    const double dx = -vy, dy = vx;
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    if (rt.dimension() == 2) {
      // f lies left of a->b, its neighbor g right of it; the bisector runs from g's center
      // (right, low parameter) to f's center (left, high parameter).
      const auto g = f->neighbor(i);
      auto parameter = [&](RegularTriangulation::Face_handle face, double& out) {
        double cx, cy;
        if (!power_center(samples_[face->vertex(0)->info()], samples_[face->vertex(1)->info()],
                          samples_[face->vertex(2)->info()], cx, cy)) {
          return false;
        }
        out = ((cx - px) * dx + (cy - py) * dy) / len2;
        return true;
      };
      double s;
      if (!rt.is_infinite(f) && parameter(f, s)) hi = s;
      if (!rt.is_infinite(g) && parameter(g, s)) lo = s;
      if (lo > hi) std::swap(lo, hi);  // rounding in near-degenerate faces
    }
    auto try_side = [&](double s, bool vertical_side, double fixed, double extent) {
      if (!(s >= lo && s <= hi)) return;
      const double x = vertical_side ? fixed : px + s * dx;
      const double y = vertical_side ? py + s * dy : fixed;
      const double along = vertical_side ? y : x;
      if (along < 0 || along > extent) return;
      check(x, y, &a);
    };
    if (dx != 0) {
      try_side((0 - px) / dx, true, 0, domain_.height);
      try_side((domain_.width - px) / dx, true, domain_.width, domain_.height);
    }
    if (dy != 0) {
      try_side((0 - py) / dy, false, 0, domain_.width);
      try_side((domain_.height - py) / dy, false, domain_.height, domain_.width);
    }
  }

  std::span<const Sample> samples_;
  Domain domain_;
  CoverageReport report_;
};

}  // namespace

std::vector<IndexPair> find_conflicts(std::span<const Sample> samples) {
  std::vector<IndexPair> pairs;
  const PointGrid grid(samples);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    // A conflict is closer than min(r_i, r_j) <= r_i, so a search of radius r_i finds all.
    grid.for_each_near(s.x, s.y, s.r, [&](std::uint32_t j) {
      if (j > i && in_conflict(s, samples[j])) pairs.emplace_back(i, j);
    });
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

std::vector<IndexPair> find_conflicts_brute_force(std::span<const Sample> samples) {
  std::vector<IndexPair> pairs;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    for (std::size_t j = i + 1; j < samples.size(); ++j) {
      if (in_conflict(samples[i], samples[j])) pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

CoverageReport uncovered_power_vertices(std::span<const Sample> samples, const Domain& domain) {
  return CoverageChecker(samples, domain).run();
}

std::size_t uncovered_probe_points(std::span<const Sample> samples, const Domain& domain,
                                   int n) {
  std::size_t uncovered = 0;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = domain.width * i / n, y = domain.height * j / n;
      const bool hit = std::any_of(samples.begin(), samples.end(),
                                   [&](const Sample& s) { return power(x, y, s) < 0; });
      if (!hit) ++uncovered;
    }
  }
  return uncovered;
}

}  // namespace stipple
