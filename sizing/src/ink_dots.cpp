#include "stipple/sizing/ink_dots.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace stipple::sizing {

namespace {

// Sub-pixel rows per band: the bands are fixed, so the sums (added band by band in order) do
// not depend on how many threads share them.
constexpr int kBandRows = 32;

struct CellSums {
  double area = 0;  // sub-samples' area, px^2
  double ink = 0;   // darkness integrated over the cell, px^2
  double ink_x = 0, ink_y = 0;
};

}  // namespace

double overlap_corrected_area(double coverage) {
  // Measured coverage of the dots' union when each has the share f = k / 10 of its cell
  // (kMeasured[k]), on flat patches of a sifted sample, A = 2, slope 0.5 (300 x 300 and
  // 257 x 257 px, two seeds, agreeing within 3e-4). Blue noise keeps the dots apart up to
  // f ~ 0.5; past it they overlap, and black needs f ~ 1.7. tests re-measure it.
  static constexpr std::array<double, 18> kMeasured = {
      0.0,    0.1,    0.2,    0.3,    0.4,    0.4999, 0.5992, 0.6944, 0.7803,
      0.8527, 0.9097, 0.9506, 0.9764, 0.9903, 0.9966, 0.9990, 0.9998, 1.0};
  const double c = std::clamp(coverage, 0.0, 1.0);
  for (std::size_t k = 1; k < kMeasured.size(); ++k) {
    if (c <= kMeasured[k]) {
      const double t = (c - kMeasured[k - 1]) / (kMeasured[k] - kMeasured[k - 1]);
      return 0.1 * (double(k - 1) + t);
    }
  }
  return 0.1 * double(kMeasured.size() - 1);
}

std::vector<InkDot> ink_dots(std::span<const Sample> samples, const DarknessMap& darkness,
                             const InkOptions& options) {
  const int width = darkness.width, height = darkness.height;
  if (width <= 0 || height <= 0 || darkness.values.size() != std::size_t(width) * height)
    throw InvalidArgument("ink: empty darkness map");
  for (const float v : darkness.values)
    if (!(v >= 0 && v <= 1)) throw InvalidArgument("ink: darkness outside [0, 1]");
  if (samples.empty()) return {};

  double smallest = std::numeric_limits<double>::infinity();
  for (const Sample& p : samples) smallest = std::min(smallest, p.r);
  // About 30 sub-samples in a smallest cell (area ~ 2 r^2).
  const int s = options.supersample > 0
                    ? options.supersample
                    : std::clamp(int(std::ceil(std::sqrt(15.0) / smallest)), 1, 16);
  const int sub_width = width * s, sub_height = height * s;
  const double step = 1.0 / s;
  const int bands = (sub_height + kBandRows - 1) / kBandRows;

  // The samples whose disk meets each band (a power cell lies inside its own disk).
  std::vector<std::vector<std::uint32_t>> in_band(bands);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& p = samples[i];
    const int b0 = std::clamp(int(std::floor((p.y - p.r) * s)) / kBandRows, 0, bands - 1);
    const int b1 = std::clamp(int(std::floor((p.y + p.r) * s)) / kBandRows, 0, bands - 1);
    for (int b = b0; b <= b1; ++b) in_band[b].push_back(std::uint32_t(i));
  }

  std::vector<std::vector<CellSums>> band_sums(bands);
  tbb::parallel_for(tbb::blocked_range<int>(0, bands, 1), [&](const tbb::blocked_range<int>& r) {
    std::vector<float> power;
    std::vector<std::int32_t> owner;
    for (int b = r.begin(); b != r.end(); ++b) {
      const int row0 = b * kBandRows, row1 = std::min(sub_height, row0 + kBandRows);
      const std::size_t cells = std::size_t(row1 - row0) * sub_width;
      power.assign(cells, std::numeric_limits<float>::infinity());
      owner.assign(cells, -1);
      const auto& list = in_band[b];
      for (std::size_t k = 0; k < list.size(); ++k) {
        const Sample& p = samples[list[k]];
        const double r2 = p.r * p.r;
        // Sub-sample centres (col + 0.5) / s within the disk.
        const int j0 = std::max(row0, int(std::ceil((p.y - p.r) * s - 0.5)));
        const int j1 = std::min(row1 - 1, int(std::floor((p.y + p.r) * s - 0.5)));
        for (int j = j0; j <= j1; ++j) {
          const double dy = (j + 0.5) * step - p.y;
          const double half = std::sqrt(std::max(0.0, r2 - dy * dy));
          const int i0 = std::max(0, int(std::ceil((p.x - half) * s - 0.5)));
          const int i1 = std::min(sub_width - 1, int(std::floor((p.x + half) * s - 0.5)));
          float* pw = &power[std::size_t(j - row0) * sub_width];
          std::int32_t* ow = &owner[std::size_t(j - row0) * sub_width];
          const double dy2 = dy * dy;
          int i = i0;
#if defined(__SSE2__)
          // Four sub-samples at a time, with the scalar loop's operations (two doubles a
          // vector, rounded to float as float() does): the same bits.
          const __m128d step2 = _mm_set1_pd(step), x2 = _mm_set1_pd(p.x);
          const __m128d dy2v = _mm_set1_pd(dy2), r2v = _mm_set1_pd(r2);
          const __m128i kv = _mm_set1_epi32(std::int32_t(k));
          for (; i + 3 <= i1; i += 4) {
            const __m128d c0 = _mm_set_pd(i + 1.5, i + 0.5), c1 = _mm_set_pd(i + 3.5, i + 2.5);
            const __m128d d0 = _mm_sub_pd(_mm_mul_pd(c0, step2), x2);
            const __m128d d1 = _mm_sub_pd(_mm_mul_pd(c1, step2), x2);
            const __m128d v0 = _mm_sub_pd(_mm_add_pd(_mm_mul_pd(d0, d0), dy2v), r2v);
            const __m128d v1 = _mm_sub_pd(_mm_add_pd(_mm_mul_pd(d1, d1), dy2v), r2v);
            const __m128 value = _mm_movelh_ps(_mm_cvtpd_ps(v0), _mm_cvtpd_ps(v1));
            const __m128 old = _mm_loadu_ps(pw + i);
            const __m128 less = _mm_cmplt_ps(value, old);
            _mm_storeu_ps(pw + i, _mm_or_ps(_mm_and_ps(less, value), _mm_andnot_ps(less, old)));
            const __m128i mask = _mm_castps_si128(less);
            const __m128i was = _mm_loadu_si128(reinterpret_cast<const __m128i*>(ow + i));
            _mm_storeu_si128(reinterpret_cast<__m128i*>(ow + i),
                             _mm_or_si128(_mm_and_si128(mask, kv), _mm_andnot_si128(mask, was)));
          }
#endif
          for (; i <= i1; ++i) {
            const double dx = (i + 0.5) * step - p.x;
            const float value = float(dx * dx + dy2 - r2);
            // Strictly less: of equal powers the first sample keeps the sub-sample.
            if (value < pw[i]) {
              pw[i] = value;
              ow[i] = std::int32_t(k);
            }
          }
        }
      }
      std::vector<CellSums>& sums = band_sums[b];
      sums.assign(list.size(), {});
      const double cell = step * step;
      for (int j = row0; j < row1; ++j) {
        const double y = (j + 0.5) * step;
        const float* row_darkness = &darkness.values[std::size_t(j / s) * width];
        const std::int32_t* ow = &owner[std::size_t(j - row0) * sub_width];
        for (int i = 0; i < sub_width; ++i) {
          if (ow[i] < 0) continue;  // uncovered: not for a maximal sample
          CellSums& c = sums[std::size_t(ow[i])];
          const double ink = row_darkness[i / s] * cell;
          c.area += cell;
          c.ink += ink;
          c.ink_x += ink * ((i + 0.5) * step);
          c.ink_y += ink * y;
        }
      }
    }
  });

  std::vector<CellSums> total(samples.size());
  for (int b = 0; b < bands; ++b) {
    const auto& list = in_band[b];
    for (std::size_t k = 0; k < list.size(); ++k) {
      CellSums& t = total[list[k]];
      const CellSums& c = band_sums[b][k];
      t.area += c.area;
      t.ink += c.ink;
      t.ink_x += c.ink_x;
      t.ink_y += c.ink_y;
    }
  }

  std::vector<InkDot> dots;
  dots.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const CellSums& c = total[i];
    if (!(c.ink > 1e-9 * c.area) || c.area <= 0) continue;
    const double coverage = std::min(1.0, c.ink / c.area);
    const double share = options.correct_overlap ? overlap_corrected_area(coverage) : coverage;
    dots.push_back(
        {c.ink_x / c.ink, c.ink_y / c.ink, std::sqrt(share * c.area / std::numbers::pi), i});
  }
  return dots;
}

}  // namespace stipple::sizing
