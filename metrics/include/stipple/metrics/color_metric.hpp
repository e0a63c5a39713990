#pragma once
// The colour error of issue 16: how far a render's colours, seen at the photo's resolution
// through a small blur, are from the photo's, in CIE DE2000 units. The colour twin of the tone
// metric (tone_metric.hpp), defined exactly in the same way:
//
//  1. Colours are the sRGB-encoded values in [0, 1] (8-bit values / 255). A single-channel
//     image, or gray with alpha, has R = G = B = its gray. Alpha is composited over white per
//     channel: c a + (1 - a) for straight alpha, min(1, c + (1 - a)) where the file stores it
//     premultiplied. Files that declare linear values (EXR, linear TIFF) are sRGB-encoded
//     first; the EXIF orientation is applied. In-memory maps are cleaned the same way: NaN is
//     0, values are clamped to [0, 1].
//  2. The render's R, G, B are each resized to exactly the photo's width x height by area
//     averaging (cv::INTER_AREA) of the sRGB-encoded values, as the tone metric does for gray.
//  3. Each pixel goes to CIELAB under D65: sRGB decoding (IEC 61966-2-1: c / 12.92 for
//     c <= 0.04045, else ((c + 0.055) / 1.055)^2.4), then XYZ by the sRGB matrix whose rows
//     sum to the D65 white below (so RGB white is L* = 100, a* = b* = 0; B. Lindbloom's matrix)
//        X = 0.4124564 R + 0.3575761 G + 0.1804375 B
//        Y = 0.2126729 R + 0.7151522 G + 0.0721750 B
//        Z = 0.0193339 R + 0.1191920 G + 0.9503041 B
//     then CIELAB with Xn = 0.95047, Yn = 1, Zn = 1.08883: f(t) = cbrt(t) for t > (6/29)^3,
//     else t / (3 (6/29)^2) + 4/29; L* = 116 f(Y/Yn) - 16, a* = 500 (f(X/Xn) - f(Y/Yn)),
//     b* = 200 (f(Y/Yn) - f(Z/Zn)).
//  4. L*, a* and b* of both images are each blurred by the tone metric's Gaussian: sigma = 2
//     photo pixels, a normalized 17 x 17 kernel, the border mirrored with the edge pixel
//     repeated (cv::BORDER_REFLECT).
//  5. At each pixel, dE = CIE DE2000 (kL = kC = kH = 1, as Sharma, Wu & Dalal 2005 write it)
//     between the blurred photo and the blurred render. mean_delta_e is its mean over all
//     pixels, p95_delta_e its 95th percentile (linear interpolation between order statistics,
//     as numpy.percentile). With dL = blurred render L* - blurred photo L*, mean_abs_delta_l is
//     mean |dL| and lightness_bias is mean dL: a positive bias means the render is too LIGHT
//     (the opposite sign of the tone metric's bias, which measures darkness).

#include <cstddef>
#include <filesystem>
#include <vector>

#include "stipple/metrics/tone_metric.hpp"  // ToneError, the errors of every metric

namespace stipple::metrics {

/// sRGB-encoded colours in [0, 1] (1 = full intensity), 3 floats (R, G, B) per pixel,
/// row-major: pixel (x, y) starts at `values[3 (y * width + x)]`.
struct RgbMap {
  int width = 0;
  int height = 0;
  std::vector<float> values;

  bool empty() const { return width <= 0 || height <= 0; }
};

/// A CIELAB colour (D65), as step 3 above defines it.
struct Lab {
  double L = 0, a = 0, b = 0;
};

/// The figures, all measured on the photo's pixel grid; see step 5 above.
struct ColorFigures {
  double mean_delta_e = 0;      // mean DE2000 between the blurred images
  double p95_delta_e = 0;       // its 95th percentile
  double mean_abs_delta_l = 0;  // mean |blurred render L* - blurred photo L*|
  double lightness_bias = 0;    // mean (blurred render L* - blurred photo L*): > 0 too light
  int width = 0, height = 0;    // the photo's
};

/// The CIELAB colour of sRGB-encoded values (step 3; each cleaned to [0, 1] first).
Lab srgb_to_lab(double r, double g, double b);

/// CIE DE2000 colour difference with kL = kC = kH = 1 (Sharma, Wu & Dalal 2005).
/// Symmetric; 0 exactly for equal colours.
double delta_e_2000(const Lab& first, const Lab& second);

/// The colours of an image file as step 1 above defines them. Throws ToneError("PATH",
/// problem) for the same files as load_darkness.
RgbMap load_rgb(const std::filesystem::path& path);

/// The metric of two colour maps. Throws ToneError("photo" or "render", problem) when a map
/// is empty or its values do not number 3 x width x height.
ColorFigures color_error(const RgbMap& photo, const RgbMap& render);

/// The metric of two image files: load_rgb of each (the photo first), then the maps' metric.
ColorFigures color_error(const std::filesystem::path& photo, const std::filesystem::path& render);

}  // namespace stipple::metrics
