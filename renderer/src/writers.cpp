#include "stipple/renderer/writers.hpp"

#include "stipple/imageio/image_io.hpp"
#include "stipple/sampling/huge_pages.hpp"

#include "pdf.hpp"
#include "png.hpp"
#include "raster.hpp"
#include "writer_common.hpp"

#include <cairo.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <numbers>
#include <span>
#include <string_view>
#include <vector>

namespace stipple::renderer {

namespace fs = std::filesystem;

namespace detail {

InkGroups group_by_ink(const Drawing& drawing, const Page& page) {
  InkGroups g;
  g.inks = drawing.inks;
  if (g.inks.empty()) g.inks.push_back(Ink{"dots", page.ink});
  g.begin.assign(g.inks.size() + 1, 0);
  for (const Dot& d : drawing.dots) ++g.begin[d.ink + 1];  // validate() checked the indices
  for (std::size_t k = 1; k < g.begin.size(); ++k) g.begin[k] += g.begin[k - 1];
  g.order.resize(drawing.dots.size());
  std::vector<std::size_t> next(g.begin.begin(), g.begin.end() - 1);
  for (std::size_t i = 0; i < drawing.dots.size(); ++i) g.order[next[drawing.dots[i].ink]++] = i;
  return g;
}

namespace {

// The code point of the UTF-8 sequence at s[i] (i advanced past it); U+FFFD and one byte
// for a byte that does not start a valid, shortest-form sequence.
char32_t next_code_point(std::string_view s, std::size_t& i) {
  const unsigned char c = static_cast<unsigned char>(s[i]);
  const int length = c < 0x80           ? 1
                     : (c >> 5) == 0x6  ? 2
                     : (c >> 4) == 0xE  ? 3
                     : (c >> 3) == 0x1E ? 4
                                        : 0;
  if (length == 0 || i + std::size_t(length) > s.size()) {
    ++i;
    return length == 1 ? c : 0xFFFD;
  }
  char32_t cp = length == 1 ? c : c & (0x7F >> length);
  for (int k = 1; k < length; ++k) {
    const unsigned char b = static_cast<unsigned char>(s[i + std::size_t(k)]);
    if ((b >> 6) != 0x2) {
      ++i;
      return 0xFFFD;
    }
    cp = cp << 6 | (b & 0x3F);
  }
  static constexpr char32_t kShortest[5] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kShortest[length] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {
    ++i;
    return 0xFFFD;
  }
  i += std::size_t(length);
  return cp;
}

}  // namespace

std::string metadata_toml(const Drawing& drawing, bool ascii) {
  auto basic = [ascii](std::string_view s) {
    std::string out = "\"";
    for (std::size_t i = 0; i < s.size();) {
      const unsigned char c = static_cast<unsigned char>(s[i]);
      if (ascii && c >= 0x80) {
        const char32_t cp = next_code_point(s, i);
        char buf[16];
        if (cp > 0xFFFF) {
          std::snprintf(buf, sizeof buf, "\\U%08x", unsigned(cp));
        } else {
          std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(cp));
        }
        out += buf;
        continue;
      }
      ++i;
      if (c == '"' || c == '\\') {
        out += '\\';
        out += char(c);
      } else if (c == '\n') {
        out += "\\n";
      } else if (c < 0x20 || c == 0x7F) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", c);
        out += buf;
      } else {
        out += char(c);
      }
    }
    return out + "\"";
  };
  std::string out;
  for (const auto& [key, value] : drawing.metadata) {
    out += basic(key);
    out += " = ";
    const bool controls = std::any_of(value.begin(), value.end(), [ascii](unsigned char c) {
      return (c < 0x20 && c != '\n' && c != '\t') || c == 0x7F || (ascii && c >= 0x80);
    });
    if (value.find('\n') != std::string::npos && !controls &&
        value.find("'''") == std::string::npos && value.back() != '\'') {
      out += "'''\n" + value + "'''";  // the newline after ''' is not part of the value
    } else {
      out += basic(value);
    }
    out += '\n';
  }
  return out;
}

}  // namespace detail

namespace {

using detail::group_by_ink;
using detail::InkGroups;
using detail::metadata_toml;

constexpr double kMmPerInch = 25.4;
constexpr double kPointsPerMm = 72.0 / kMmPerInch;
constexpr std::size_t kDotsPerPath = 2000;

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

bool is_gray(const Color& c) {
  return c.r == c.g && c.g == c.b;
}

std::uint8_t to_byte(double v) {
  return std::uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255));
}

void check_cairo(cairo_status_t status, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw RenderError(std::string(what) + ": " + cairo_status_to_string(status));
}

// Cairo user units of `units_per_mm` (points for PDF, pixels for raster) to drawing units.
void set_drawing_transform(cairo_t* cr, const Placement& pl, double units_per_mm) {
  cairo_scale(cr, units_per_mm, units_per_mm);
  cairo_translate(cr, pl.offset_x_mm, pl.offset_y_mm);
  cairo_scale(cr, pl.scale_mm, pl.scale_mm);
}

// The 8 bits Cairo composites for a color channel in [0, 1] (through pixman's 16 bits).
unsigned cairo_byte(double v) {
  return unsigned(std::clamp(v, 0.0, 1.0) * 65535 + 0.5) >> 8;
}

// Pixels of rows [row0, row0 + height) of a raster: `bytes` per pixel (1: A8 coverage; 4:
// native-endian premultiplied RGB24/ARGB32, opaque inks). data points at row row0.
struct Canvas {
  unsigned char* data;
  std::ptrdiff_t stride;
  int width, height, bytes;
  int row0 = 0;
};

// Composites the opaque pixel `src` OVER *p with coverage a in [0, 255], channel by channel.
inline void over(std::uint32_t* p, std::uint32_t src, unsigned a) {
  if (a == 255) {
    *p = src;
    return;
  }
  const std::uint32_t dst = *p;
  std::uint32_t out = 0;
  for (int shift = 0; shift < 32; shift += 8)
    out |= std::uint32_t(raster::blend_byte((dst >> shift) & 0xFF, (src >> shift) & 0xFF, a))
           << shift;
  *p = out;
}

// Draws `dots_of(k)` (indices into drawing.dots) ink by ink in the drawing's order, each dot
// composited OVER what is there with its exact-area coverage (raster.hpp), a dot's center and
// radius mapped by x' = ox + scale x (the same for y).
template <class DotsOf>
void draw_dots(const Canvas& canvas, const Drawing& drawing, const InkGroups& groups, double scale,
               double ox, double oy, DotsOf&& dots_of) {
  const int row_end = canvas.row0 + canvas.height;
  unsigned char* const origin = canvas.data - std::ptrdiff_t(canvas.row0) * canvas.stride;
  const auto each_dot = [&](std::span<const std::size_t> dots, auto&& pixel) {
    for (const std::size_t i : dots) {
      const Dot& d = drawing.dots[i];
      const double x = ox + scale * d.x, y = oy + scale * d.y, r = scale * d.radius;
      if (drawing.shape == DotShape::square) {
        raster::square_coverage(x, y, r, canvas.width, canvas.row0, row_end, pixel);
      } else {
        raster::disk_coverage(x, y, r, canvas.width, canvas.row0, row_end, pixel);
      }
    }
  };
  std::vector<unsigned char> before;  // overprint: the canvas before the ink being drawn
  for (std::size_t k = 0; k < groups.inks.size(); ++k) {
    const std::span<const std::size_t> dots = dots_of(k);
    if (dots.empty()) continue;
    if (canvas.bytes == 1) {
      each_dot(dots, [&](int x, int y, double c) {
        const unsigned a = raster::coverage_byte(c);
        unsigned char& p = origin[y * canvas.stride + x];
        p = a == 255 ? 255 : raster::blend_byte(p, 255, a);
      });
    } else if (drawing.overprint) {
      // Multiply: where the ink lies, a pixel becomes ink x (what was there before the ink),
      // premultiplied: ink x (1 - alpha + color) over a transparent paper shows the ink.
      const Color& ink = groups.inks[k].color;
      const unsigned ink_byte[3] = {cairo_byte(ink.b), cairo_byte(ink.g), cairo_byte(ink.r)};
      before.assign(canvas.data, canvas.data + canvas.stride * canvas.height);
      each_dot(dots, [&](int x, int y, double c) {
        const unsigned a = raster::coverage_byte(c);
        auto* p = reinterpret_cast<std::uint32_t*>(origin + y * canvas.stride) + x;
        std::uint32_t under;  // `before` holds the canvas's rows, from row0
        std::memcpy(&under,
                    before.data() + (y - canvas.row0) * canvas.stride + std::ptrdiff_t(x) * 4, 4);
        const unsigned alpha = under >> 24;
        std::uint32_t src = 0xFF000000u;
        for (int channel = 0; channel < 3; ++channel) {
          const unsigned b = (under >> (8 * channel)) & 0xFF;
          src |= std::uint32_t((ink_byte[channel] * (255 - alpha + b) + 127) / 255)
                 << (8 * channel);
        }
        over(p, src, a);
      });
    } else {
      const Color& ink = groups.inks[k].color;
      const std::uint32_t src =
          0xFF000000u | cairo_byte(ink.r) << 16 | cairo_byte(ink.g) << 8 | cairo_byte(ink.b);
      each_dot(dots, [&](int x, int y, double c) {
        const unsigned a = raster::coverage_byte(c);
        auto* p = reinterpret_cast<std::uint32_t*>(origin + y * canvas.stride) + x;
        over(p, src, a);
      });
    }
  }
}

// The sub-pixels per pixel side at which the dots are drawn. Compositing each dot's exact
// coverage OVER the others treats two dots sharing a pixel as if they covered independent
// parts of it, which small dots do not: touching dots leave the pixel lighter than their
// union, and the PNG of a fine stipple prints lighter than its PDF (hubble_deep_field.jpg at
// 300 dpi, dots of about 2.5 px: a bias of -0.012 in `stipple tone`, -0.002 at 600 dpi). The
// error goes with the share of a dot's ink on its rim pixels, about 2 / r for radius r px,
// so dots are drawn at sub-pixels that make their median radius at least kMinSubpixelRadius.
constexpr double kMinSubpixelRadius = 4.0;
constexpr int kMaxSupersample = 4;

int dot_supersample(const Drawing& drawing, double scale) {
  if (drawing.dots.empty()) return 1;
  std::vector<double> radii;
  radii.reserve(drawing.dots.size());
  for (const Dot& d : drawing.dots) radii.push_back(scale * d.radius);
  const auto mid = radii.begin() + std::ptrdiff_t(radii.size() / 2);
  std::nth_element(radii.begin(), mid, radii.end());
  if (!(*mid > 0)) return 1;
  return std::clamp(int(std::ceil(kMinSubpixelRadius / *mid - 1e-9)), 1, kMaxSupersample);
}

void set_rgb(cairo_t* cr, const Color& c) {
  cairo_set_source_rgb(cr, c.r, c.g, c.b);
}

// zlib level and libpng filter of the rasters that OpenImageIO writes (TIFF, ...; PNG has its
// own encoder, png.cpp), picked with bench_writers (40k dots, 2362^2 px): stipple pages are
// flat paper and flat ink, which level 1 without row filters already squeezes well.
constexpr int kPngCompressionLevel = 1;
constexpr int kPngFilter = 0x08;  // PNG_FILTER_NONE

struct FreeDeleter {
  void operator()(unsigned char* p) const { std::free(p); }
};
using PixelBuffer = std::unique_ptr<unsigned char[], FreeDeleter>;

// An uninitialized pixel buffer. Large ones are asked for in huge pages where the kernel
// offers them: first touching 22 MB in 4 kB pages costs more than drawing 40k dots.
PixelBuffer pixel_buffer(std::size_t bytes) {
  const std::size_t size = (bytes + huge_page_bytes - 1) / huge_page_bytes * huge_page_bytes;
  PixelBuffer p(static_cast<unsigned char*>(std::aligned_alloc(huge_page_bytes, size)));
  if (!p)
    throw RenderError("not enough memory for a raster of " + std::to_string(bytes) + " bytes");
  advise_huge_pages(p.get(), size);  // whole huge pages: aligned, and size rounded up to them
  return p;
}

// The rows of the sub-pixel bands (BandedRaster): every band starts at a multiple of it.
constexpr int kSubpixelBandRows = 64;
// The rows drawn above and below a band for its strokes (BandedRaster::draw_band).
constexpr int kStrokeMarginRows = 8;

// The pixels of one band, as BandedRaster::row(y, scratch) draws them.
struct BandScratch {
  PixelBuffer pixels;
  int band = -1;          // the band drawn into pixels, -1 for none
  int surface_begin = 0;  // the row of pixels[0]
};

// A page's raster in Cairo's pixels, made a band of rows at a time, top to bottom: the paper,
// the dots (raster.hpp, straight into the pixels: `one_color`, A8 coverage; otherwise RGB24 or
// ARGB32 colors), then the edges by Cairo, each band through an image surface whose device
// offset puts it at its rows. The memory is a band per thread drawing one (plus, for small
// dots, a sub-pixel band per thread), not the page. The dots of every row are those of the
// page drawn whole: a dot's coverage of a row does not depend on the rows drawn (raster.hpp),
// the sub-pixel bands sit at the same rows whatever the band height, and each pixel sees the
// same dots in the same order. The strokes may differ by a level here and there
// (writer_common.hpp). A band's dots are drawn a sub-pixel band (kSubpixelBandRows rows) at a
// time, side by side; each band is drawn into a BandScratch, so that several threads can draw
// different bands at once (row(y, scratch) is const).
class BandedRaster {
 public:
  BandedRaster(const Drawing& drawing, const Page& page, const InkGroups& groups, RasterSize size,
               cairo_format_t format, bool one_color, int band_rows)
      : drawing_(drawing),
        page_(page),
        groups_(groups),
        size_(size),
        format_(format),
        one_color_(one_color),
        bytes_(one_color ? 1 : 4),
        stride_(cairo_format_stride_for_width(format, size.width)),
        pl_(place(drawing, page)),
        // Pixels per mm in x and y differ slightly after rounding the raster size; use x's.
        px_per_mm_(size.width / page.width_mm),
        scale_(px_per_mm_ * pl_.scale_mm),
        ox_(px_per_mm_ * pl_.offset_x_mm),
        oy_(px_per_mm_ * pl_.offset_y_mm),
        n_(dot_supersample(drawing, scale_)) {
    // Whole sub-pixel bands; no taller than the page needs.
    const int page_rows = (size.height + kSubpixelBandRows - 1) / kSubpixelBandRows;
    if (band_rows == 0) {
      band_rows = std::size_t(stride_) * std::size_t(size.height) <= detail::whole_raster_bytes
                      ? size.height
                      : detail::raster_band_rows;
    }
    band_rows_ = std::clamp((band_rows + kSubpixelBandRows - 1) / kSubpixelBandRows, 1, page_rows) *
                 kSubpixelBandRows;
    list_dots();
    list_strokes();
    if (n_ > 1) sub_stride_ = std::ptrdiff_t(size.width) * n_ * bytes_;
  }

  // Whether the page is one band.
  bool whole() const { return band_rows_ >= size_.height; }
  int stride() const { return stride_; }

  // Row y's pixels in Cairo's format (its band is drawn unless it is the one held: rows in
  // order draw each band once).
  const unsigned char* row(int y) { return row(y, scratch_); }
  // Row y's pixels, drawing its band into `scratch` unless it holds that band already.
  const unsigned char* row(int y, BandScratch& scratch) const {
    const int band = y / band_rows_;
    if (scratch.band != band) draw_band(band, scratch);
    return scratch.pixels.get() + std::ptrdiff_t(y - scratch.surface_begin) * stride_;
  }

 private:
  void list_dots() {
    // Each dot is listed, per ink, in every sub-pixel band its extent touches.
    const int rows = kSubpixelBandRows;
    const int bands = (size_.height + rows - 1) / rows;
    dots_.assign(std::size_t(bands), std::vector<std::vector<std::size_t>>(groups_.inks.size()));
    for (std::size_t k = 0; k < groups_.inks.size(); ++k) {
      for (const std::size_t i : groups_.dots_of(k)) {
        const Dot& d = drawing_.dots[i];
        const double y = oy_ + scale_ * d.y, r = scale_ * d.radius;
        // Generous by a pixel: a dot's pixels are found by the dot itself.
        const double lo = std::floor(y - r) - 1, hi = std::ceil(y + r) + 1;
        if (!(hi >= 0 && lo < size_.height)) continue;  // also drops NaN
        const int first = std::max(0, int(std::max(lo, 0.0)) / rows);
        const int last = std::min(bands - 1, int(std::min(hi, double(size_.height))) / rows);
        for (int b = first; b <= last; ++b) dots_[std::size_t(b)][k].push_back(i);
      }
    }
  }

  // Each polyline in every band its extent (plus the stroke's half width and a margin)
  // touches; one whose extent is not finite in every band.
  void list_strokes() {
    const int bands = (size_.height + band_rows_ - 1) / band_rows_;
    strokes_.assign(std::size_t(bands), {});
    const double reach = 0.5 * scale_ * drawing_.stroke_width + 2;
    for (std::size_t i = 0; i < drawing_.strokes.size(); ++i) {
      const Stroke& s = drawing_.strokes[i];
      if (s.size() < 2) continue;
      double lo = s[0].y, hi = s[0].y;
      for (const Point2& p : s) {
        lo = std::min(lo, p.y);
        hi = std::max(hi, p.y);
      }
      lo = oy_ + scale_ * lo - reach;
      hi = oy_ + scale_ * hi + reach;
      int first = 0, last = bands - 1;
      if (std::isfinite(lo) && std::isfinite(hi)) {
        if (!(hi >= 0 && lo < size_.height)) continue;
        first = std::max(0, int(std::max(lo, 0.0)) / band_rows_);
        last = std::min(bands - 1, int(std::min(hi, double(size_.height))) / band_rows_);
      }
      for (int b = first; b <= last; ++b) strokes_[std::size_t(b)].push_back(i);
    }
  }

  // Cairo's surface holds the band and up to kStrokeMarginRows more on each side: the
  // strokes' coverage of the rows at a surface's top edge differs most often from that of the
  // same rows inside the page, so the band's rows are kept away from the edges that the page
  // has not. What the margins receive is thrown away.
  void draw_band(int band, BandScratch& scratch) const {
    if (!scratch.pixels) {
      scratch.pixels =
          pixel_buffer(std::size_t(stride_) *
                       std::size_t(std::min(size_.height, band_rows_ + 2 * kStrokeMarginRows)));
    }
    scratch.band = -1;  // until drawn
    const int band_begin = band * band_rows_;
    const int rows = std::min(band_rows_, size_.height - band_begin);
    const int band_end = band_begin + rows;
    const int surface_begin = std::max(0, band_begin - kStrokeMarginRows);
    const int surface_rows = std::min(size_.height, band_end + kStrokeMarginRows) - surface_begin;
    unsigned char* const pixels = scratch.pixels.get();
    std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
        cairo_image_surface_create_for_data(pixels, format_, size_.width, surface_rows, stride_),
        cairo_surface_destroy);
    check_cairo(cairo_surface_status(surface.get()), "cannot create the raster");
    cairo_surface_set_device_offset(surface.get(), 0, -surface_begin);
    std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()),
                                                          cairo_destroy);
    // One color: coverage only, the paper is blended in when the rows are converted.
    const bool one_color = one_color_;
    const auto set_color = [one_color](cairo_t* c, const Color& color) {
      if (one_color) {
        cairo_set_source_rgba(c, 0, 0, 0, 1);
      } else {
        set_rgb(c, color);
      }
    };
    if (one_color_ || page_.transparent_paper) {
      std::memset(pixels, 0, std::size_t(stride_) * std::size_t(surface_rows));
    } else {
      set_color(cr.get(), page_.paper);
      cairo_set_operator(cr.get(), CAIRO_OPERATOR_SOURCE);
      cairo_paint(cr.get());
      cairo_set_operator(cr.get(), CAIRO_OPERATOR_OVER);
    }
    cairo_surface_flush(surface.get());
    draw_band_dots(pixels + std::ptrdiff_t(band_begin - surface_begin) * stride_, band_begin,
                   band_end);
    cairo_surface_mark_dirty(surface.get());
    // The edges: Cairo, on top of the dots as in the other formats.
    const std::vector<std::size_t>& strokes = strokes_[std::size_t(band)];
    if (!strokes.empty()) {
      cairo_save(cr.get());
      set_drawing_transform(cr.get(), pl_, px_per_mm_);
      set_color(cr.get(), page_.ink);
      cairo_set_line_width(cr.get(), drawing_.stroke_width);
      cairo_set_line_cap(cr.get(), CAIRO_LINE_CAP_ROUND);
      cairo_set_line_join(cr.get(), CAIRO_LINE_JOIN_ROUND);
      // One stroke per polyline: Cairo then scans only its extents, a fraction of the time
      // (crossings of two polylines are composited rather than united).
      for (const std::size_t i : strokes) {
        const Stroke& s = drawing_.strokes[i];
        cairo_move_to(cr.get(), s[0].x, s[0].y);
        for (std::size_t j = 1; j < s.size(); ++j) cairo_line_to(cr.get(), s[j].x, s[j].y);
        cairo_stroke(cr.get());
      }
      cairo_restore(cr.get());
    }
    check_cairo(cairo_status(cr.get()), "cannot draw");
    cairo_surface_flush(surface.get());
    scratch.band = band;
    scratch.surface_begin = surface_begin;
  }

  // The dots of the rows [begin, end) (a band, whose first row is at `pixels`), a sub-pixel
  // band at a time, side by side. Small dots (n_ > 1) are drawn at n x n sub-pixels, each
  // sub-pixel starting as its pixel, and each pixel becomes the mean of its sub-pixels.
  void draw_band_dots(unsigned char* pixels, int begin, int end) const {
    const int first = begin / kSubpixelBandRows;
    const int count = (end - begin + kSubpixelBandRows - 1) / kSubpixelBandRows;
    // Isolated, so that a caller's thread-local scratch is not taken over meanwhile.
    tbb::this_task_arena::isolate([&] {
      tbb::parallel_for(first, first + count, [&](int b) {
        const int y0 = b * kSubpixelBandRows, rows = std::min(kSubpixelBandRows, end - y0);
        draw_subband_dots(pixels + std::ptrdiff_t(y0 - begin) * stride_, y0, rows);
      });
    });
  }

  // The dots of the sub-pixel band of `rows` rows from row y0 (at `band_pixels`).
  void draw_subband_dots(unsigned char* band_pixels, int y0, int rows) const {
    const auto& listed = dots_[std::size_t(y0 / kSubpixelBandRows)];
    const auto dots_of = [&](std::size_t k) { return std::span<const std::size_t>(listed[k]); };
    if (n_ == 1) {
      const Canvas canvas{band_pixels, stride_, size_.width, rows, bytes_, y0};
      draw_dots(canvas, drawing_, groups_, scale_, ox_, oy_, dots_of);
      return;
    }
    const int n = n_, bytes = bytes_, width = size_.width;
    const std::ptrdiff_t sub_stride = sub_stride_;
    const int area = n * n;
    std::vector<unsigned char>& subpixels = subpixels_.local();
    subpixels.resize(std::size_t(sub_stride) * kSubpixelBandRows * std::size_t(n));
    const Canvas sub{subpixels.data(), sub_stride, width * n, rows * n, bytes};
    for (int y = 0; y < rows; ++y) {  // every sub-pixel starts as its pixel
      const unsigned char* in = band_pixels + std::ptrdiff_t(y) * stride_;
      unsigned char* out = subpixels.data() + std::ptrdiff_t(y) * n * sub_stride;
      for (int x = 0; x < width; ++x)
        for (int i = 0; i < n; ++i)
          std::memcpy(out + (std::ptrdiff_t(x) * n + i) * bytes, in + std::ptrdiff_t(x) * bytes,
                      std::size_t(bytes));
      for (int j = 1; j < n; ++j) std::memcpy(out + j * sub_stride, out, std::size_t(sub_stride));
    }
    draw_dots(sub, drawing_, groups_, scale_ * n, ox_ * n, (oy_ - y0) * n, dots_of);
    for (int y = 0; y < rows; ++y) {
      unsigned char* out = band_pixels + std::ptrdiff_t(y) * stride_;
      const unsigned char* in = subpixels.data() + std::ptrdiff_t(y) * n * sub_stride;
      for (int x = 0; x < width; ++x) {
        for (int c = 0; c < bytes; ++c) {
          unsigned sum = 0;
          for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
              sum += in[j * sub_stride + (std::ptrdiff_t(x) * n + i) * bytes + c];
          out[std::ptrdiff_t(x) * bytes + c] = std::uint8_t((sum + area / 2) / area);
        }
      }
    }
  }

  const Drawing& drawing_;
  const Page& page_;
  const InkGroups& groups_;
  const RasterSize size_;
  const cairo_format_t format_;
  const bool one_color_;
  const int bytes_;
  const int stride_;
  const Placement pl_;
  const double px_per_mm_, scale_, ox_, oy_;
  const int n_;  // sub-pixels per pixel side (dot_supersample)
  int band_rows_ = kSubpixelBandRows;
  std::vector<std::vector<std::vector<std::size_t>>> dots_;  // [sub-pixel band][ink] -> dots
  std::vector<std::vector<std::size_t>> strokes_;            // [band] -> polylines
  std::ptrdiff_t sub_stride_ = 0;
  // Each thread's sub-pixels (n_ > 1), a sub-pixel band's.
  mutable tbb::enumerable_thread_specific<std::vector<unsigned char>> subpixels_;
  BandScratch scratch_;  // row(y)'s
};

}  // namespace

namespace detail {

void write_raster(const Drawing& drawing, const Page& page, const fs::path& file, int band_rows) {
  const RasterSize size = raster_size(page);
  if (std::uint64_t(size.width) * std::uint64_t(size.height) > max_raster_pixels_for(file) ||
      size.width > max_raster_side || size.height > max_raster_side) {
    throw RenderError("raster of " + std::to_string(size.width) + " x " +
                      std::to_string(size.height) + " pixels is too large (lower --dpi)");
  }
  const bool is_png = lower_extension(file) == ".png";
  const InkGroups groups = group_by_ink(drawing, page);
  // The colors that actually reach the page.
  std::vector<Color> used;
  for (std::size_t k = 0; k < groups.inks.size(); ++k)
    if (!groups.dots_of(k).empty()) used.push_back(groups.inks[k].color);
  if (std::any_of(drawing.strokes.begin(), drawing.strokes.end(),
                  [](const Stroke& s) { return s.size() >= 2; })) {
    used.push_back(page.ink);
  }
  const bool transparent = page.transparent_paper;
  // WebP holds only RGB and RGBA: a gray page goes to it as RGB.
  const bool gray = lower_extension(file) != ".webp" &&
                    std::all_of(used.begin(), used.end(), is_gray) &&
                    (transparent || is_gray(page.paper));
  const int color_channels = gray ? 1 : 3;
  const int channels = color_channels + (transparent ? 1 : 0);
  // One color on the page: rasterize coverage only (A8, a quarter of the memory traffic) and
  // blend it with the paper while converting.
  const bool one_color = used.empty() || std::all_of(used.begin(), used.end(), [&](const Color& c) {
                           return to_byte(c.r) == to_byte(used[0].r) &&
                                  to_byte(c.g) == to_byte(used[0].g) &&
                                  to_byte(c.b) == to_byte(used[0].b);
                         });
  const cairo_format_t format = one_color     ? CAIRO_FORMAT_A8
                                : transparent ? CAIRO_FORMAT_ARGB32
                                              : CAIRO_FORMAT_RGB24;
  BandedRaster raster(drawing, page, groups, size, format, one_color, band_rows);

  // lut[c][a]: channel c of a pixel of coverage a (one color).
  unsigned char lut[4][256];
  if (one_color) {
    const Color ink = used.empty() ? page.ink : used[0];
    const double ink_c[3] = {ink.r, ink.g, ink.b};
    const double paper_c[3] = {page.paper.r, page.paper.g, page.paper.b};
    for (int a = 0; a < 256; ++a) {
      for (int c = 0; c < color_channels; ++c) {
        lut[c][a] = transparent ? to_byte(ink_c[c])
                                : to_byte(paper_c[c] + (ink_c[c] - paper_c[c]) * (a / 255.0));
      }
      if (transparent) lut[color_channels][a] = std::uint8_t(a);
    }
  }
  // A row of the output, width * channels bytes, from the raster's row `in`.
  const auto convert_row = [&](const unsigned char* in, unsigned char* out) {
    if (one_color) {
      if (channels == 1) {
        for (int x = 0; x < size.width; ++x) out[x] = lut[0][in[x]];
      } else {
        for (int x = 0; x < size.width; ++x)
          for (int c = 0; c < channels; ++c) out[channels * x + c] = lut[c][in[x]];
      }
      return;
    }
    const auto* row = reinterpret_cast<const std::uint32_t*>(in);
    for (int x = 0; x < size.width; ++x) {
      const std::uint32_t p = row[x];  // native-endian (premultiplied) ARGB
      unsigned rgb[3] = {(p >> 16) & 0xFF, (p >> 8) & 0xFF, p & 0xFF};
      const unsigned a = transparent ? p >> 24 : 255;
      if (transparent && a != 255) {
        for (unsigned& v : rgb) v = a ? (v * 255 + a / 2) / a : 0;
      }
      unsigned char* o = out + std::size_t(x) * channels;
      if (gray) {
        o[0] = std::uint8_t(rgb[1]);
      } else {
        o[0] = std::uint8_t(rgb[0]);
        o[1] = std::uint8_t(rgb[1]);
        o[2] = std::uint8_t(rgb[2]);
      }
      if (transparent) o[color_channels] = std::uint8_t(a);
    }
  };

  if (is_png) {  // rows straight from the bands into the encoder
    png::Header header{size.width, size.height, channels, page.dpi, {}};
    // Each metadata pair a tEXt chunk, except the two names the writer sets itself.
    for (const auto& [key, value] : drawing.metadata)
      if (key != "Software" && key != "oiio:ColorSpace") header.text.emplace_back(key, value);
    header.text.emplace_back("oiio:ColorSpace", "sRGB");
    header.text.emplace_back("Software", "stipple");
    // Bands side by side: from the page drawn whole once, or each drawn by its thread.
    const unsigned char* const page_rows = raster.whole() ? raster.row(0) : nullptr;
    tbb::enumerable_thread_specific<BandScratch> scratch;
    png::write(file, header, [&](int first, int rows, unsigned char* out, std::size_t stride) {
      for (int i = 0; i < rows; ++i) {
        const int y = first + i;
        const unsigned char* in = page_rows ? page_rows + std::ptrdiff_t(y) * raster.stride()
                                            : raster.row(y, scratch.local());
        convert_row(in, out + std::size_t(i) * stride);
      }
    });
    return;
  }

  // OpenImageIO takes the whole raster.
  std::vector<unsigned char> pixels(std::size_t(size.width) * size.height * channels);
  for (int y = 0; y < size.height; ++y)
    convert_row(raster.row(y), pixels.data() + std::size_t(y) * size.width * channels);

  imageio::RasterFile file_pixels;
  file_pixels.width = size.width;
  file_pixels.height = size.height;
  file_pixels.channels = channels;
  file_pixels.alpha_last = transparent;
  file_pixels.pixels = pixels.data();
  file_pixels.dpi = page.dpi;
  // First, so that a key can never replace one of the writer's settings.
  file_pixels.attributes.assign(drawing.metadata.begin(), drawing.metadata.end());
  // Formats other than PNG drop unknown names; TIFF, JPEG, ... keep an ImageDescription.
  if (!drawing.metadata.empty())
    file_pixels.attributes.emplace_back("ImageDescription", metadata_toml(drawing));
  std::string error;
  if (!imageio::write_image(file, file_pixels, error)) throw RenderError(error);
}

}  // namespace detail

namespace {

// Buffered output for the SVG writer: numbers go straight into the buffer (no std::string or
// stream per dot), and the buffer goes to the file in 1 MB writes.
class SvgStream {
 public:
  explicit SvgStream(const fs::path& file) : f_(std::fopen(file.c_str(), "wb"), std::fclose) {
    if (!f_) throw RenderError("cannot open for writing");
  }

  SvgStream& operator<<(std::string_view s) {
    if (s.size() > kCapacity - n_) {
      flush();
      if (s.size() > kCapacity) return write(s.data(), s.size()), *this;
    }
    std::memcpy(buf_.get() + n_, s.data(), s.size());
    n_ += s.size();
    return *this;
  }
  SvgStream& operator<<(char c) { return *this << std::string_view(&c, 1); }

  // A fixed-point number with `decimals` (3 or 4) digits, trailing zeros dropped, no "-0".
  void number(double v, int decimals = 3) {
    if (kCapacity - n_ < 32) flush();
    char* p = buf_.get() + n_;
    const double scale = decimals == 4 ? 1e4 : 1e3;
    const double q = std::round(v * scale);
    if (!(std::abs(q) < 9e15)) {  // outside the page by far (or not finite): let to_chars say
      n_ =
          std::size_t(std::to_chars(p, p + 32, v, std::chars_format::general, 10).ptr - buf_.get());
      return;
    }
    std::int64_t i = std::int64_t(q);
    if (i < 0) {
      *p++ = '-';
      i = -i;
    }
    const std::int64_t unit = decimals == 4 ? 10'000 : 1'000;
    p = std::to_chars(p, p + 20, i / unit).ptr;
    std::int64_t frac = i % unit;
    if (frac) {
      *p++ = '.';
      for (std::int64_t d = unit / 10; frac; d /= 10) {
        *p++ = char('0' + frac / d);
        frac %= d;
      }
    }
    n_ = std::size_t(p - buf_.get());
  }

  // `s` with the XML special characters escaped; characters XML 1.0 cannot hold are dropped.
  void text(std::string_view s) {
    for (const char ch : s) {
      const unsigned char c = static_cast<unsigned char>(ch);
      switch (c) {
        case '&':
          *this << "&amp;";
          break;
        case '<':
          *this << "&lt;";
          break;
        case '>':
          *this << "&gt;";
          break;
        case '"':
          *this << "&quot;";
          break;
        case '\r':
          *this << "&#13;";
          break;  // a raw CR would be normalized away
        default:
          if (c >= 0x20 || c == '\n' || c == '\t') *this << ch;
      }
    }
  }

  void close() {
    flush();
    if (std::fflush(f_.get()) != 0 || std::ferror(f_.get())) throw RenderError("write failed");
    if (std::fclose(f_.release()) != 0) throw RenderError("write failed");
  }

 private:
  static constexpr std::size_t kCapacity = 1 << 20;

  void write(const char* data, std::size_t size) {
    if (size && std::fwrite(data, 1, size, f_.get()) != size)
      throw RenderError("write failed (disk full?)");
  }
  void flush() {
    write(buf_.get(), n_);
    n_ = 0;
  }

  std::unique_ptr<std::FILE, decltype(&std::fclose)> f_;
  std::unique_ptr<char[]> buf_{new char[kCapacity]};
  std::size_t n_ = 0;
};

std::string hex_color(const Color& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", to_byte(c.r), to_byte(c.g), to_byte(c.b));
  return buf;
}

void write_svg(const Drawing& drawing, const Page& page, const fs::path& file,
               const SvgOptions& options) {
  SvgStream out(file);
  const Placement pl = place(drawing, page);
  const InkGroups groups = group_by_ink(drawing, page);
  const bool strokes = options.mode == SvgDotMode::strokes;
  const double pen = options.pen_width_mm;

  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<svg xmlns=\"http://www.w3.org/2000/svg\" "
         "xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" version=\"1.1\" "
         "width=\"";
  out.number(page.width_mm);
  out << "mm\" height=\"";
  out.number(page.height_mm);
  out << "mm\" viewBox=\"0 0 ";
  out.number(page.width_mm);
  out << ' ';
  out.number(page.height_mm);
  out << "\">\n";
  if (!drawing.metadata.empty()) {
    out << "<metadata>\n";
    for (const auto& [key, value] : drawing.metadata) {
      out << "<stipple:entry xmlns:stipple=\"urn:stipple:metadata\" key=\"";
      out.text(key);
      out << "\">";
      out.text(value);
      out << "</stipple:entry>\n";
    }
    out << "</metadata>\n";
  }
  // Paper that is not white is drawn as a locked background layer (plotters skip it); the
  // plotter mode has no fills at all, so it has no paper either.
  if (!page.transparent_paper && !strokes && !(page.paper == Color{1, 1, 1})) {
    out << "<g inkscape:groupmode=\"layer\" inkscape:label=\"paper\" id=\"paper\" "
           "sodipodi:insensitive=\"true\" "
           "xmlns:sodipodi=\"http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd\">"
           "<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\""
        << hex_color(page.paper) << "\"/></g>\n";
  }

  auto paint = [&](const Color& c) {
    if (strokes) {
      out << "fill=\"none\" stroke=\"" << hex_color(c) << "\" stroke-width=\"";
      out.number(pen, 4);
      out << "\" stroke-linecap=\"round\"";
    } else {
      out << "fill=\"" << hex_color(c) << "\" stroke=\"none\"";
    }
  };
  auto dots = [&](std::span<const std::size_t> indices) {
    for (const std::size_t i : indices) {
      const Dot& d = drawing.dots[i];
      const double x = pl.offset_x_mm + pl.scale_mm * d.x;
      const double y = pl.offset_y_mm + pl.scale_mm * d.y;
      const double r = pl.scale_mm * d.radius;
      if (strokes) {
        const double length = std::max(0.0, 2 * r - pen);
        out << "<path d=\"M";
        out.number(x - 0.5 * length);
        out << ' ';
        out.number(y);
        out << 'h';
        out.number(length);
        out << "\"/>\n";
      } else if (drawing.shape == DotShape::square) {
        out << "<rect x=\"";
        out.number(x - r, 4);
        out << "\" y=\"";
        out.number(y - r, 4);
        out << "\" width=\"";
        out.number(2 * r, 4);
        out << "\" height=\"";
        out.number(2 * r, 4);
        out << "\"/>\n";
      } else {
        out << "<circle cx=\"";
        out.number(x);
        out << "\" cy=\"";
        out.number(y);
        out << "\" r=\"";
        out.number(r, 4);
        out << "\"/>\n";
      }
    }
  };

  // Overprinted inks: each ink's group, its own dots united, multiplies what is under it.
  const char* const blend = drawing.overprint ? " style=\"mix-blend-mode:multiply\"" : "";
  if (options.layer_per_ink) {
    for (std::size_t k = 0; k < groups.inks.size(); ++k) {
      out << "<g inkscape:groupmode=\"layer\" inkscape:label=\"";
      out.text(groups.inks[k].name);
      out << "\" id=\"ink" << std::to_string(k) << "\" ";
      paint(groups.inks[k].color);
      out << blend << ">\n";
      dots(groups.dots_of(k));
      out << "</g>\n";
    }
  } else if (groups.inks.size() == 1) {
    out << "<g inkscape:groupmode=\"layer\" inkscape:label=\"dots\" id=\"dots\" ";
    paint(groups.inks[0].color);
    out << ">\n";
    dots(groups.dots_of(0));
    out << "</g>\n";
  } else {
    out << "<g inkscape:groupmode=\"layer\" inkscape:label=\"dots\" id=\"dots\">\n";
    for (std::size_t k = 0; k < groups.inks.size(); ++k) {
      out << "<g inkscape:label=\"";
      out.text(groups.inks[k].name);
      out << "\" ";
      paint(groups.inks[k].color);
      out << blend << ">\n";
      dots(groups.dots_of(k));
      out << "</g>\n";
    }
    out << "</g>\n";
  }

  out << "<g inkscape:groupmode=\"layer\" inkscape:label=\"edges\" id=\"edges\" fill=\"none\" "
         "stroke=\""
      << hex_color(page.ink) << "\" stroke-width=\"";
  out.number(pl.scale_mm * drawing.stroke_width, 4);
  out << "\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
  for (const Stroke& s : drawing.strokes) {
    if (s.size() < 2) continue;
    out << "<polyline points=\"";
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (i) out << ' ';
      out.number(pl.offset_x_mm + pl.scale_mm * s[i].x);
      out << ',';
      out.number(pl.offset_y_mm + pl.scale_mm * s[i].y);
    }
    out << "\"/>\n";
  }
  out << "</g>\n</svg>\n";
  out.close();
}

// Round dots as PDF draws them most compactly: a degenerate subpath, a single point closed,
// stroked with round caps, which PDF paints as a filled circle of the line width (ISO 32000-1,
// 8.5.3.2): "x y m h", two numbers a dot where a four-Bezier circle has 26, and the width when
// it changes. Consecutive dots of one width are one path (up to kDotsPerPath), so dots sized
// by the spacing alone set the width once. (pdftoppm at 300 dpi shows camera.png's default
// render 0.013 lighter than the PNG either way, filled circles or these: its anti-aliasing;
// at 1200 dpi both agree with the PNG within 0.001.)
void add_round_dots(pdf::ContentStream& c, const Drawing& drawing,
                    std::span<const std::size_t> dots) {
  double width = -1;
  std::size_t in_path = 0;
  for (const std::size_t i : dots) {
    const Dot& d = drawing.dots[i];
    if (2 * d.radius != width || in_path == kDotsPerPath) {
      if (in_path) c.op("S");
      in_path = 0;
      if (2 * d.radius != width) {
        width = 2 * d.radius;
        c << width;
        c.op("w");
      }
    }
    c << d.x << d.y;
    c.op("m h");
    ++in_path;
  }
  if (in_path) c.op("S");
}

// The page as PDF (pdf.hpp), in the order of the other writers: the paper unless it is
// transparent, each ink's dots, then the edge strokes in Page::ink. Squares are rectangles;
// every subpath is wound the same way, so the nonzero rule fills the dots' union. Coordinates
// are drawing units under one `cm`, with the decimals that resolve 1/1000 mm on the page.
void write_pdf(const Drawing& drawing, const Page& page, const fs::path& file) {
  const double width_pt = page.width_mm * kPointsPerMm, height_pt = page.height_mm * kPointsPerMm;
  const Placement pl = place(drawing, page);
  const int decimals =
      std::clamp(int(std::ceil(std::log10(std::max(1e-9, pl.scale_mm) / 1e-3) - 1e-9)), 2, 6);
  pdf::ContentStream c(6);
  c << 1 << 0 << 0 << -1 << 0 << height_pt;
  c.op("cm");  // y down, as in the drawing
  if (!page.transparent_paper) {
    c.color(page.paper.r, page.paper.g, page.paper.b, false);
    c << 0 << 0 << width_pt << height_pt;
    c.op("re f");
  }
  const double k = kPointsPerMm * pl.scale_mm;
  c.op("q");
  c << k << 0 << 0 << k << kPointsPerMm * pl.offset_x_mm << kPointsPerMm * pl.offset_y_mm;
  c.op("cm");
  c.set_decimals(decimals);
  const InkGroups groups = group_by_ink(drawing, page);
  const bool round = drawing.shape == DotShape::circle;
  if (round) c.op("1 J");
  // Overprinted inks: each ink's dots are a form (pdf::Form), composited with /Multiply.
  std::vector<pdf::Form> forms;
  double reach = 0;
  for (const Dot& d : drawing.dots) reach = std::max(reach, d.radius);
  for (std::size_t g = 0; g < groups.inks.size(); ++g) {
    const auto dots = groups.dots_of(g);
    if (dots.empty()) continue;
    pdf::ContentStream* out = &c;
    if (drawing.overprint) {
      forms.emplace_back();
      pdf::Form& form = forms.back();
      form.content.set_decimals(decimals);
      const double bbox[4] = {-reach - 1, -reach - 1, drawing.width + reach + 1,
                              drawing.height + reach + 1};
      std::copy(bbox, bbox + 4, form.bbox);
      c.op("q /Multiply gs /Form" + std::to_string(forms.size() - 1) + " Do Q");
      out = &form.content;
      if (round) out->op("1 J");
    }
    const Color& ink = groups.inks[g].color;
    out->color(ink.r, ink.g, ink.b, false);
    if (round) {
      out->color(ink.r, ink.g, ink.b, true);
      add_round_dots(*out, drawing, dots);
      continue;
    }
    for (std::size_t n = 0; n < dots.size(); ++n) {
      const Dot& d = drawing.dots[dots[n]];
      *out << d.x - d.radius << d.y - d.radius << 2 * d.radius << 2 * d.radius;
      out->op("re");
      if ((n + 1) % kDotsPerPath == 0 || n + 1 == dots.size()) out->op("f");
    }
  }
  if (std::any_of(drawing.strokes.begin(), drawing.strokes.end(),
                  [](const Stroke& s) { return s.size() >= 2; })) {
    c.color(page.ink.r, page.ink.g, page.ink.b, true);
    c << drawing.stroke_width;
    c.op("w 1 J 1 j");
    for (const Stroke& s : drawing.strokes) {
      if (s.size() < 2) continue;
      c << s[0].x << s[0].y;
      c.op("m");
      for (std::size_t i = 1; i < s.size(); ++i) {
        c << s[i].x << s[i].y;
        c.op("l");
      }
    }
    c.op("S");
  }
  c.op("Q");
  pdf::Info info;
  info.creator = "stipple";
  info.creation_date = "D:20000101000000Z";  // fixed: the same render gives the same bytes
  // The whole metadata in the Subject, as TOML (the information dictionary has no room for
  // custom keys that readers show).
  if (!drawing.metadata.empty()) info.subject = metadata_toml(drawing);
  pdf::write(file, width_pt, height_pt, c, info, forms);
}

}  // namespace

OutputFormat output_format(const fs::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".svg") return OutputFormat::svg;
  if (ext == ".pdf") return OutputFormat::pdf;
  if (ext == ".gcode") return OutputFormat::gcode;
  for (const char* raster : {".png", ".tif", ".tiff", ".jpg", ".jpeg", ".bmp", ".webp", ".tga"}) {
    if (ext == raster) return OutputFormat::raster;
  }
  throw RenderError(path.string() + ": unknown output format '" + ext +
                    "' (use .png, .tif, .jpg, .bmp, .webp, .tga, .svg, .pdf or .gcode)");
}

std::uint64_t max_raster_pixels_for(const fs::path& file) {
  return lower_extension(file) == ".png" ? std::uint64_t(max_raster_side) * max_raster_side
                                         : max_raster_pixels;
}

RasterSize raster_size(const Page& page) {
  const auto pixels = [&](double mm) {
    return int(std::clamp(std::lround(mm / kMmPerInch * page.dpi), 1l, 1l << 30));
  };
  return {pixels(page.width_mm), pixels(page.height_mm)};
}

void write_drawing(const Drawing& drawing, const Page& page, const fs::path& file,
                   OutputFormat format, const SvgOptions& svg, const GcodeOptions& gcode) {
  validate(drawing, page);
  switch (format) {
    case OutputFormat::raster:
      detail::write_raster(drawing, page, file, 0);
      break;
    case OutputFormat::svg:
      if (!(std::isfinite(svg.pen_width_mm) && svg.pen_width_mm > 0 && svg.pen_width_mm <= 100))
        throw RenderError("the pen width must be in (0, 100] mm");
      write_svg(drawing, page, file, svg);
      break;
    case OutputFormat::pdf:
      write_pdf(drawing, page, file);
      break;
    case OutputFormat::gcode:
      write_gcode(drawing, page, file, gcode);
      break;
  }
}

}  // namespace stipple::renderer
