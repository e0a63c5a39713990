#include "stipple/sizing/edges.hpp"

#include "stipple/sizing/srgb_encoder.hpp"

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

// Bilinear value of a float image at continuous coordinates (pixel (i, j) centred at
// (i + 0.5, j + 0.5)), clamped to the border.
float sample(const cv::Mat& image, double x, double y) {
  const double fx = std::clamp(x - 0.5, 0.0, double(image.cols - 1));
  const double fy = std::clamp(y - 0.5, 0.0, double(image.rows - 1));
  const int x0 = std::min(int(fx), image.cols - 2 < 0 ? 0 : image.cols - 2);
  const int y0 = std::min(int(fy), image.rows - 2 < 0 ? 0 : image.rows - 2);
  const int x1 = std::min(x0 + 1, image.cols - 1), y1 = std::min(y0 + 1, image.rows - 1);
  const double tx = fx - x0, ty = fy - y0;
  const auto at = [&](int i, int j) { return double(image.at<float>(j, i)); };
  return float((1 - ty) * ((1 - tx) * at(x0, y0) + tx * at(x1, y0)) +
               ty * ((1 - tx) * at(x0, y1) + tx * at(x1, y1)));
}

// The unit gradient direction (towards lighter values) at a point, or (0, 0) where flat.
cv::Point2d gradient_direction(const cv::Mat& dx, const cv::Mat& dy, double x, double y) {
  const double gx = sample(dx, x, y), gy = sample(dy, x, y);
  const double n = std::hypot(gx, gy);
  return n > 1e-9 ? cv::Point2d(gx / n, gy / n) : cv::Point2d(0, 0);
}

// Sub-pixel refinement and smoothing of one traced chain (see EdgeOptions::smoothing).
std::vector<cv::Point2f> refine_chain(const Polyline& chain, const cv::Mat& dx, const cv::Mat& dy,
                                      const cv::Mat& magnitude, double sigma) {
  std::vector<cv::Point2d> refined;
  refined.reserve(chain.size());
  for (const Point2& p : chain) {
    const cv::Point2d n = gradient_direction(dx, dy, p.x, p.y);
    double t = 0;
    if (n.x != 0 || n.y != 0) {
      const double before = sample(magnitude, p.x - n.x, p.y - n.y);
      const double here = sample(magnitude, p.x, p.y);
      const double after = sample(magnitude, p.x + n.x, p.y + n.y);
      const double curvature = before - 2 * here + after;
      if (curvature < 0) t = std::clamp(0.5 * (before - after) / curvature, -0.5, 0.5);
    }
    refined.emplace_back(p.x + t * n.x, p.y + t * n.y);
  }
  const int n = int(refined.size());
  const int reach = int(std::ceil(3 * sigma));
  std::vector<double> weight(reach + 1);
  for (int k = 0; k <= reach; ++k) weight[k] = std::exp(-0.5 * k * k / (sigma * sigma));
  std::vector<cv::Point2f> out(n);
  for (int i = 0; i < n; ++i) {
    // Ends stay put (a symmetric window shrinks towards them), so strokes keep their length
    // and junctions stay joined.
    const int r = std::min({reach, i, n - 1 - i});
    double sx = 0, sy = 0, sw = 0;
    for (int k = -r; k <= r; ++k) {
      const double w = weight[std::abs(k)];
      sx += w * refined[i + k].x;
      sy += w * refined[i + k].y;
      sw += w;
    }
    out[i] = cv::Point2f(float(sx / sw), float(sy / sw));
  }
  return out;
}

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
      !(o.high_quantile < 1) || !(o.low_ratio > 0) || !(o.low_ratio <= 1) || !(o.min_length >= 0) ||
      !(o.simplify >= 0) || !(o.smoothing >= 0) || !std::isfinite(o.smoothing) ||
      !std::isfinite(o.dark_side_offset)) {
    throw InvalidArgument("edges: options out of range");
  }
  // Edges are a perceptual matter: find them on sRGB-encoded values, 8 bits as Canny wants.
  cv::Mat gray(image.height, image.width, CV_8U);
  SrgbEncoder encode;
  for (int y = 0; y < image.height; ++y) {
    auto* row = gray.ptr<unsigned char>(y);
    for (int x = 0; x < image.width; ++x)
      row[x] = static_cast<unsigned char>(std::lround(255.0 * encode(image.at(x, y))));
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
  // The refinement reads the gradient of the blurred values in floats (8 bits would quantize
  // the peak's position).
  cv::Mat fine_dx, fine_dy, fine_magnitude;
  if (o.smoothing > 0 || o.dark_side_offset != 0) {
    cv::Mat fine;
    gray.convertTo(fine, CV_32F);
    if (o.blur_sigma > 0) cv::GaussianBlur(fine, fine, cv::Size(0, 0), o.blur_sigma);
    cv::Sobel(fine, fine_dx, CV_32F, 1, 0, 3);
    cv::Sobel(fine, fine_dy, CV_32F, 0, 1, 3);
    cv::magnitude(fine_dx, fine_dy, fine_magnitude);
  }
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
    if (o.smoothing > 0) {
      in = refine_chain(t, fine_dx, fine_dy, fine_magnitude, o.smoothing);
    } else {
      in.reserve(t.size());
      for (const auto& p : t) in.emplace_back(float(p.x), float(p.y));
    }
    if (o.simplify > 0) {
      cv::approxPolyDP(in, out, o.simplify, false);
    } else {
      out = in;
    }
    Polyline stroke;
    stroke.reserve(out.size());
    for (const auto& p : out) {
      double x = p.x, y = p.y;
      if (o.dark_side_offset != 0) {
        // Towards darker values: against the gradient (which points to the lighter side).
        const cv::Point2d n = gradient_direction(fine_dx, fine_dy, x, y);
        x -= n.x * o.dark_side_offset / sx;
        y -= n.y * o.dark_side_offset / sy;
      }
      stroke.push_back({std::clamp(x * sx, 0.0, double(image.width)),
                        std::clamp(y * sy, 0.0, double(image.height))});
    }
    strokes.push_back(std::move(stroke));
  }
  return strokes;
}

}  // namespace stipple::sizing
