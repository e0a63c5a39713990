#include "stipple/metrics/tone_metric.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <system_error>


#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "stipple/imageio/image_io.hpp"

namespace stipple::metrics {

namespace fs = std::filesystem;

namespace {

constexpr double kSigma = 2.0;
constexpr int kKernelSize = 17;  // 2 ceil(4 sigma) + 1
constexpr int kBorder = cv::BORDER_REFLECT;
constexpr double kSeedPercentile = 0.95;
constexpr float kNearDistance = 6.0f;
constexpr std::uint64_t kMaxPixels = 300'000'000;
constexpr int kMaxSide = 100'000;

float clean(float v) {
  if (std::isnan(v)) return 0.0f;
  return std::clamp(v, 0.0f, 1.0f);  // +inf -> 1, -inf -> 0
}

double linear_to_srgb(double l) {
  return l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
}

/// Turns stored pixels (rows as read, top-left first) into displayed ones.
cv::Mat apply_exif_orientation(int orientation, const cv::Mat& stored) {
  cv::Mat shown;
  switch (orientation) {
    case 2:
      cv::flip(stored, shown, 1);
      break;
    case 3:
      cv::flip(stored, shown, -1);
      break;
    case 4:
      cv::flip(stored, shown, 0);
      break;
    case 5:
      cv::transpose(stored, shown);
      break;
    case 6:
      cv::rotate(stored, shown, cv::ROTATE_90_CLOCKWISE);
      break;
    case 7:
      cv::transpose(stored, shown);
      cv::flip(shown, shown, -1);
      break;
    case 8:
      cv::rotate(stored, shown, cv::ROTATE_90_COUNTERCLOCKWISE);
      break;
    default:
      return stored;
  }
  return shown;
}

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

/// The p-th quantile (0 <= p <= 1) of the values, interpolated linearly between the order
/// statistics at floor and ceil of p (n - 1), as numpy.percentile's default.
double quantile(std::vector<float> values, double p) {
  const double position = p * double(values.size() - 1);
  const std::size_t k = std::size_t(position);
  const double fraction = position - double(k);
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
  const double lo = values[k];
  if (fraction == 0 || k + 1 >= values.size()) return lo;
  const double hi = *std::min_element(values.begin() + std::ptrdiff_t(k) + 1, values.end());
  return lo + fraction * (hi - lo);
}

}  // namespace

DarknessMap load_darkness(const fs::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ToneError(name, "no such file");
  if (fs::is_directory(path, ec)) throw ToneError(name, "is a folder, not an image");
  const auto size = fs::file_size(path, ec);
  if (ec) throw ToneError(name, "cannot read: " + ec.message());
  if (size == 0) throw ToneError(name, "empty file");

  // imageio keeps the decoders' own messages off stderr: the error below is the one line.
  std::string why;
  auto in = imageio::open_image(path, why);
  if (!in) throw ToneError(name, why);
  const imageio::ImageHeader& spec = in->header();
  if (spec.width <= 0 || spec.height <= 0 || spec.channels <= 0)
    throw ToneError(name, "image has no pixels");
  if (spec.depth > 1) throw ToneError(name, "volume images are not supported");
  if (spec.width > kMaxSide || spec.height > kMaxSide ||
      std::uint64_t(spec.width) * std::uint64_t(spec.height) > kMaxPixels) {
    throw ToneError(name, "image of " + std::to_string(spec.width) + " x " +
                              std::to_string(spec.height) + " pixels exceeds the limit of " +
                              std::to_string(kMaxPixels / 1'000'000) + " megapixels");
  }
  if (spec.channels > 64) throw ToneError(name, "too many channels");

  const int w = spec.width, h = spec.height, nc = spec.channels;
  const int alpha = spec.alpha;
  const bool straight_alpha = spec.straight_alpha;
  const bool linear = spec.linear;
  const bool rgb = nc >= 3 && alpha != 1 && alpha != 2;
  auto encoded = [linear](float v) {
    const double c = clean(v);
    return linear ? linear_to_srgb(c) : c;
  };

  cv::Mat darkness(h, w, CV_32F);
  auto convert_rows = [&](const std::vector<float>& buffer, int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      const float* p = buffer.data() + std::size_t(y - y0) * std::size_t(w) * nc;
      float* out = darkness.ptr<float>(y);
      for (int x = 0; x < w; ++x, p += nc) {
        double gray = rgb ? 0.299 * encoded(p[0]) + 0.587 * encoded(p[1]) + 0.114 * encoded(p[2])
                          : encoded(p[0]);
        if (alpha >= 0) {
          const double a = clean(p[alpha]);
          gray = straight_alpha ? gray * a + (1 - a) : std::min(1.0, gray + (1 - a));
        }
        out[x] = float(1.0 - gray);
      }
    }
  };
  auto fail = [&](const std::string& what) {
    const std::string reason = in->error();
    throw ToneError(name, what + (reason.empty() ? "" : " (" + reason + ")"));
  };
  if (spec.tiled) {
    std::vector<float> buffer(std::size_t(w) * h * nc);
    if (!in->read_all(buffer.data())) fail("truncated or corrupt image data");
    convert_rows(buffer, 0, h);
  } else {
    // Strips of rows keep the float copy of a large image small.
    const int strip = std::max(1, std::min(h, int(4'000'000 / (std::size_t(w) * nc) + 1)));
    std::vector<float> buffer(std::size_t(w) * strip * nc);
    for (int y0 = 0; y0 < h; y0 += strip) {
      const int y1 = std::min(h, y0 + strip);
      if (!in->read_rows(y0, y1, buffer.data())) fail("truncated or corrupt image data");
      convert_rows(buffer, y0, y1);
    }
  }
  const cv::Mat shown = apply_exif_orientation(spec.orientation, darkness);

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
  cv::Mat render_d = view(render);
  if (render.width != w || render.height != h) {
    cv::Mat resized;
    cv::resize(render_d, resized, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    render_d = resized;
  }

  cv::Mat photo_blurred, render_blurred;
  const cv::Size kernel(kKernelSize, kKernelSize);
  cv::GaussianBlur(photo_d, photo_blurred, kernel, kSigma, kSigma, kBorder);
  cv::GaussianBlur(render_d, render_blurred, kernel, kSigma, kSigma, kBorder);

  // The gradient of the darkness is the gray's negated: the same magnitudes.
  cv::Mat gx, gy, magnitude;
  cv::Sobel(photo_d, gx, CV_32F, 1, 0, 3, 1, 0, kBorder);
  cv::Sobel(photo_d, gy, CV_32F, 0, 1, 3, 1, 0, kBorder);
  cv::magnitude(gx, gy, magnitude);
  const float* m = magnitude.ptr<float>(0);
  const std::size_t n = std::size_t(w) * std::size_t(h);
  const double threshold = quantile(std::vector<float>(m, m + n), kSeedPercentile);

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
