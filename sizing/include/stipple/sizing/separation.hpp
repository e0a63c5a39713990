#pragma once
// Colour separation: a colour photo becomes one coverage map per ink.
//
// The mixing models. Opaque inks (pens): stipple dots of different inks are juxtaposed, not
// printed over each other, so a region's colour is the area-weighted mean of the paper and
// of the inks that cover it:
//
//   color = (1 - sum_k c_k) paper + sum_k c_k ink_k,   c_k >= 0,   sum_k c_k <= 1,
//
// where c_k is the fraction of the region's area that ink k covers. The mean is taken in
// sRGB-encoded values, not in linear light: that is the convention of the gray pipeline
// (a dot's coverage is 1 - the encoded gray) and of the project's metrics, which
// area-average a render's encoded values; the separation reproduces the colour they see.
// Under this model saturated colours are out of gamut (a full red needs magenta and yellow
// each on the whole area): they get the nearest reproducible colour (least squares).
// Transparent process inks (Mixing::overprint, cmyk) multiply where they overlap instead,
// and their gamut holds the overprints: red, green and blue.

#include <array>
#include <span>
#include <string>
#include <vector>

#include "stipple/sizing/gray_image.hpp"

namespace stipple::sizing {

/// An ink: a name (for layers and messages) and its colour, sRGB-encoded, each in [0, 1].
struct SeparationInk {
  std::string name;
  std::array<double, 3> rgb = {0.0, 0.0, 0.0};
};

enum class SeparationModel {
  /// Four inks in the order cyan, magenta, yellow, black (checked by name: "cyan"/"c",
  /// "magenta"/"m", "yellow"/"y", "black"/"k"/"key", any case; or, for other names, by the
  /// colour being nearest to that primary). The colours are taken as given, so a user's own
  /// C, M, Y and K work: with paper and four inks spanning the colour space, the exact
  /// solutions of a colour form a segment on which the black coverage c_K varies linearly
  /// between its smallest and largest value; `gcr` picks c_K on it (grey-component
  /// replacement). With ideal inks over white (R = 1 - c_C - c_K, G = 1 - c_M - c_K,
  /// B = 1 - c_Y - c_K) that is c_K = K_min + gcr (K_max - K_min), K_max = 1 - max(R, G, B),
  /// K_min = max(0, 1 - (R + G + B) / 2) (the least black for which sum c_k <= 1). Colours
  /// without an exact solution (out of gamut: the least-squares projection), and inks that
  /// leave c_K undetermined or span less than the colour space with the paper, take the
  /// palette solution.
  cmyk,
  /// 1 to 16 inks of any colours: the coverages minimizing
  ///   |paper + sum_k c_k (ink_k - paper) - color|^2 + 1e-6 sum_k (c_k + c_k^2)
  /// subject to c_k >= 0 and sum_k c_k <= 1, solved exactly (an active-set method on the
  /// simplex, the paper being an extra ink that takes the rest of the area). The small second
  /// term makes the solution unique and continuous in the colour when several ink mixtures
  /// give the same colour (more than three inks, or inks mixing to one another): it prefers
  /// less total ink, then ink spread evenly; it shifts the reproduced colour by about 1e-5.
  palette,
};

/// How inks that meet combine.
enum class Mixing {
  /// Dots side by side, opaque: the area-weighted mean above.
  juxtapose,
  /// Transparent process inks printed over one another (cmyk only): each ink lets through,
  /// per channel, the share tau_kc = ink_kc / paper_c of the light, so where inks S overlap
  /// the paper shows paper_c prod_{k in S} tau_kc (the multiply blend of PDF and SVG, in
  /// encoded values). Each ink's dots come from its own sample and fall independently of
  /// the others', so a region's colour is the mean over the Demichel weights, which factors:
  ///   color_c = paper_c prod_k (1 - c_k d_kc),   d_kc = 1 - tau_kc,
  /// with c_k the share of the area that ink k covers (overlaps welcome: magenta over yellow
  /// is red). Black takes gcr of the grey component, c_K = gcr min_c (1 - t_c) / d_Kc with
  /// t_c = color_c / paper_c; cyan, magenta and yellow then solve the three channels exactly
  /// (Newton's method on the logarithms, from the ideal-ink solution). With inks that are
  /// not ideal, where they cannot complete gcr's black, black moves to the nearest value
  /// they can complete; colours outside the gamut keep gcr's black and clamp the rest to
  /// [0, 1]. Every colour the inks print comes back (tests/sizing/separation_test.cpp).
  overprint,
};

struct SeparationOptions {
  SeparationModel model = SeparationModel::palette;
  Mixing mixing = Mixing::juxtapose;
  /// Grey-component replacement for cmyk, in [0, 1]: 0 the least black, 1 the most (black
  /// takes the whole grey component). Ignored by palette.
  double gcr = 1.0;
};

/// One coverage map per ink, in the order of `inks`: `maps[k][y * width + x]` in [0, 1], with
/// sum_k maps[k][i] <= 1 + 1e-6 (float rounding) at every pixel when juxtaposed. Overprinted
/// inks are solved per pixel (the closed-form black and a few Newton steps need no table).
///
/// Each colour is solved once: the solution at the nodes of a 33 x 33 x 33 grid over encoded
/// RGB is computed first, and a pixel whose grid cell lies in one piece where the solution is
/// affine in the colour (all eight corners with the same active constraints; such pieces are
/// convex) is interpolated trilinearly, which is then exact. Pixels in cells that straddle
/// two pieces are solved exactly, so every map equals separate_color of its pixel up to float
/// rounding. The result does not depend on the number of threads.
///
/// Throws stipple::InvalidArgument for no inks or more than 16, colours (of inks or paper)
/// not finite or outside [0, 1], gcr outside [0, 1], cmyk without the four inks in order, or
/// an image whose values are not 3 per pixel.
std::vector<std::vector<float>> separate(const RgbImage& image, std::span<const SeparationInk> inks,
                                         std::array<double, 3> paper,
                                         const SeparationOptions& options);

/// The exact solution for one colour (clamped to [0, 1]): what separate gives a pixel of
/// that colour, in double precision. Same validation as separate.
std::vector<double> separate_color(std::array<double, 3> color, std::span<const SeparationInk> inks,
                                   std::array<double, 3> paper, const SeparationOptions& options);

/// The colour that `coverage` (one per ink) shows under the mixing model.
std::array<double, 3> mix_inks(std::span<const double> coverage,
                               std::span<const SeparationInk> inks, std::array<double, 3> paper,
                               Mixing mixing = Mixing::juxtapose);

/// The area each ink's dots must cover so that the separation's shares show although the inks'
/// dots overlap. Each ink is sampled on its own, so its dots fall independently of the other
/// inks'; drawn opaque, in ink order (later inks over earlier ones), ink k then shows where it
/// lies and no later ink does: a_k (1 - a_{k+1}) ... (1 - a_n) on average. With the later inks
/// showing sum_{j>k} c_j of the area (by induction), the share c_k shows when
///   a_k = c_k / (1 - sum_{j>k} c_j),
/// in [0, 1] since sum_k c_k <= 1 (a_k = 1 where the later inks already show all the rest;
/// 0/0 is 0). The last ink keeps its share. In place, per pixel; maps as separate gives them.
void cover_for_overlap(std::vector<std::vector<float>>& coverage);

}  // namespace stipple::sizing
