#include "stipple/sizing/gray_image.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <span>
#include <system_error>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "stipple/imageio/image_io.hpp"
#include "stipple/imageio/orientation.hpp"
#include "stipple/sampling/types.hpp"

namespace stipple::sizing {

namespace fs = std::filesystem;

double srgb_to_linear(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double linear_to_srgb(double l) {
  l = std::clamp(l, 0.0, 1.0);
  return l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
}

void apply_exif_orientation(int orientation, int& width, int& height, std::vector<float>& values) {
  imageio::apply_exif_orientation(orientation, 1, width, height, values);
}

namespace {

void check_tone(const ToneOptions& t) {
  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(t.black_point) || !finite(t.white_point) || t.black_point < 0 || t.white_point > 1 ||
      t.white_point <= t.black_point) {
    throw InvalidArgument("levels need 0 <= black point < white point <= 1");
  }
  if (!finite(t.gamma) || t.gamma <= 0) throw InvalidArgument("gamma must be > 0");
  for (double c : t.paper) {
    if (!finite(c) || c < 0 || c > 1) throw InvalidArgument("paper color must be in [0, 1]");
  }
}

float clean(float v) {
  if (std::isnan(v)) return 0.0f;
  return std::clamp(v, 0.0f, 1.0f);  // +inf -> 1, -inf -> 0
}

// Opens `path` and checks its header against `limits` (imageio::open_checked_image).
std::unique_ptr<imageio::ImageReader> open_checked(const fs::path& path,
                                                   const ImageLimits& limits) {
  std::string problem;
  auto in = imageio::open_checked_image(path, limits, problem);
  if (!in) throw ImageError(path, problem);
  return in;
}

// Whether the file's pixels are colour (3 channels before any extra ones) or gray.
int color_channels_of(const imageio::ImageHeader& spec) {
  return (spec.channels >= 3 && spec.alpha != 1 && spec.alpha != 2) ? 3 : 1;
}

// Calls f(y) for y0 <= y < y1, rows side by side on the threads there are; f must write only
// its own row's pixels, so the result does not depend on the thread count.
template <class F>
void for_each_row(int y0, int y1, F&& f) {
  tbb::parallel_for(tbb::blocked_range<int>(y0, y1, 8), [&](const tbb::blocked_range<int>& r) {
    for (int y = r.begin(); y != r.end(); ++y) f(y);
  });
}

// Feeds every row to convert(buf, y0, y1), buf holding rows y0 <= y < y1 as the reader gives
// them; throws ImageError on a read error.
template <class Convert>
void read_all_rows(imageio::ImageReader& in, const fs::path& path, Convert&& convert) {
  const imageio::ImageHeader& spec = in.header();
  const int w = spec.width, h = spec.height, nc = spec.channels;
  auto fail = [&](const std::string& what) {
    const std::string reason = in.error();
    throw ImageError(path, what + (reason.empty() ? "" : " (" + reason + ")"));
  };
  if (spec.tiled) {
    std::vector<float> buf(std::size_t(w) * h * nc);
    if (!in.read_all(buf.data())) fail("truncated or corrupt image data");
    convert(buf, 0, h);
  } else {
    // Strips of rows keep the float copy of a large photo small.
    const int strip = std::max(1, std::min(h, int(4'000'000 / (std::size_t(w) * nc) + 1)));
    std::vector<float> buf(std::size_t(w) * strip * nc);
    for (int y0 = 0; y0 < h; y0 += strip) {
      const int y1 = std::min(h, y0 + strip);
      if (!in.read_rows(y0, y1, buf.data())) fail("truncated or corrupt image data");
      convert(buf, y0, y1);
    }
  }
}

}  // namespace

GrayImage load_gray_image(const fs::path& path, const ToneOptions& tone,
                          const ImageLimits& limits) {
  check_tone(tone);
  auto in = open_checked(path, limits);
  const imageio::ImageHeader& spec = in->header();
  const int nc = spec.channels;
  const int alpha = spec.alpha;
  const bool straight_alpha = spec.straight_alpha;
  const bool linear = spec.linear;
  const int color_channels = color_channels_of(spec);
  // An 8-bit file gives the floats k / 255; their decodings are looked up (the same numbers,
  // without a pow per channel). Other values are decoded as they come.
  struct SrgbTable {
    float key[256];
    double value[256];
  };
  static const SrgbTable table = [] {
    SrgbTable t;
    for (int k = 0; k < 256; ++k) {
      t.key[k] = float(k) * (1.0f / 255.0f);
      t.value[k] = srgb_to_linear(t.key[k]);
    }
    return t;
  }();
  auto to_linear = [&](float v) {
    const float c = clean(v);
    if (linear) return double(c);
    const int k = int(c * 255.0f + 0.5f);
    return table.key[k] == c ? table.value[k] : srgb_to_linear(c);
  };
  const double paper_y = 0.2126 * srgb_to_linear(tone.paper[0]) +
                         0.7152 * srgb_to_linear(tone.paper[1]) +
                         0.0722 * srgb_to_linear(tone.paper[2]);

  const double paper_luma = 0.299 * tone.paper[0] + 0.587 * tone.paper[1] + 0.114 * tone.paper[2];

  const int w = spec.width, h = spec.height;
  std::vector<float> gray(std::size_t(w) * h);
  // Rec. 601 luma of the encoded values, over the paper in encoded values, then decoded.
  auto encoded_luma = [&](const float* p) {
    double luma;
    if (linear) {
      luma = color_channels == 3
                 ? 0.299 * linear_to_srgb(clean(p[0])) + 0.587 * linear_to_srgb(clean(p[1])) +
                       0.114 * linear_to_srgb(clean(p[2]))
                 : linear_to_srgb(clean(p[0]));
    } else {
      luma = color_channels == 3 ? 0.299 * clean(p[0]) + 0.587 * clean(p[1]) + 0.114 * clean(p[2])
                                 : double(clean(p[0]));
    }
    if (alpha >= 0) {
      const double a = clean(p[alpha]);
      luma = straight_alpha ? luma * a + paper_luma * (1 - a)
                            : std::min(1.0, luma + paper_luma * (1 - a));
    }
    return srgb_to_linear(std::clamp(luma, 0.0, 1.0));
  };
  // Each pixel on its own: the rows of a strip are converted side by side.
  auto convert_rows = [&](const std::vector<float>& buf, int y0, int y1) {
    for_each_row(y0, y1, [&](int y) {
      const float* row = buf.data() + std::size_t(y - y0) * w * nc;
      for (int x = 0; x < w; ++x) {
        const float* p = row + std::size_t(x) * nc;
        if (tone.encoded_luma) {
          gray[std::size_t(y) * w + x] = float(encoded_luma(p));
          continue;
        }
        double y_lin;
        if (color_channels == 3) {
          y_lin = 0.2126 * to_linear(p[0]) + 0.7152 * to_linear(p[1]) + 0.0722 * to_linear(p[2]);
        } else {
          y_lin = to_linear(p[0]);
        }
        if (alpha >= 0) {
          const double a = clean(p[alpha]);
          y_lin = straight_alpha ? y_lin * a + paper_y * (1 - a)
                                 : std::min(1.0, y_lin + paper_y * (1 - a));
        }
        gray[std::size_t(y) * w + x] = float(y_lin);
      }
    });
  };
  read_all_rows(*in, path, convert_rows);
  const int orientation = spec.orientation;
  in.reset();

  const double span = tone.white_point - tone.black_point;
  const double inv_gamma = 1.0 / tone.gamma;
  for_each_row(0, h, [&](int y) {
    for (float& v : std::span(gray).subspan(std::size_t(y) * w, w)) {
      double g = std::clamp((v - tone.black_point) / span, 0.0, 1.0);
      if (tone.gamma != 1.0) g = std::pow(g, inv_gamma);
      if (tone.invert) g = 1.0 - g;
      v = float(g);
    }
  });

  GrayImage image;
  image.width = w;
  image.height = h;
  image.values = std::move(gray);
  apply_exif_orientation(orientation, image.width, image.height, image.values);
  return image;
}

RgbImage load_rgb_image(const fs::path& path, const std::array<double, 3>& paper,
                        const ImageLimits& limits) {
  for (double c : paper) {
    if (!std::isfinite(c) || c < 0 || c > 1) throw InvalidArgument("paper color must be in [0, 1]");
  }
  auto in = open_checked(path, limits);
  const imageio::ImageHeader& spec = in->header();
  const int nc = spec.channels;
  const int alpha = spec.alpha;
  const bool straight_alpha = spec.straight_alpha;
  const bool linear = spec.linear;
  const int color_channels = color_channels_of(spec);
  const int w = spec.width, h = spec.height;
  std::vector<float> rgb(std::size_t(w) * h * 3);
  // As load_gray_image's encoded luma: linear files are encoded first, then alpha is
  // composited over the paper in encoded values (the mixing model of the separation).
  auto convert_rows = [&](const std::vector<float>& buf, int y0, int y1) {
    for_each_row(y0, y1, [&](int y) {
      const float* row = buf.data() + std::size_t(y - y0) * w * nc;
      float* out = rgb.data() + std::size_t(y) * w * 3;
      for (int x = 0; x < w; ++x) {
        const float* p = row + std::size_t(x) * nc;
        for (int c = 0; c < 3; ++c) {
          double v = clean(p[color_channels == 3 ? c : 0]);
          if (linear) v = linear_to_srgb(v);
          if (alpha >= 0) {
            const double a = clean(p[alpha]);
            v = straight_alpha ? v * a + paper[c] * (1 - a) : std::min(1.0, v + paper[c] * (1 - a));
          }
          out[std::size_t(x) * 3 + c] = float(std::clamp(v, 0.0, 1.0));
        }
      }
    });
  };
  read_all_rows(*in, path, convert_rows);
  const int orientation = spec.orientation;
  in.reset();

  RgbImage image;
  image.width = w;
  image.height = h;
  image.values = std::move(rgb);
  imageio::apply_exif_orientation(orientation, 3, image.width, image.height, image.values);
  return image;
}

}  // namespace stipple::sizing
