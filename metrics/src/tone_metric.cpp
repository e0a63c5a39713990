#include "stipple/metrics/tone_metric.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "image_file.hpp"

namespace stipple::metrics {

namespace fs = std::filesystem;

namespace {

using detail::kBorder;
constexpr double kSeedPercentile = 0.95;
constexpr float kNearDistance = 6.0f;

void check_map(const DarknessMap& map, const char* subject) {
  if (map.empty()) throw ToneError(subject, "empty image");
  if (map.values.size() != std::size_t(map.width) * std::size_t(map.height)) {
    throw ToneError(subject, std::to_string(map.values.size()) + " values for " +
                                 std::to_string(map.width) + " x " + std::to_string(map.height) +
                                 " pixels");
  }
}

/// A read-only view; OpenCV takes a non-const pointer but the callers only read through it.
cv::Mat view(const DarknessMap& map) {
  return cv::Mat(map.height, map.width, CV_32F, const_cast<float*>(map.values.data()));
}

}  // namespace

DarknessMap load_darkness(const fs::path& path) {
  const cv::Mat shown = detail::read_image(
      path, 1, [](const detail::StoredPixels& format, const float* p, int width, float* out) {
        for (int x = 0; x < width; ++x, p += format.channels) {
          double gray = format.rgb ? 0.299 * format.encoded(p[0]) + 0.587 * format.encoded(p[1]) +
                                         0.114 * format.encoded(p[2])
                                   : format.encoded(p[0]);
          if (format.alpha >= 0) gray = format.over_white(gray, format.alpha_of(p));
          out[x] = float(1.0 - gray);
        }
      });

  DarknessMap map;
  map.width = shown.cols;
  map.height = shown.rows;
  map.values.resize(std::size_t(map.width) * map.height);
  cv::Mat destination(shown.rows, shown.cols, CV_32F, map.values.data());
  shown.copyTo(destination);  // same size and type: written in place, not reallocated
  return map;
}

ToneFigures tone_metric(const DarknessMap& photo, const DarknessMap& render) {
  check_map(photo, "photo");
  check_map(render, "render");
  const int w = photo.width, h = photo.height;
  const cv::Mat photo_d = view(photo);
  const cv::Mat render_d = detail::at_size(view(render), w, h);
  const cv::Mat photo_blurred = detail::blurred(photo_d);
  const cv::Mat render_blurred = detail::blurred(render_d);

  // The gradient of the darkness is the gray's negated: the same magnitudes.
  cv::Mat gx, gy, magnitude;
  cv::Sobel(photo_d, gx, CV_32F, 1, 0, 3, 1, 0, kBorder);
  cv::Sobel(photo_d, gy, CV_32F, 0, 1, 3, 1, 0, kBorder);
  cv::magnitude(gx, gy, magnitude);
  const float* m = magnitude.ptr<float>(0);
  const std::size_t n = std::size_t(w) * std::size_t(h);
  const double threshold = detail::quantile(std::vector<float>(m, m + n), kSeedPercentile);

  // distanceTransform measures the distance to the nearest zero pixel: the seeds are the zeros.
  cv::Mat not_seed(h, w, CV_8U);
  bool any_seed = false;
  for (int y = 0; y < h; ++y) {
    const float* row = magnitude.ptr<float>(y);
    std::uint8_t* out = not_seed.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const bool seed = row[x] > 0 && double(row[x]) >= threshold;
      out[x] = seed ? 0 : 255;
      any_seed = any_seed || seed;
    }
  }
  cv::Mat distance;
  if (any_seed) cv::distanceTransform(not_seed, distance, cv::DIST_L1, 3, CV_32F);

  double sum = 0, sum_abs = 0, near_abs = 0, far_abs = 0;
  std::size_t near = 0;
  for (int y = 0; y < h; ++y) {
    const float* r = render_blurred.ptr<float>(y);
    const float* p = photo_blurred.ptr<float>(y);
    const float* dist = any_seed ? distance.ptr<float>(y) : nullptr;
    for (int x = 0; x < w; ++x) {
      const double e = double(r[x]) - double(p[x]);
      sum += e;
      sum_abs += std::abs(e);
      if (dist && dist[x] <= kNearDistance) {
        near_abs += std::abs(e);
        ++near;
      } else {
        far_abs += std::abs(e);
      }
    }
  }

  ToneFigures f;
  f.width = w;
  f.height = h;
  f.mae = sum_abs / double(n);
  f.bias = sum / double(n);
  f.near_pixels = near;
  f.far_pixels = n - near;
  if (near > 0) f.mae_near_edges = near_abs / double(near);
  if (near < n) f.mae_elsewhere = far_abs / double(n - near);
  return f;
}

ToneFigures tone_metric(const fs::path& photo, const fs::path& render) {
  const DarknessMap photo_map = load_darkness(photo);
  const DarknessMap render_map = load_darkness(render);
  return tone_metric(photo_map, render_map);
}

}  // namespace stipple::metrics
