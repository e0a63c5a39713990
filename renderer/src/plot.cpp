// The analysis plot (see plot.hpp), drawn with Cairo's image surface and its PNG writer.

#include "stipple/renderer/plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace stipple::renderer {
namespace {

constexpr int panel_w = 400, panel_h = 410, title_h = 26, pad = 34;

struct Frame {  // the plotting area of a panel, in pixels
  double x0, y0, w, h;
};

void text(cairo_t* cr, double x, double y, const std::string& s, double size = 13) {
  cairo_set_font_size(cr, size);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

std::string fixed(double v, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

Frame panel(cairo_t* cr, int column, int row, const std::string& title) {
  const double x = column * panel_w, y = row * panel_h;
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, x + 10, y + 18, title, 14);
  return {x + pad, y + title_h + 6, panel_w - pad - 12.0, panel_h - title_h - pad - 10.0};
}

void missing(cairo_t* cr, const Frame& f, const std::string& why) {
  cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
  text(cr, f.x0 + 10, f.y0 + f.h / 2, why);
}

void axes(cairo_t* cr, const Frame& f, const std::string& x_lo, const std::string& x_hi,
          const std::string& y_hi) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, f.x0, f.y0, f.w, f.h);
  cairo_stroke(cr);
  text(cr, f.x0 - 2, f.y0 + f.h + 16, x_lo, 11);
  text(cr, f.x0 + f.w - 24, f.y0 + f.h + 16, x_hi, 11);
  text(cr, f.x0 - pad + 2, f.y0 + 10, y_hi, 11);
}

void draw_histogram(cairo_t* cr, const Frame& f, const Histogram& h, double x_lo, double x_hi,
                    const std::string& unit) {
  const std::size_t total = h.total();
  if (total == 0) return missing(cr, f, "no interior items");
  std::size_t peak = *std::max_element(h.counts.begin(), h.counts.end());
  const double bar = f.w * h.bin_width / (x_hi - x_lo);
  cairo_set_source_rgb(cr, 0.25, 0.4, 0.75);
  for (std::size_t i = 0; i < h.counts.size(); ++i) {
    const double lo = h.lo + i * h.bin_width;
    if (lo < x_lo || lo >= x_hi || h.counts[i] == 0) continue;
    const double height = f.h * double(h.counts[i]) / peak;
    cairo_rectangle(cr, f.x0 + (lo - x_lo) / (x_hi - x_lo) * f.w, f.y0 + f.h - height,
                    std::max(bar, 1.0), height);
  }
  cairo_fill(cr);
  axes(cr, f, fixed(x_lo, 1) + unit, fixed(x_hi, 1) + unit, fixed(100.0 * peak / total, 1) + "%");
}

void draw_points(cairo_t* cr, const Frame& f, std::span<const Sample> samples,
                 const PointSetAnalysis& a) {
  const Domain d = a.domain;
  const double scale = std::min(f.w / d.width, f.h / d.height);
  const double ox = f.x0 + (f.w - d.width * scale) / 2, oy = f.y0 + (f.h - d.height * scale) / 2;
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_rectangle(cr, ox, oy, d.width * scale, d.height * scale);
  cairo_stroke(cr);
  if (a.border > 0 && 2 * a.border < std::min(d.width, d.height)) {
    const double dash = 3;
    cairo_set_dash(cr, &dash, 1, 0);
    cairo_rectangle(cr, ox + a.border * scale, oy + a.border * scale,
                    (d.width - 2 * a.border) * scale, (d.height - 2 * a.border) * scale);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  // Dots shrink with the count so that a dense set stays readable.
  const double dot =
      std::clamp(0.3 * std::sqrt(f.w * f.h / std::max<std::size_t>(1, samples.size())), 0.4, 3.0);
  cairo_set_source_rgb(cr, 0, 0, 0);
  for (const Sample& s : samples) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, ox + s.x * scale, oy + s.y * scale, dot, 0, 2 * M_PI);
  }
  cairo_fill(cr);
}

void draw_spectrum(cairo_t* cr, const Frame& f, const SpectrumFigures& s) {
  if (!s.computed) return missing(cr, f, "spectrum not computed");
  const int mu = 2 * s.half_u + 1, mv = 2 * s.half_v + 1;
  // Downsample by taking the maximum of each block, so isolated peaks stay visible.
  const int step = std::max(1, std::max(mu, mv) / 1024 + 1);
  const int iw = (mu + step - 1) / step, ih = (mv + step - 1) / step;
  cairo_surface_t* image = cairo_image_surface_create(CAIRO_FORMAT_RGB24, iw, ih);
  cairo_surface_flush(image);
  unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  for (int j = 0; j < ih; ++j) {
    for (int i = 0; i < iw; ++i) {
      float p = 0;
      for (int y = j * step; y < std::min(mv, (j + 1) * step); ++y)
        for (int x = i * step; x < std::min(mu, (i + 1) * step); ++x)
          p = std::max(p, s.periodogram[std::size_t(y) * mu + x]);
      // log scale: 0.01 black, white noise (1) at two thirds, 10 and above white.
      const double t = std::clamp((std::log10(std::max(double(p), 1e-2)) + 2) / 3, 0.0, 1.0);
      const auto g = static_cast<std::uint32_t>(std::lround(255 * t));
      reinterpret_cast<std::uint32_t*>(data + std::size_t(j) * stride)[i] =
          (g << 16) | (g << 8) | g;
    }
  }
  cairo_surface_mark_dirty(image);
  const double side = std::min(f.w, f.h);
  cairo_save(cr);
  cairo_translate(cr, f.x0 + (f.w - side) / 2, f.y0 + (f.h - side) / 2);
  cairo_scale(cr, side / iw, side / ih);
  cairo_set_source_surface(cr, image, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(image);
}

void draw_curve(cairo_t* cr, const Frame& f, const SpectrumFigures& s,
                const std::vector<double>& values, double y_lo, double y_hi, double reference,
                const std::string& y_label) {
  if (!s.computed) return missing(cr, f, "spectrum not computed");
  const double bin = s.radial_bin_width / s.principal_frequency;
  const double x_hi = bin * values.size();
  auto px = [&](double x) { return f.x0 + x / x_hi * f.w; };
  auto py = [&](double y) {
    return f.y0 + f.h - (std::clamp(y, y_lo, y_hi) - y_lo) / (y_hi - y_lo) * f.h;
  };
  cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
  cairo_move_to(cr, f.x0, py(reference));
  cairo_line_to(cr, f.x0 + f.w, py(reference));
  cairo_move_to(cr, px(1), f.y0);
  cairo_line_to(cr, px(1), f.y0 + f.h);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.8, 0.2, 0.1);
  cairo_set_line_width(cr, 1.2);
  bool pen = false;
  for (std::size_t b = 0; b < values.size(); ++b) {
    if (!std::isfinite(values[b])) {
      pen = false;
      continue;
    }
    const double x = px((b + 0.5) * bin), y = py(values[b]);
    pen ? cairo_line_to(cr, x, y) : cairo_move_to(cr, x, y);
    pen = true;
  }
  cairo_stroke(cr);
  axes(cr, f, "0", fixed(x_hi, 1) + " f/fp", y_label);
}

}  // namespace

void write_analysis_plot(std::span<const Sample> samples, const PointSetAnalysis& a,
                         const std::filesystem::path& file) {
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, 4 * panel_w, 2 * panel_h);
  cairo_t* cr = cairo_create(surface);
  std::unique_ptr<cairo_t, void (*)(cairo_t*)> cr_guard(cr, cairo_destroy);
  std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)> surface_guard(surface,
                                                                             cairo_surface_destroy);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_line_width(cr, 1);

  draw_points(cr,
              panel(cr, 0, 0,
                    std::to_string(a.whole.points) + " points, interior N r²/A " +
                        fixed(a.interior.normalized, 3)),
              samples, a);
  draw_spectrum(cr, panel(cr, 1, 0, "Periodogram (log)"), a.spectrum);
  const auto& s = a.spectrum;
  double peak = 2;
  for (double v : s.radial_power)
    if (std::isfinite(v)) peak = std::max(peak, std::min(v, 10.0));
  draw_curve(cr,
             panel(cr, 2, 0,
                   "Radial power, peak " + fixed(s.peak_power, 2) + " at " +
                       fixed(s.peak_frequency, 2) + " fp"),
             s, s.radial_power, 0, peak, 1, fixed(peak, 1));
  draw_curve(cr, panel(cr, 3, 0, "Anisotropy (dB)"), s, s.anisotropy_db, -10, 10, 0, "10 dB");
  draw_histogram(cr,
                 panel(cr, 0, 1,
                       "Delaunay angles, " + fixed(a.min_angle_degrees, 1) + "° to " +
                           fixed(a.max_angle_degrees, 1) + "°"),
                 a.angles_degrees, 0, 180, "°");
  draw_histogram(cr, panel(cr, 1, 1, "Edge length / r"), a.edge_ratio, 0.8, 2.4, "");
  draw_histogram(cr,
                 panel(cr, 2, 1,
                       "Voronoi aspect, " + fixed(a.min_voronoi_aspect, 3) + " to " +
                           fixed(a.max_voronoi_aspect, 3)),
                 a.voronoi_aspect, 1, 2.2, "");
  draw_histogram(cr, panel(cr, 3, 1, "Edge directions, p = " + fixed(a.orientation_p_value, 3)),
                 a.orientation_degrees, 0, 180, "°");

  cairo_surface_flush(surface);
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("plot: ") + cairo_status_to_string(cairo_status(cr)));
  const cairo_status_t written = cairo_surface_write_to_png(surface, file.c_str());
  if (written != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(file.string() + ": " + cairo_status_to_string(written));
}

}  // namespace stipple::renderer
