#include "stipple/renderer/pen_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

namespace stipple::renderer {

namespace {

// Index of cell (x, y) along the Hilbert curve of an n x n grid, n a power of two.
std::uint64_t hilbert_index(std::uint32_t n, std::uint32_t x, std::uint32_t y) {
  std::uint64_t d = 0;
  for (std::uint32_t s = n / 2; s > 0; s /= 2) {
    const std::uint32_t rx = (x & s) ? 1 : 0;
    const std::uint32_t ry = (y & s) ? 1 : 0;
    d += std::uint64_t(s) * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = s - 1 - x;
        y = s - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

}  // namespace

std::vector<std::size_t> hilbert_order(std::span<const Dot> dots, double width, double height) {
  constexpr std::uint32_t n = 1u << 16;
  const double side = std::max({width, height, 1e-12});
  std::vector<std::pair<std::uint64_t, std::size_t>> keyed(dots.size());
  for (std::size_t i = 0; i < dots.size(); ++i) {
    auto cell = [&](double v) {
      return std::uint32_t(std::clamp(v / side * n, 0.0, double(n - 1)));
    };
    keyed[i] = {hilbert_index(n, cell(dots[i].x), cell(dots[i].y)), i};
  }
  std::sort(keyed.begin(), keyed.end());  // ties broken by index: deterministic
  std::vector<std::size_t> order(dots.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) order[i] = keyed[i].second;
  return order;
}

double travel_length(std::span<const Dot> dots, std::span<const std::size_t> order) {
  double length = 0;
  for (std::size_t i = 1; i < order.size(); ++i) {
    const Dot& a = dots[order[i - 1]];
    const Dot& b = dots[order[i]];
    length += std::hypot(b.x - a.x, b.y - a.y);
  }
  return length;
}

void order_for_plotting(Drawing& drawing) {
  const auto order = hilbert_order(drawing.dots, drawing.width, drawing.height);
  std::vector<Dot> dots(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) dots[i] = drawing.dots[order[i]];
  drawing.dots = std::move(dots);

  // Greedy nearest end: quadratic in the number of strokes, which stays in the hundreds or
  // low thousands after short fragments are dropped.
  std::vector<Stroke>& strokes = drawing.strokes;
  std::vector<Stroke> ordered;
  ordered.reserve(strokes.size());
  std::vector<bool> used(strokes.size(), false);
  stipple::Point2 pen{0, 0};
  for (std::size_t k = 0; k < strokes.size(); ++k) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_i = 0;
    bool reverse = false;
    for (std::size_t i = 0; i < strokes.size(); ++i) {
      if (used[i] || strokes[i].empty()) continue;
      const auto& s = strokes[i];
      const double d0 = std::hypot(s.front().x - pen.x, s.front().y - pen.y);
      const double d1 = std::hypot(s.back().x - pen.x, s.back().y - pen.y);
      if (d0 < best) best = d0, best_i = i, reverse = false;
      if (d1 < best) best = d1, best_i = i, reverse = true;
    }
    if (best == std::numeric_limits<double>::infinity()) break;
    used[best_i] = true;
    Stroke s = std::move(strokes[best_i]);
    if (reverse) std::reverse(s.begin(), s.end());
    pen = s.back();
    ordered.push_back(std::move(s));
  }
  strokes = std::move(ordered);
}

}  // namespace stipple::renderer
