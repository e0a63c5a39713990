#include "stipple/metrics/color_metric.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "image_file.hpp"

namespace stipple::metrics {

namespace fs = std::filesystem;

namespace {

constexpr double kPercentile = 0.95;

// The D65 white of CIELAB; the rows of the matrix in srgb_to_lab sum to it.
constexpr double kXn = 0.95047, kYn = 1.0, kZn = 1.08883;

double clean(double v) {
  if (std::isnan(v)) return 0.0;
  return std::clamp(v, 0.0, 1.0);
}

double srgb_to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double lab_f(double t) {
  constexpr double delta = 6.0 / 29.0;
  return t > delta * delta * delta ? std::cbrt(t) : t / (3 * delta * delta) + 4.0 / 29.0;
}

double degrees(double radians) {
  return radians * (180.0 / std::numbers::pi);
}
double radians(double degrees) {
  return degrees * (std::numbers::pi / 180.0);
}

/// The hue angle in degrees, in [0, 360); 0 for a neutral colour (Sharma's eq. 4).
double hue(double b, double a) {
  if (a == 0 && b == 0) return 0;
  const double h = degrees(std::atan2(b, a));
  return h < 0 ? h + 360 : h;
}

void check_map(const RgbMap& map, const char* subject) {
  if (map.empty()) throw ToneError(subject, "empty image");
  if (map.values.size() != 3 * std::size_t(map.width) * std::size_t(map.height)) {
    throw ToneError(subject, std::to_string(map.values.size()) + " values for " +
                                 std::to_string(map.width) + " x " + std::to_string(map.height) +
                                 " RGB pixels");
  }
}

/// A cleaned copy of the map's values as a CV_32FC3 matrix (step 1 for in-memory maps).
cv::Mat cleaned(const RgbMap& map) {
  cv::Mat m(map.height, map.width, CV_32FC3);
  const std::size_t n = 3 * std::size_t(map.width) * std::size_t(map.height);
  float* out = m.ptr<float>(0);  // freshly allocated: continuous
  for (std::size_t i = 0; i < n; ++i) out[i] = detail::clean(map.values[i]);
  return m;
}

/// CIELAB (L*, a*, b* as 3 floats per pixel) of a continuous CV_32FC3 sRGB matrix.
cv::Mat to_lab(const cv::Mat& rgb) {
  cv::Mat lab(rgb.rows, rgb.cols, CV_32FC3);
  for (int y = 0; y < rgb.rows; ++y) {
    const float* in = rgb.ptr<float>(y);
    float* out = lab.ptr<float>(y);
    for (int x = 0; x < rgb.cols; ++x, in += 3, out += 3) {
      const Lab c = srgb_to_lab(in[0], in[1], in[2]);
      out[0] = float(c.L);
      out[1] = float(c.a);
      out[2] = float(c.b);
    }
  }
  return lab;
}

RgbMap to_map(const cv::Mat& rgb) {
  RgbMap map;
  map.width = rgb.cols;
  map.height = rgb.rows;
  map.values.resize(3 * std::size_t(map.width) * std::size_t(map.height));
  cv::Mat destination(rgb.rows, rgb.cols, CV_32FC3, map.values.data());
  rgb.copyTo(destination);  // same size and type: written in place, not reallocated
  return map;
}

}  // namespace

Lab srgb_to_lab(double r, double g, double b) {
  const double rl = srgb_to_linear(clean(r));
  const double gl = srgb_to_linear(clean(g));
  const double bl = srgb_to_linear(clean(b));
  const double x = 0.4124564 * rl + 0.3575761 * gl + 0.1804375 * bl;
  const double y = 0.2126729 * rl + 0.7151522 * gl + 0.0721750 * bl;
  const double z = 0.0193339 * rl + 0.1191920 * gl + 0.9503041 * bl;
  const double fx = lab_f(x / kXn), fy = lab_f(y / kYn), fz = lab_f(z / kZn);
  return Lab{116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

// Step by step in the order of Sharma, Wu & Dalal, "The CIEDE2000 color-difference
// formula: implementation notes, supplementary test data, and mathematical observations",
// Color Research & Application 30(1), 2005.
double delta_e_2000(const Lab& first, const Lab& second) {
  constexpr double pow25_7 = 6103515625.0;  // 25^7
  const double c1 = std::hypot(first.a, first.b), c2 = std::hypot(second.a, second.b);
  const double c_mean7 = std::pow((c1 + c2) / 2, 7);
  const double g = 0.5 * (1 - std::sqrt(c_mean7 / (c_mean7 + pow25_7)));
  const double a1 = (1 + g) * first.a, a2 = (1 + g) * second.a;
  const double cp1 = std::hypot(a1, first.b), cp2 = std::hypot(a2, second.b);
  const double h1 = hue(first.b, a1), h2 = hue(second.b, a2);

  const double dl = second.L - first.L;
  const double dc = cp2 - cp1;
  double dh = 0;  // 0 when either colour is neutral
  if (cp1 * cp2 != 0) {
    dh = h2 - h1;
    if (dh > 180) dh -= 360;
    if (dh < -180) dh += 360;
  }
  const double d_big_h = 2 * std::sqrt(cp1 * cp2) * std::sin(radians(dh / 2));

  const double l_mean = (first.L + second.L) / 2;
  const double cp_mean = (cp1 + cp2) / 2;
  double h_mean = h1 + h2;  // the sum when either is neutral
  if (cp1 * cp2 != 0) {
    if (std::abs(h1 - h2) <= 180) {
      h_mean = (h1 + h2) / 2;
    } else {
      h_mean = h1 + h2 < 360 ? (h1 + h2 + 360) / 2 : (h1 + h2 - 360) / 2;
    }
  }
  const double t = 1 - 0.17 * std::cos(radians(h_mean - 30)) +
                   0.24 * std::cos(radians(2 * h_mean)) + 0.32 * std::cos(radians(3 * h_mean + 6)) -
                   0.20 * std::cos(radians(4 * h_mean - 63));
  const double d_theta = 30 * std::exp(-std::pow((h_mean - 275) / 25, 2));
  const double cp_mean7 = std::pow(cp_mean, 7);
  const double rc = 2 * std::sqrt(cp_mean7 / (cp_mean7 + pow25_7));
  const double l50 = (l_mean - 50) * (l_mean - 50);
  const double sl = 1 + 0.015 * l50 / std::sqrt(20 + l50);
  const double sc = 1 + 0.045 * cp_mean;
  const double sh = 1 + 0.015 * cp_mean * t;
  const double rt = -std::sin(radians(2 * d_theta)) * rc;

  const double tl = dl / sl, tc = dc / sc, th = d_big_h / sh;
  return std::sqrt(tl * tl + tc * tc + th * th + rt * tc * th);
}

RgbMap load_rgb(const fs::path& path) {
  return to_map(detail::read_image(
      path, 3, [](const detail::StoredPixels& format, const float* p, int width, float* out) {
        for (int x = 0; x < width; ++x, p += format.channels, out += 3) {
          const double a = format.alpha_of(p);
          for (int c = 0; c < 3; ++c) {
            double v = format.encoded(p[format.rgb ? c : 0]);
            if (format.alpha >= 0) v = format.over_white(v, a);
            out[c] = float(v);
          }
        }
      }));
}

ColorFigures color_error(const RgbMap& photo, const RgbMap& render) {
  check_map(photo, "photo");
  check_map(render, "render");
  const int w = photo.width, h = photo.height;
  // The tone metric's steps (image_file.hpp), so that L* here and darkness there are resized
  // and smoothed alike.
  const cv::Mat render_rgb = detail::at_size(cleaned(render), w, h);
  const cv::Mat photo_lab = detail::blurred(to_lab(cleaned(photo)));
  const cv::Mat render_lab = detail::blurred(to_lab(render_rgb));

  const std::size_t n = std::size_t(w) * std::size_t(h);
  std::vector<float> delta_e;
  delta_e.reserve(n);
  double sum_e = 0, sum_dl = 0, sum_abs_dl = 0;
  for (int y = 0; y < h; ++y) {
    const float* p = photo_lab.ptr<float>(y);
    const float* r = render_lab.ptr<float>(y);
    for (int x = 0; x < w; ++x, p += 3, r += 3) {
      const double e = delta_e_2000(Lab{p[0], p[1], p[2]}, Lab{r[0], r[1], r[2]});
      const double dl = double(r[0]) - double(p[0]);
      sum_e += e;
      sum_dl += dl;
      sum_abs_dl += std::abs(dl);
      delta_e.push_back(float(e));
    }
  }

  ColorFigures f;
  f.width = w;
  f.height = h;
  f.mean_delta_e = sum_e / double(n);
  f.p95_delta_e = detail::quantile(std::move(delta_e), kPercentile);
  f.mean_abs_delta_l = sum_abs_dl / double(n);
  f.lightness_bias = sum_dl / double(n);
  return f;
}

ColorFigures color_error(const fs::path& photo, const fs::path& render) {
  const RgbMap photo_map = load_rgb(photo);
  const RgbMap render_map = load_rgb(render);
  return color_error(photo_map, render_map);
}

}  // namespace stipple::metrics
