#include "stipple/renderer/writers.hpp"

#include <OpenImageIO/imageio.h>
#include <cairo-pdf.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

namespace stipple::renderer {

namespace fs = std::filesystem;
namespace OIIO = OIIO_NAMESPACE;

namespace {

constexpr double kMmPerInch = 25.4;
constexpr double kPointsPerMm = 72.0 / kMmPerInch;
constexpr std::size_t kDotsPerPath = 2000;

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// Draws the page in Cairo user units of `units_per_mm` (points for PDF, pixels for raster).
void draw_cairo(cairo_t* cr, const Drawing& drawing, const Page& page, double units_per_mm) {
  const Placement pl = place(drawing, page);
  cairo_set_source_rgb(cr, page.paper.r, page.paper.g, page.paper.b);
  cairo_paint(cr);
  cairo_save(cr);
  cairo_scale(cr, units_per_mm, units_per_mm);
  cairo_translate(cr, pl.offset_x_mm, pl.offset_y_mm);
  cairo_scale(cr, pl.scale_mm, pl.scale_mm);
  cairo_set_source_rgb(cr, page.ink.r, page.ink.g, page.ink.b);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);  // overlapping dots are one union of ink
  for (std::size_t start = 0; start < drawing.dots.size(); start += kDotsPerPath) {
    const std::size_t end = std::min(drawing.dots.size(), start + kDotsPerPath);
    for (std::size_t i = start; i < end; ++i) {
      const Dot& d = drawing.dots[i];
      cairo_new_sub_path(cr);
      cairo_arc(cr, d.x, d.y, d.radius, 0, 2 * std::numbers::pi);
      cairo_close_path(cr);
    }
    cairo_fill(cr);
  }
  if (!drawing.strokes.empty()) {
    cairo_set_line_width(cr, drawing.stroke_width);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    for (const Stroke& s : drawing.strokes) {
      if (s.size() < 2) continue;
      cairo_move_to(cr, s[0].x, s[0].y);
      for (std::size_t i = 1; i < s.size(); ++i) cairo_line_to(cr, s[i].x, s[i].y);
    }
    cairo_stroke(cr);
  }
  cairo_restore(cr);
}

void check_cairo(cairo_status_t status, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw RenderError(std::string(what) + ": " + cairo_status_to_string(status));
}

void write_raster(const Drawing& drawing, const Page& page, const fs::path& file) {
  const RasterSize size = raster_size(page);
  if (std::uint64_t(size.width) * std::uint64_t(size.height) > max_raster_pixels ||
      size.width > 32767 || size.height > 32767) {
    throw RenderError("raster of " + std::to_string(size.width) + " x " +
                      std::to_string(size.height) + " pixels is too large (lower --dpi)");
  }
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, size.width, size.height),
      cairo_surface_destroy);
  check_cairo(cairo_surface_status(surface.get()), "cannot create the raster");
  {
    std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()),
                                                          cairo_destroy);
    // Pixels per mm in x and y differ slightly after rounding the raster size; use x's.
    draw_cairo(cr.get(), drawing, page, size.width / page.width_mm);
    check_cairo(cairo_status(cr.get()), "cannot draw");
  }
  cairo_surface_flush(surface.get());

  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  const bool gray = page.ink.r == page.ink.g && page.ink.g == page.ink.b &&
                    page.paper.r == page.paper.g && page.paper.g == page.paper.b;
  const int channels = gray ? 1 : 3;
  std::vector<unsigned char> pixels(std::size_t(size.width) * size.height * channels);
  for (int y = 0; y < size.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + std::size_t(y) * stride);
    unsigned char* out = pixels.data() + std::size_t(y) * size.width * channels;
    for (int x = 0; x < size.width; ++x) {
      const std::uint32_t p = row[x];  // native-endian xRGB
      if (gray) {
        out[x] = (p >> 8) & 0xFF;
      } else {
        out[3 * x] = (p >> 16) & 0xFF;
        out[3 * x + 1] = (p >> 8) & 0xFF;
        out[3 * x + 2] = p & 0xFF;
      }
    }
  }
  auto out = OIIO::ImageOutput::create(file.string());
  if (!out) throw RenderError("no writer for " + lower_extension(file));
  OIIO::ImageSpec spec(size.width, size.height, channels, OIIO::TypeDesc::UINT8);
  spec.attribute("XResolution", float(page.dpi));
  spec.attribute("YResolution", float(page.dpi));
  spec.attribute("ResolutionUnit", "in");
  spec.attribute("oiio:ColorSpace", "sRGB");
  spec.attribute("Software", "stipple");
  spec.attribute("png:compressionLevel", 6);
  spec.attribute("Compression", "zip");
  if (!out->open(file.string(), spec)) throw RenderError(out->geterror());
  if (!out->write_image(OIIO::TypeDesc::UINT8, pixels.data()) || !out->close())
    throw RenderError(out->geterror());
}

// A fixed-point number with up to `decimals` digits, trailing zeros dropped.
void put_number(std::string& out, double v, int decimals = 3) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  char* end = res.ptr;
  if (std::find(buf, end, '.') != end) {
    while (end[-1] == '0') --end;
    if (end[-1] == '.') --end;
  }
  if (end - buf == 2 && buf[0] == '-' && buf[1] == '0') {  // "-0"
    out += '0';
    return;
  }
  out.append(buf, end);
}

std::string hex_color(const Color& c) {
  char buf[8];
  auto byte = [](double v) { return int(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
  return buf;
}

void write_svg(const Drawing& drawing, const Page& page, const fs::path& file) {
  std::unique_ptr<std::FILE, decltype(&std::fclose)> f(std::fopen(file.c_str(), "wb"),
                                                       std::fclose);
  if (!f) throw RenderError("cannot open for writing");
  std::string buf;
  buf.reserve(1 << 20);
  auto flush = [&] {
    if (!buf.empty() && std::fwrite(buf.data(), 1, buf.size(), f.get()) != buf.size())
      throw RenderError("write failed (disk full?)");
    buf.clear();
  };
  const Placement pl = place(drawing, page);
  auto px = [&](double x) { return pl.offset_x_mm + pl.scale_mm * x; };
  auto py = [&](double y) { return pl.offset_y_mm + pl.scale_mm * y; };

  buf += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  buf += "<svg xmlns=\"http://www.w3.org/2000/svg\" "
         "xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" version=\"1.1\" width=\"";
  put_number(buf, page.width_mm);
  buf += "mm\" height=\"";
  put_number(buf, page.height_mm);
  buf += "mm\" viewBox=\"0 0 ";
  put_number(buf, page.width_mm);
  buf += ' ';
  put_number(buf, page.height_mm);
  buf += "\">\n";
  // Paper that is not white is drawn as a locked background layer (plotters skip it).
  if (!(page.paper == Color{1, 1, 1})) {
    buf += "<g inkscape:groupmode=\"layer\" inkscape:label=\"paper\" id=\"paper\" "
           "sodipodi:insensitive=\"true\" "
           "xmlns:sodipodi=\"http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd\">"
           "<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\"" +
           hex_color(page.paper) + "\"/></g>\n";
  }
  buf += "<g inkscape:groupmode=\"layer\" inkscape:label=\"dots\" id=\"dots\" fill=\"" +
         hex_color(page.ink) + "\" stroke=\"none\">\n";
  for (const Dot& d : drawing.dots) {
    buf += "<circle cx=\"";
    put_number(buf, px(d.x));
    buf += "\" cy=\"";
    put_number(buf, py(d.y));
    buf += "\" r=\"";
    put_number(buf, pl.scale_mm * d.radius, 4);
    buf += "\"/>\n";
    if (buf.size() > (1 << 20) - 256) flush();
  }
  buf += "</g>\n";
  buf += "<g inkscape:groupmode=\"layer\" inkscape:label=\"edges\" id=\"edges\" fill=\"none\" "
         "stroke=\"" +
         hex_color(page.ink) + "\" stroke-width=\"";
  put_number(buf, pl.scale_mm * drawing.stroke_width, 4);
  buf += "\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
  for (const Stroke& s : drawing.strokes) {
    if (s.size() < 2) continue;
    buf += "<polyline points=\"";
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (i) buf += ' ';
      put_number(buf, px(s[i].x));
      buf += ',';
      put_number(buf, py(s[i].y));
    }
    buf += "\"/>\n";
    if (buf.size() > (1 << 20) - 256) flush();
  }
  buf += "</g>\n</svg>\n";
  flush();
  if (std::fflush(f.get()) != 0 || std::ferror(f.get())) throw RenderError("write failed");
  if (std::fclose(f.release()) != 0) throw RenderError("write failed");
}

void write_pdf(const Drawing& drawing, const Page& page, const fs::path& file) {
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_pdf_surface_create(file.c_str(), page.width_mm * kPointsPerMm,
                               page.height_mm * kPointsPerMm),
      cairo_surface_destroy);
  check_cairo(cairo_surface_status(surface.get()), "cannot create the PDF");
  // A fixed date keeps the same render byte-identical (Cairo would stamp the clock).
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATE_DATE,
                                 "2000-01-01T00:00:00Z");
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, "stipple");
  {
    std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()),
                                                          cairo_destroy);
    draw_cairo(cr.get(), drawing, page, kPointsPerMm);
    check_cairo(cairo_status(cr.get()), "cannot draw");
  }
  cairo_surface_finish(surface.get());
  check_cairo(cairo_surface_status(surface.get()), "cannot write the PDF");
}

}  // namespace

OutputFormat output_format(const fs::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".svg") return OutputFormat::svg;
  if (ext == ".pdf") return OutputFormat::pdf;
  for (const char* raster : {".png", ".tif", ".tiff", ".jpg", ".jpeg", ".bmp", ".webp", ".tga"}) {
    if (ext == raster) return OutputFormat::raster;
  }
  throw RenderError(path.string() + ": unknown output format '" + ext +
                    "' (use .png, .tif, .jpg, .bmp, .webp, .tga, .svg or .pdf)");
}

RasterSize raster_size(const Page& page) {
  const auto pixels = [&](double mm) {
    return int(std::clamp(std::lround(mm / kMmPerInch * page.dpi), 1l, 1l << 30));
  };
  return {pixels(page.width_mm), pixels(page.height_mm)};
}

void write_drawing(const Drawing& drawing, const Page& page, const fs::path& file,
                   OutputFormat format) {
  validate(drawing, page);
  switch (format) {
    case OutputFormat::raster: write_raster(drawing, page, file); break;
    case OutputFormat::svg: write_svg(drawing, page, file); break;
    case OutputFormat::pdf: write_pdf(drawing, page, file); break;
  }
}

}  // namespace stipple::renderer
