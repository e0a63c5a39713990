#include "stipple/sizing/edges.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace stipple::sizing {

namespace {

// 8-neighborhood, the 4-connected ones first: a walk prefers them, so that a staircase of
// pixels is followed step by step instead of cutting its corners and leaving them as specks.
constexpr int kDx[8] = {1, 0, -1, 0, 1, -1, -1, 1};
constexpr int kDy[8] = {0, 1, 0, -1, 1, 1, -1, -1};

}  // namespace

std::vector<Polyline> trace_edge_pixels(const std::vector<unsigned char>& mask, int width,
                                        int height) {
  std::vector<Polyline> strokes;
  const auto index = [width](int x, int y) { return std::size_t(y) * width + x; };
  const auto on = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < width && y < height && mask[index(x, y)] != 0;
  };
  std::vector<unsigned char> visited(mask.size(), 0);
  const auto degree = [&](int x, int y) {
    int d = 0;
    for (int k = 0; k < 8; ++k) d += on(x + kDx[k], y + kDy[k]);
    return d;
  };

  const auto walk = [&](int x, int y) {
    Polyline stroke;
    // Join a stroke that starts beside an already traced pixel (a junction) to it.
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (on(nx, ny) && visited[index(nx, ny)]) {
        stroke.push_back({nx + 0.5, ny + 0.5});
        break;
      }
    }
    for (;;) {
      visited[index(x, y)] = 1;
      stroke.push_back({x + 0.5, y + 0.5});
      int next = -1;
      for (int k = 0; k < 8 && next < 0; ++k) {
        const int nx = x + kDx[k], ny = y + kDy[k];
        if (on(nx, ny) && !visited[index(nx, ny)]) next = k;
      }
      if (next < 0) break;
      x += kDx[next];
      y += kDy[next];
    }
    if (stroke.size() >= 2) strokes.push_back(std::move(stroke));
  };

  // Open strokes from their ends first, then whatever is left (closed loops, junction
  // branches) from its first pixel in raster order.
  for (int pass = 0; pass < 2; ++pass) {
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        if (!on(x, y) || visited[index(x, y)]) continue;
        if (pass == 0 && degree(x, y) != 1) continue;
        walk(x, y);
      }
    }
  }
  return strokes;
}

std::vector<Polyline> detect_edges(const GrayImage& image, const EdgeOptions& o) {
  if (image.empty()) throw InvalidArgument("edges: empty image");
  if (o.working_size < 8 || !(o.blur_sigma >= 0) || !(o.high_quantile > 0) ||
      !(o.high_quantile < 1) || !(o.low_ratio > 0) || !(o.low_ratio <= 1) ||
      !(o.min_length >= 0) || !(o.simplify >= 0)) {
    throw InvalidArgument("edges: options out of range");
  }
  // Edges are a perceptual matter: find them on sRGB-encoded values, 8 bits as Canny wants.
  cv::Mat gray(image.height, image.width, CV_8U);
  for (int y = 0; y < image.height; ++y) {
    auto* row = gray.ptr<unsigned char>(y);
    for (int x = 0; x < image.width; ++x)
      row[x] = static_cast<unsigned char>(std::lround(255.0 * linear_to_srgb(image.at(x, y))));
  }
  const double scale =
      std::min(1.0, double(o.working_size) / double(std::max(image.width, image.height)));
  if (scale < 1.0) {
    cv::Mat small;
    cv::resize(gray, small,
               cv::Size(std::max(1, int(std::lround(image.width * scale))),
                        std::max(1, int(std::lround(image.height * scale)))),
               0, 0, cv::INTER_AREA);
    gray = small;
  }
  const double sx = double(image.width) / gray.cols, sy = double(image.height) / gray.rows;
  if (o.blur_sigma > 0) cv::GaussianBlur(gray, gray, cv::Size(0, 0), o.blur_sigma);

  // Thresholds from the distribution of the gradient magnitude (L2, Sobel 3x3, as Canny
  // computes it with L2gradient): the same photo at another exposure gives the same edges.
  cv::Mat dx, dy, magnitude;
  cv::Sobel(gray, dx, CV_32F, 1, 0, 3);
  cv::Sobel(gray, dy, CV_32F, 0, 1, 3);
  cv::magnitude(dx, dy, magnitude);
  std::vector<float> m(magnitude.begin<float>(), magnitude.end<float>());
  const std::size_t q = std::min(m.size() - 1, std::size_t(o.high_quantile * double(m.size())));
  std::nth_element(m.begin(), m.begin() + std::ptrdiff_t(q), m.end());
  const double high = std::max(20.0, double(m[q]));  // a flat image has no edges
  cv::Mat edges;
  cv::Canny(gray, edges, o.low_ratio * high, high, 3, true);

  std::vector<unsigned char> mask(edges.begin<unsigned char>(), edges.end<unsigned char>());
  const std::vector<Polyline> traced = trace_edge_pixels(mask, edges.cols, edges.rows);
  const double min_length = o.min_length * std::hypot(edges.cols, edges.rows);

  std::vector<Polyline> strokes;
  for (const Polyline& t : traced) {
    double length = 0;
    for (std::size_t i = 1; i < t.size(); ++i)
      length += std::hypot(t[i].x - t[i - 1].x, t[i].y - t[i - 1].y);
    if (length < min_length) continue;
    std::vector<cv::Point2f> in, out;
    in.reserve(t.size());
    for (const auto& p : t) in.emplace_back(float(p.x), float(p.y));
    if (o.simplify > 0) {
      cv::approxPolyDP(in, out, o.simplify, false);
    } else {
      out = in;
    }
    Polyline stroke;
    stroke.reserve(out.size());
    for (const auto& p : out) {
      stroke.push_back({std::clamp(p.x * sx, 0.0, double(image.width)),
                        std::clamp(p.y * sy, 0.0, double(image.height))});
    }
    strokes.push_back(std::move(stroke));
  }
  return strokes;
}

}  // namespace stipple::sizing
