#include "image_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <system_error>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "stipple/imageio/image_io.hpp"
#include "stipple/imageio/orientation.hpp"
#include "stipple/metrics/tone_metric.hpp"

namespace stipple::metrics::detail {

namespace fs = std::filesystem;

namespace {

double linear_to_srgb(double l) {
  return l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
}

/// Turns stored pixels (rows as read, top-left first) into displayed ones.
cv::Mat apply_exif_orientation(int orientation, const cv::Mat& stored) {
  if (orientation <= 1 || orientation > 8) return stored;
  int width = stored.cols, height = stored.rows;
  imageio::oriented_size(orientation, width, height);
  cv::Mat shown(height, width, stored.type());
  imageio::orient_pixels(orientation, stored.channels(), stored.cols, stored.rows,
                         stored.ptr<float>(), shown.ptr<float>());
  return shown;
}

}  // namespace

float clean(float v) {
  if (std::isnan(v)) return 0.0f;
  return std::clamp(v, 0.0f, 1.0f);  // +inf -> 1, -inf -> 0
}

double StoredPixels::encoded(float v) const {
  const double c = clean(v);
  return linear ? linear_to_srgb(c) : c;
}

double StoredPixels::alpha_of(const float* pixel) const {
  return alpha >= 0 ? double(clean(pixel[alpha])) : 1.0;
}

double StoredPixels::over_white(double c, double a) const {
  return straight_alpha ? c * a + (1 - a) : std::min(1.0, c + (1 - a));
}

cv::Mat read_image(const fs::path& path, int out_channels, const ConvertRow& convert) {
  const std::string name = path.string();
  // imageio keeps the decoders' own messages off stderr: the error below is the one line.
  std::string why;
  auto in = imageio::open_checked_image(path, {}, why);
  if (!in) throw ToneError(name, why);
  const imageio::ImageHeader& spec = in->header();

  const int w = spec.width, h = spec.height, nc = spec.channels;
  StoredPixels format;
  format.channels = nc;
  format.alpha = spec.alpha;
  format.straight_alpha = spec.straight_alpha;
  format.linear = spec.linear;
  format.rgb = nc >= 3 && spec.alpha != 1 && spec.alpha != 2;

  cv::Mat converted(h, w, CV_32FC(out_channels));
  auto convert_rows = [&](const std::vector<float>& buffer, int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      const float* p = buffer.data() + std::size_t(y - y0) * std::size_t(w) * nc;
      convert(format, p, w, converted.ptr<float>(y));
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
  return apply_exif_orientation(spec.orientation, converted);
}

cv::Mat at_size(const cv::Mat& image, int width, int height) {
  if (image.cols == width && image.rows == height) return image;
  cv::Mat resized;
  cv::resize(image, resized, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  return resized;
}

cv::Mat blurred(const cv::Mat& image) {
  constexpr double kSigma = 2.0;
  constexpr int kKernelSize = 17;  // 2 ceil(4 sigma) + 1
  cv::Mat out;
  cv::GaussianBlur(image, out, cv::Size(kKernelSize, kKernelSize), kSigma, kSigma, kBorder);
  return out;
}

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

}  // namespace stipple::metrics::detail
