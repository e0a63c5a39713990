#include "stipple/sizing/stippling_sizing.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "stipple/sampling/types.hpp"

namespace stipple::sizing {

double sampling_cell_side(double rmin) {
  return std::max(1.0, rmin / std::numbers::sqrt2);
}

void limit_slope(std::vector<float>& radii, int columns, int rows, double cell_width,
                 double cell_height, double max_slope) {
  if (!(std::isfinite(max_slope) && max_slope >= 0))
    throw InvalidArgument("the sizing field's slope limit must be finite and >= 0");
  if (radii.size() != std::size_t(columns) * std::size_t(rows))
    throw InvalidArgument("limit_slope: radii do not match the grid");
  if (max_slope == 0) return;
  // A 5 x 5 chamfer: two raster passes over the half-neighbourhoods propagate the cones
  // r(y) + L d(x, y) exactly for d the chamfer distance (at most 3% above Euclidean).
  struct Step {
    int di, dj;
    float cost;
  };
  std::vector<Step> forward;
  for (const auto& [di, dj] :
       {std::pair{-1, 0}, {-2, -1}, {-1, -1}, {0, -1}, {1, -1}, {2, -1}, {-1, -2}, {1, -2}}) {
    forward.push_back({di, dj, float(max_slope * std::hypot(di * cell_width, dj * cell_height))});
  }
  const auto at = [&](int i, int j) -> float& { return radii[std::size_t(j) * columns + i]; };
  const auto relax = [&](int i, int j, int di, int dj, float cost) {
    const int ni = i + di, nj = j + dj;
    if (ni < 0 || nj < 0 || ni >= columns || nj >= rows) return;
    at(i, j) = std::min(at(i, j), at(ni, nj) + cost);
  };
  const auto relax_all = [&](int i, int j, int sign) {
    for (const Step& s : forward) relax(i, j, sign * s.di, sign * s.dj, s.cost);
  };
  // Cells at least two from the sides (and, forward, two rows below the top; backward, two
  // above the bottom) have all eight neighbours: the same minima in the same order, without
  // the bounds checks (a poster's field has 12 million cells).
  const float c0 = forward[0].cost, c1 = forward[1].cost, c2 = forward[2].cost,
              c3 = forward[3].cost, c4 = forward[4].cost, c5 = forward[5].cost,
              c6 = forward[6].cost, c7 = forward[7].cost;
  for (int j = 0; j < rows; ++j) {
    int i = 0;
    if (j >= 2 && columns >= 5) {
      for (; i < 2; ++i) relax_all(i, j, 1);
      float* row = &radii[std::size_t(j) * columns];
      const float* up1 = row - columns;
      const float* up2 = up1 - columns;
      for (; i < columns - 2; ++i) {
        float v = row[i];
        v = std::min(v, row[i - 1] + c0);
        v = std::min(v, up1[i - 2] + c1);
        v = std::min(v, up1[i - 1] + c2);
        v = std::min(v, up1[i] + c3);
        v = std::min(v, up1[i + 1] + c4);
        v = std::min(v, up1[i + 2] + c5);
        v = std::min(v, up2[i - 1] + c6);
        v = std::min(v, up2[i + 1] + c7);
        row[i] = v;
      }
    }
    for (; i < columns; ++i) relax_all(i, j, 1);
  }
  for (int j = rows - 1; j >= 0; --j) {
    int i = columns - 1;
    if (j + 2 < rows && columns >= 5) {
      for (; i > columns - 3; --i) relax_all(i, j, -1);
      float* row = &radii[std::size_t(j) * columns];
      const float* down1 = row + columns;
      const float* down2 = down1 + columns;
      for (; i >= 2; --i) {
        float v = row[i];
        v = std::min(v, row[i + 1] + c0);
        v = std::min(v, down1[i + 2] + c1);
        v = std::min(v, down1[i + 1] + c2);
        v = std::min(v, down1[i] + c3);
        v = std::min(v, down1[i - 1] + c4);
        v = std::min(v, down1[i - 2] + c5);
        v = std::min(v, down2[i + 1] + c6);
        v = std::min(v, down2[i - 1] + c7);
        row[i] = v;
      }
    }
    for (; i >= 0; --i) relax_all(i, j, -1);
  }
}

std::vector<float> local_detail(const std::vector<float>& gray, int columns, int rows) {
  if (gray.size() != std::size_t(columns) * std::size_t(rows))
    throw InvalidArgument("local_detail: gray values do not match the grid");
  // Sobel / 8: the gray's change from one cell to the next (a cell is about r_min / sqrt 2).
  const cv::Mat g(rows, columns, CV_32F, const_cast<float*>(gray.data()));
  cv::Mat gx, gy, magnitude, smooth;
  cv::Sobel(g, gx, CV_32F, 1, 0, 3, 1.0 / 8, 0, cv::BORDER_REFLECT);
  cv::Sobel(g, gy, CV_32F, 0, 1, 3, 1.0 / 8, 0, cv::BORDER_REFLECT);
  cv::magnitude(gx, gy, magnitude);
  cv::GaussianBlur(magnitude, smooth, cv::Size(0, 0), kDetailBlurCells, kDetailBlurCells,
                   cv::BORDER_REFLECT);
  std::vector<float> out(gray.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = float(std::clamp(double(smooth.at<float>(int(i))) / kDetailFullChange, 0.0, 1.0));
  return out;
}

stipple::GridSizing stippling_sizing_field(const GrayImage& image, double rmin, double contrast,
                                           double max_slope, double detail_gain,
                                           double detail_floor) {
  if (image.empty() || image.values.size() != std::size_t(image.width) * image.height)
    throw InvalidArgument("sizing field: empty image");
  if (!std::isfinite(rmin) || rmin <= 0) throw InvalidArgument("rmin must be finite and > 0");
  if (!std::isfinite(contrast) || contrast < 0)
    throw InvalidArgument("contrast must be finite and >= 0");
  if (!std::isfinite(detail_gain) || detail_gain < 0)
    throw InvalidArgument("the detail gain must be finite and >= 0");
  if (!(detail_floor > 0 && detail_floor <= 1))
    throw InvalidArgument("the detail floor must be in (0, 1]");
  const double finest = rmin * detail_floor;

  const double side = sampling_cell_side(rmin);
  const int columns = std::max(1, int(std::ceil(image.width / side - 1e-9)));
  const int rows = std::max(1, int(std::ceil(image.height / side - 1e-9)));
  std::vector<float> g;
  if (columns == image.width && rows == image.height) {
    g = image.values;
  } else {
    const cv::Mat src(image.height, image.width, CV_32F, const_cast<float*>(image.values.data()));
    cv::Mat dst;
    cv::resize(src, dst, cv::Size(columns, rows), 0, 0, cv::INTER_AREA);
    g.assign(dst.begin<float>(), dst.end<float>());
  }
  const std::vector<float> detail =
      detail_gain > 0 ? local_detail(g, columns, rows) : std::vector<float>();
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double gv = std::clamp(double(g[i]), 0.0, 1.0);
    const double finer = detail.empty() ? 1.0 : 1.0 + detail_gain * detail[i];
    const double r = rmin * (1.0 + contrast * gv * gv);
    g[i] = float(finer == 1.0 ? r : std::max(finest, r / finer));
  }
  const double cell_width = double(image.width) / columns;
  const double cell_height = double(image.height) / rows;
  limit_slope(g, columns, rows, cell_width, cell_height, max_slope);
  return stipple::GridSizing(columns, rows, cell_width, cell_height, std::move(g));
}

double coverage_matched_gray(double g, double contrast, double rho, double dot_scale) {
  if (!(contrast > 0) || !(rho > 0) || !(dot_scale > 0) || !std::isfinite(contrast))
    throw InvalidArgument("coverage matching needs contrast, rho and dot scale > 0");
  const double k = rho * std::numbers::pi * dot_scale * dot_scale;
  const double darkness = 1.0 - std::clamp(g, 0.0, 1.0);
  if (darkness >= k) return 0.0;  // as dark as the dots get
  if (darkness <= 0) return 1.0;
  // K / (1 + A g'^2)^2 = darkness  <=>  g'^2 = (sqrt(K / darkness) - 1) / A
  const double g2 = (std::sqrt(k / darkness) - 1.0) / contrast;
  return std::clamp(std::sqrt(std::max(0.0, g2)), 0.0, 1.0);
}

GrayImage coverage_matched(const GrayImage& image, double contrast, double rho, double dot_scale) {
  GrayImage out = image;
  // A lookup table: photos have millions of pixels and the curve is smooth.
  constexpr int n = 4096;
  std::vector<float> table(n + 1);
  for (int i = 0; i <= n; ++i)
    table[i] = float(coverage_matched_gray(double(i) / n, contrast, rho, dot_scale));
  for (float& v : out.values) {
    const double t = std::clamp(double(v), 0.0, 1.0) * n;
    const int i = std::min(n - 1, int(t));
    const double f = t - i;
    v = float(table[i] * (1 - f) + table[i + 1] * f);
  }
  return out;
}

}  // namespace stipple::sizing
