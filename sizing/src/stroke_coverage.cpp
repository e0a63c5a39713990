#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "stipple/sizing/ink_dots.hpp"

namespace stipple::sizing {

std::vector<float> stroke_coverage(const std::vector<Polyline>& strokes, double width,
                                   int map_width, int map_height) {
  if (map_width <= 0 || map_height <= 0) throw InvalidArgument("strokes: empty map");
  if (!(std::isfinite(width) && width > 0)) throw InvalidArgument("strokes: width must be > 0");
  // Up to 8 x 8 sub-pixels, fewer for large photos (whose strokes are wider in their pixels):
  // the mask stays within 16 M bytes.
  const int kSub =
      std::clamp(int(std::sqrt(16e6 / (double(map_width) * double(map_height)))), 1, 8);
  // Each sub-pixel's centre is inside the stroke when it lies within width / 2 of a segment
  // (round joins and caps, as Cairo strokes them). A sampled test, not a rasterizer's
  // thick line: those come out up to a sub-pixel wider, which for hairlines is most of them.
  cv::Mat mask = cv::Mat::zeros(map_height * kSub, map_width * kSub, CV_8U);
  const double half = 0.5 * width, half2 = half * half;
  const double step = 1.0 / kSub;
  for (const Polyline& stroke : strokes) {
    for (std::size_t k = 0; k + 1 < stroke.size(); ++k) {  // a lone point draws nothing
      const Point2 a = stroke[k], b = stroke[k + 1];
      const double dx = b.x - a.x, dy = b.y - a.y, length2 = dx * dx + dy * dy;
      const int i0 = std::max(0, int(std::floor((std::min(a.x, b.x) - half) * kSub)));
      const int i1 = std::min(mask.cols - 1, int(std::ceil((std::max(a.x, b.x) + half) * kSub)));
      const int j0 = std::max(0, int(std::floor((std::min(a.y, b.y) - half) * kSub)));
      const int j1 = std::min(mask.rows - 1, int(std::ceil((std::max(a.y, b.y) + half) * kSub)));
      for (int j = j0; j <= j1; ++j) {
        auto* row = mask.ptr<std::uint8_t>(j);
        const double py = (j + 0.5) * step;
        for (int i = i0; i <= i1; ++i) {
          const double px = (i + 0.5) * step;
          double t = length2 > 0 ? ((px - a.x) * dx + (py - a.y) * dy) / length2 : 0.0;
          t = std::clamp(t, 0.0, 1.0);
          const double ex = px - (a.x + t * dx), ey = py - (a.y + t * dy);
          if (ex * ex + ey * ey < half2) row[i] = 255;
        }
      }
    }
  }
  cv::Mat coverage;
  cv::resize(mask, coverage, cv::Size(map_width, map_height), 0, 0, cv::INTER_AREA);
  std::vector<float> out(std::size_t(map_width) * map_height);
  for (int y = 0; y < map_height; ++y)
    for (int x = 0; x < map_width; ++x)
      out[std::size_t(y) * map_width + x] = coverage.at<std::uint8_t>(y, x) / 255.0f;
  return out;
}

void give_way_to_strokes(DarknessMap& darkness, const std::vector<Polyline>& strokes,
                         double width) {
  if (strokes.empty()) return;
  give_way_to_strokes(darkness, stroke_coverage(strokes, width, darkness.width, darkness.height));
}

void give_way_to_strokes(DarknessMap& darkness, std::span<const float> coverage) {
  if (coverage.size() != darkness.values.size())
    throw InvalidArgument("strokes: coverage and darkness maps of different sizes");
  for (std::size_t i = 0; i < coverage.size(); ++i) {
    const float s = coverage[i];
    float& d = darkness.values[i];
    d = s >= 1.0f ? 0.0f : std::max(0.0f, (d - s) / (1.0f - s));
  }
}

}  // namespace stipple::sizing
