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
  const int kSub = std::clamp(
      int(std::sqrt(16e6 / (double(map_width) * double(map_height)))), 1, 8);
  constexpr int kShift = 4;  // cv::polylines' fixed-point bits: 1/16 sub-pixel
  cv::Mat mask = cv::Mat::zeros(map_height * kSub, map_width * kSub, CV_8U);
  const int thickness = std::max(1, int(std::lround(width * kSub)));
  std::vector<cv::Point> points;
  for (const Polyline& stroke : strokes) {
    points.clear();
    for (const Point2& p : stroke)
      points.emplace_back(int(std::lround(p.x * kSub * (1 << kShift) - 0.5 * (1 << kShift))),
                          int(std::lround(p.y * kSub * (1 << kShift) - 0.5 * (1 << kShift))));
    if (points.size() >= 2)
      cv::polylines(mask, points, false, cv::Scalar(255), thickness, cv::LINE_8, kShift);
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
  const std::vector<float> s = stroke_coverage(strokes, width, darkness.width, darkness.height);
  for (std::size_t i = 0; i < s.size(); ++i) {
    float& d = darkness.values[i];
    d = s[i] >= 1.0f ? 0.0f : std::max(0.0f, (d - s[i]) / (1.0f - s[i]));
  }
}

}  // namespace stipple::sizing
