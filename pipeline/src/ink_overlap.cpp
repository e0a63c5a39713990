#include "stipple/pipeline/ink_overlap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace stipple::pipeline {

double InkOverlap::fraction() const {
  std::size_t all = 0, over = 0;
  for (std::size_t k = 0; k < dots.size(); ++k) all += dots[k], over += overlapping[k];
  return all ? double(over) / double(all) : 0.0;
}

double InkOverlap::fraction(std::size_t ink) const {
  return ink < dots.size() && dots[ink] ? double(overlapping[ink]) / double(dots[ink]) : 0.0;
}

InkOverlap ink_overlap(const renderer::Drawing& drawing) {
  InkOverlap out;
  std::size_t inks = std::max<std::size_t>(1, drawing.inks.size());
  for (const renderer::Dot& d : drawing.dots) inks = std::max<std::size_t>(inks, d.ink + 1u);
  out.dots.assign(inks, 0);
  out.overlapping.assign(inks, 0);
  double rmax = 0;
  for (const renderer::Dot& d : drawing.dots) {
    ++out.dots[d.ink];
    if (std::isfinite(d.radius)) rmax = std::max(rmax, d.radius);
  }
  if (drawing.dots.empty() || !(rmax > 0)) return out;
  // Buckets of side 2 rmax: two dots that overlap lie in the same or adjacent buckets.
  const double side = 2 * rmax;
  const int columns = std::max(1, int(std::ceil(drawing.width / side)) + 1);
  const int rows = std::max(1, int(std::ceil(drawing.height / side)) + 1);
  const auto column = [&](double x) { return std::clamp(int(std::floor(x / side)), 0, columns - 1); };
  const auto row = [&](double y) { return std::clamp(int(std::floor(y / side)), 0, rows - 1); };
  std::vector<std::uint32_t> start(std::size_t(columns) * rows + 1, 0), order(drawing.dots.size());
  for (const renderer::Dot& d : drawing.dots) ++start[std::size_t(row(d.y)) * columns + column(d.x) + 1];
  for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
  std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < drawing.dots.size(); ++i) {
    const renderer::Dot& d = drawing.dots[i];
    order[next[std::size_t(row(d.y)) * columns + column(d.x)]++] = std::uint32_t(i);
  }
  const bool square = drawing.shape == renderer::DotShape::square;
  for (const renderer::Dot& a : drawing.dots) {
    const int ci = column(a.x), cj = row(a.y);
    bool found = false;
    for (int j = std::max(0, cj - 1); j <= std::min(rows - 1, cj + 1) && !found; ++j) {
      for (int i = std::max(0, ci - 1); i <= std::min(columns - 1, ci + 1) && !found; ++i) {
        const std::size_t b = std::size_t(j) * columns + i;
        for (std::uint32_t k = start[b]; k < start[b + 1] && !found; ++k) {
          const renderer::Dot& o = drawing.dots[order[k]];
          if (o.ink == a.ink) continue;
          const double reach = a.radius + o.radius;
          found = square ? std::abs(a.x - o.x) < reach && std::abs(a.y - o.y) < reach
                         : std::hypot(a.x - o.x, a.y - o.y) < reach;
        }
      }
    }
    if (found) ++out.overlapping[a.ink];
  }
  return out;
}

}  // namespace stipple::pipeline
