// Chew's first algorithm and Ungor's off-centers over a rectangle (see the header for the
// border treatment and the guarantees). CGAL stays in this translation unit.

#include "stipple/sampling/delaunay_refinement.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <string>

#include "stipple/sampling/random.hpp"

namespace stipple {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangulation = CGAL::Delaunay_triangulation_2<Kernel>;
using Point = Kernel::Point_2;
using VertexHandle = Triangulation::Vertex_handle;
using FaceHandle = Triangulation::Face_handle;

double squared(double v) {
  return v * v;
}

double squared_distance(const Point& a, const Point& b) {
  return squared(a.x() - b.x()) + squared(a.y() - b.y());
}

/// A triangle waiting for refinement. Faces are recycled by CGAL, so an entry names its three
/// vertices (never removed) and is dropped when they no longer form a face.
struct BadTriangle {
  double key;
  std::uint64_t tie;
  VertexHandle v[3];
  bool operator<(const BadTriangle& other) const {
    if (key != other.key) return key < other.key;
    return tie < other.tie;
  }
};

/// n + 1 points per side (see the header): spacing in [r, 2r), at most sqrt(3) r if possible.
int side_segments(double length, double r) {
  const double by_lattice = std::ceil(length / (std::sqrt(3.0) * r));
  const double by_separation = std::floor(length / r);
  return static_cast<int>(std::max(1.0, std::min(by_lattice, by_separation)));
}

class Refiner {
 public:
  Refiner(const Domain& domain, double r, const DelaunayRefinementOptions& options)
      : domain_(domain),
        r_(r),
        r2_(r * r),
        options_(options),
        rng_(Rng::derive(options.seed, 0x44520000)),
        expected_count_(std::max(1.0, 0.8 * domain.area() / (r * r))) {}

  std::vector<Sample> run() {
    seed_border();
    for (auto face = tri_.finite_faces_begin(); face != tri_.finite_faces_end(); ++face)
      consider(face);
    while (!queue_.empty()) {
      const BadTriangle bad = queue_.top();
      queue_.pop();
      FaceHandle face;
      if (!tri_.is_face(bad.v[0], bad.v[1], bad.v[2], face)) continue;
      refine(face);
    }
    if (options_.progress) options_.progress(1.0);
    std::vector<Sample> samples;
    samples.reserve(order_.size());
    for (const VertexHandle& v : order_) samples.push_back({v->point().x(), v->point().y(), r_});
    return samples;
  }

 private:
  void seed_border() {
    const double w = domain_.width, h = domain_.height;
    const int nx = side_segments(w, r_), ny = side_segments(h, r_);
    std::vector<Point> border;
    for (int i = 0; i <= nx; ++i) {
      // The last point is the corner itself, not i * (w / nx), which may round off the domain.
      const double x = i == nx ? w : i * (w / nx);
      border.emplace_back(x, 0.0);
      border.emplace_back(x, h);
    }
    for (int j = 1; j < ny; ++j) {
      const double y = j * (h / ny);
      border.emplace_back(0.0, y);
      border.emplace_back(w, y);
    }
    for (const Point& p : border) order_.push_back(tri_.insert(p));
  }

  /// Queues `face` when its circumcenter lies in the closed domain at distance >= r from the
  /// vertices: the only places the rectangle may still be uncovered (see the header).
  void consider(FaceHandle face) {
    const Point& a = face->vertex(0)->point();
    const Point c = CGAL::circumcenter(a, face->vertex(1)->point(), face->vertex(2)->point());
    if (!domain_.contains(c.x(), c.y())) return;
    const double radius2 = squared_distance(c, a);
    if (radius2 < r2_) return;
    // The queue pops the largest key first.
    double key = 0;
    switch (options_.order) {
      case RefinementOrder::fifo:
        key = -double(serial_++);
        break;
      case RefinementOrder::lifo:
        key = double(serial_++);
        break;
      case RefinementOrder::largest_first:
        key = radius2;
        break;
      case RefinementOrder::smallest_first:
        key = -radius2;
        break;
      case RefinementOrder::random:
        key = rng_.uniform();
        break;
    }
    queue_.push({key, rng_.next(), {face->vertex(0), face->vertex(1), face->vertex(2)}});
  }

  bool far_from_every_sample(const Point& p, FaceHandle hint) const {
    const VertexHandle nearest = tri_.nearest_vertex(p, hint);
    return squared_distance(nearest->point(), p) >= r2_;
  }

  /// Ungor's off-center of a bad triangle, or its circumcenter when that is nearer.
  Point insertion_point(FaceHandle face, const Point& circumcenter) const {
    if (!options_.off_centers) return circumcenter;
    int shortest = 0;  // index of the vertex opposite the shortest edge
    double shortest2 = INFINITY;
    for (int i = 0; i < 3; ++i) {
      const double e2 =
          squared_distance(face->vertex((i + 1) % 3)->point(), face->vertex((i + 2) % 3)->point());
      if (e2 < shortest2) shortest2 = e2, shortest = i;
    }
    const Point& p = face->vertex((shortest + 1) % 3)->point();
    const Point& q = face->vertex((shortest + 2) % 3)->point();
    const double mx = 0.5 * (p.x() + q.x()), my = 0.5 * (p.y() + q.y());
    const double to_center =
        std::sqrt(squared(circumcenter.x() - mx) + squared(circumcenter.y() - my));
    const double half_edge2 = 0.25 * shortest2;
    const double rho = (1.0 - 1e-9) * r_;
    if (!(to_center > 0) || half_edge2 >= rho * rho) return circumcenter;
    // o at height h on the bisector gives p q o the circumradius (h^2 + a^2) / (2h) = rho.
    const double height = rho + std::sqrt(rho * rho - half_edge2);
    if (height >= to_center) return circumcenter;
    const double t = height / to_center;
    const Point off(mx + t * (circumcenter.x() - mx), my + t * (circumcenter.y() - my));
    if (!domain_.contains(off.x(), off.y()) || !far_from_every_sample(off, face))
      return circumcenter;
    return off;
  }

  void refine(FaceHandle face) {
    const Point c = CGAL::circumcenter(face->vertex(0)->point(), face->vertex(1)->point(),
                                       face->vertex(2)->point());
    // The circumdisk is empty, so c is about R >= r from every sample; rounding can make it a
    // hair nearer, and then c is covered in the very arithmetic the checks use.
    if (!far_from_every_sample(c, face)) return;
    const Point o = insertion_point(face, c);
    const VertexHandle v = tri_.insert(o, face);
    order_.push_back(v);
    // Every face created by an insertion is incident to the new vertex.
    Triangulation::Face_circulator f = tri_.incident_faces(v), end = f;
    do {
      if (!tri_.is_infinite(f)) consider(f);
    } while (++f != end);
    if (options_.progress && order_.size() % 4096 == 0)
      options_.progress(std::min(0.99, static_cast<double>(order_.size()) / expected_count_));
  }

  Domain domain_;
  double r_, r2_;
  const DelaunayRefinementOptions& options_;
  Rng rng_;
  double expected_count_;
  Triangulation tri_;
  std::vector<VertexHandle> order_;
  std::priority_queue<BadTriangle> queue_;
  std::uint64_t serial_ = 0;  // queue position for fifo and lifo
};

}  // namespace

std::vector<Sample> delaunay_refinement_sample(const Domain& domain, double r,
                                               const DelaunayRefinementOptions& options) {
  const bool finite =
      std::isfinite(domain.width) && std::isfinite(domain.height) && std::isfinite(r);
  if (!finite || !(domain.width > 0) || !(domain.height > 0) || !(r > 0))
    throw InvalidArgument("Delaunay refinement needs a finite domain and radius > 0");
  if (r > std::min(domain.width, domain.height))
    throw InvalidArgument("Delaunay refinement needs r (" + std::to_string(r) +
                          ") at most the shorter side of the domain");
  return Refiner(domain, r, options).run();
}

}  // namespace stipple
