#pragma once
// The grid sifter's vector loops (SSE2), each next to its scalar reference: the same
// arithmetic, operation for operation, so that both give the same bits (IEEE addition,
// multiplication, division and square root are exact roundings in either form; no
// contraction into fused multiply-adds on this target). tests/sampling/vector_loops_test.cpp
// runs both on the same data. Without SSE2 the reference is the implementation. Internal to
// the sampling library.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "stipple/sampling/check.hpp"

namespace stipple::sift_detail {

// The loops of a fixed count: body(i) for i = 0, kStep, 2 kStep, ... below count, or below
// kFixed (a constant, so no loop exit to mispredict) when count is no more. The arrays the body
// reads hold entries past count that do not change its outcome.
template <std::size_t kStep, std::size_t kFixed, class Body>
void for_each_step(std::size_t count, Body&& body) {
  static_assert(kFixed % kStep == 0);
  if (count <= kFixed) {
    for (std::size_t i = 0; i < kFixed; i += kStep) body(i);
  } else {
    for (std::size_t i = 0; i < count; i += kStep) body(i);
  }
}

// The crossings of two pairs of circles of radius sqrt(r2), (a0, b0) and (a1, b1), centres in
// X and Y: each pair's point left of the line from a to b in x0, y0, the other in x1, y1.
struct Crossings {
  alignas(16) double x0[2], y0[2], x1[2], y1[2];
};

// The crossings of the circles of radius sqrt(r2) about a and a + e (d2 = |e|^2 > 0): the
// one left of the line from a to a + e in (x0, y0), the other in (x1, y1).
inline void equal_crossings(double ax, double ay, double ex, double ey, double d2, double r2,
                            double& x0, double& y0, double& x1, double& y1) {
  const double h = std::sqrt(std::max(0.0, r2 / d2 - 0.25));  // half chord / d
  const double mx = ax + 0.5 * ex, my = ay + 0.5 * ey;
  x0 = mx - h * ey;
  y0 = my + h * ex;
  x1 = mx + h * ey;
  y1 = my - h * ex;
}

// One pair's crossings into slot k of c (the reference, and the tail of the vector loops).
inline void crossing_scalar(const double* X, const double* Y, std::size_t a, std::size_t b,
                            double r2, Crossings& c, int k) {
  const double ex = X[b] - X[a], ey = Y[b] - Y[a];
  equal_crossings(X[a], Y[a], ex, ey, ex * ex + ey * ey, r2, c.x0[k], c.y0[k], c.x1[k], c.y1[k]);
}

inline Crossings crossings_scalar(const double* X, const double* Y, std::size_t a0, std::size_t b0,
                                  std::size_t a1, std::size_t b1, double r2) {
  Crossings c;
  crossing_scalar(X, Y, a0, b0, r2, c, 0);
  crossing_scalar(X, Y, a1, b1, r2, c, 1);
  return c;
}

inline Crossings crossings_of(const double* X, const double* Y, std::size_t a0, std::size_t b0,
                              std::size_t a1, std::size_t b1, double r2) {
#if defined(__SSE2__)
  const __m128d ax = _mm_set_pd(X[a1], X[a0]), ay = _mm_set_pd(Y[a1], Y[a0]);
  const __m128d ex = _mm_sub_pd(_mm_set_pd(X[b1], X[b0]), ax);
  const __m128d ey = _mm_sub_pd(_mm_set_pd(Y[b1], Y[b0]), ay);
  const __m128d d2 = _mm_add_pd(_mm_mul_pd(ex, ex), _mm_mul_pd(ey, ey));
  // std::max(0.0, v) is v when 0 < v, else 0 (NaN too): _mm_max_pd(v, 0) likewise.
  const __m128d h = _mm_sqrt_pd(
      _mm_max_pd(_mm_sub_pd(_mm_div_pd(_mm_set1_pd(r2), d2), _mm_set1_pd(0.25)), _mm_setzero_pd()));
  const __m128d half = _mm_set1_pd(0.5);
  const __m128d mx = _mm_add_pd(ax, _mm_mul_pd(half, ex));
  const __m128d my = _mm_add_pd(ay, _mm_mul_pd(half, ey));
  const __m128d hx = _mm_mul_pd(h, ex), hy = _mm_mul_pd(h, ey);
  Crossings c;
  _mm_store_pd(c.x0, _mm_sub_pd(mx, hy));
  _mm_store_pd(c.y0, _mm_add_pd(my, hx));
  _mm_store_pd(c.x1, _mm_add_pd(mx, hy));
  _mm_store_pd(c.y1, _mm_sub_pd(my, hx));
  return c;
#else
  return crossings_scalar(X, Y, a0, b0, a1, b1, r2);
#endif
}

// Whether one of the first `count` points (x, y) is at squared distance >= apart from
// (dx, dy), in floats. The vector loop reads all kSlots (a multiple of 4, >= count): those past
// count must be finite.
inline bool any_far_scalar(const float* x, const float* y, std::size_t count, float dx, float dy,
                           float apart) {
  bool far = false;
  for (std::size_t i = 0; i < count; ++i) {
    const float ex = x[i] - dx, ey = y[i] - dy;
    far |= ex * ex + ey * ey >= apart;
  }
  return far;
}

template <int kSlots>
bool any_far(const float* x, const float* y, std::size_t count, float dx, float dy, float apart) {
  static_assert(kSlots % 4 == 0 && kSlots < 32);
  DCHECK_LE(count, std::size_t(kSlots));
#if defined(__SSE2__)
  const __m128 vx = _mm_set1_ps(dx), vy = _mm_set1_ps(dy), limit = _mm_set1_ps(apart);
  int far = 0;
  for (int i = 0; i < kSlots; i += 4) {
    const __m128 ex = _mm_sub_ps(_mm_loadu_ps(x + i), vx);
    const __m128 ey = _mm_sub_ps(_mm_loadu_ps(y + i), vy);
    const __m128 d2 = _mm_add_ps(_mm_mul_ps(ex, ex), _mm_mul_ps(ey, ey));
    far |= _mm_movemask_ps(_mm_cmpge_ps(d2, limit)) << i;
  }
  return (far & ((1 << count) - 1)) != 0;
#else
  return any_far_scalar(x, y, count, dx, dy, apart);
#endif
}

// Whether a point of u (its first u_count) and one of v (v_count), v offset by (dx, dy) from
// u, are at squared distance >= apart, in floats. The vector loop reads all kSlots of v.
inline bool any_apart_scalar(const float* ux, const float* uy, std::size_t u_count, const float* vx,
                             const float* vy, std::size_t v_count, float dx, float dy,
                             float apart) {
  bool far = false;
  for (std::size_t i = 0; i < u_count; ++i) {
    const float ox = dx - ux[i], oy = dy - uy[i];
    for (std::size_t j = 0; j < v_count; ++j) {
      const float x = ox + vx[j], y = oy + vy[j];
      far |= x * x + y * y >= apart;
    }
  }
  return far;
}

template <int kSlots>
bool any_apart(const float* ux, const float* uy, std::size_t u_count, const float* vx,
               const float* vy, std::size_t v_count, float dx, float dy, float apart) {
  static_assert(kSlots % 4 == 0 && kSlots < 32);
  DCHECK_LE(v_count, std::size_t(kSlots));
#if defined(__SSE2__)
  const __m128 limit = _mm_set1_ps(apart);
  __m128 px[kSlots / 4], py[kSlots / 4];
  for (int j = 0; j < kSlots / 4; ++j) {
    px[j] = _mm_loadu_ps(vx + 4 * j);
    py[j] = _mm_loadu_ps(vy + 4 * j);
  }
  int far = 0;
  for (std::size_t i = 0; i < u_count; ++i) {
    const __m128 ox = _mm_set1_ps(dx - ux[i]), oy = _mm_set1_ps(dy - uy[i]);
    for (int j = 0; j < kSlots / 4; ++j) {
      const __m128 x = _mm_add_ps(ox, px[j]), y = _mm_add_ps(oy, py[j]);
      const __m128 d2 = _mm_add_ps(_mm_mul_ps(x, x), _mm_mul_ps(y, y));
      far |= _mm_movemask_ps(_mm_cmpge_ps(d2, limit)) << (4 * j);
    }
  }
  return (far & ((1 << v_count) - 1)) != 0;
#else
  return any_apart_scalar(ux, uy, u_count, vx, vy, v_count, dx, dy, apart);
#endif
}

// Whether two of the points (cx, cy)[0, count + 2) are at squared distance >= reach2, among
// the pairs whose first point is one of the first `count` (the last two, p's and q's centres,
// are tested against those only). The vector loop reads one entry past count + 2: a copy of
// a point it has (padding that changes no answer).
inline bool pairs_apart_scalar(const double* cx, const double* cy, std::size_t count,
                               double reach2) {
  bool far = false;
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t j = i + 1; j < count + 2; ++j) {
      const double dx = cx[j] - cx[i], dy = cy[j] - cy[i];
      far |= dx * dx + dy * dy >= reach2;
    }
  }
  return far;
}

inline bool pairs_apart(const double* cx, const double* cy, std::size_t count, double reach2) {
#if defined(__SSE2__)
  const __m128d limit = _mm_set1_pd(reach2);
  int far = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const __m128d vx = _mm_set1_pd(cx[i]), vy = _mm_set1_pd(cy[i]);
    for (std::size_t j = i + 1; j < count + 2; j += 2) {
      const __m128d dx = _mm_sub_pd(_mm_loadu_pd(cx + j), vx);
      const __m128d dy = _mm_sub_pd(_mm_loadu_pd(cy + j), vy);
      const __m128d d2 = _mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy));
      far |= _mm_movemask_pd(_mm_cmpge_pd(d2, limit));
    }
  }
  return far != 0;
#else
  return pairs_apart_scalar(cx, cy, count, reach2);
#endif
}

}  // namespace stipple::sift_detail
