#include "render_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <numbers>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "command.hpp"
#include "stipple/renderer/pen_order.hpp"
#include "stipple/renderer/writers.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sampling/sift.hpp"
#include "stipple/sizing/edges.hpp"
#include "stipple/sizing/gray_image.hpp"
#include "stipple/sizing/ink_dots.hpp"
#include "stipple/sizing/stippling_sizing.hpp"

namespace stipple::app {

namespace {

// N r^2 / area of a maximal sample, sifted and not (ALGORITHM.md, reference figures).
constexpr double kSiftedDensity = 0.51;
constexpr double kMpsDensity = 0.70;

class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

PageSize parse_page_size(const std::string& text) {
  PageSize size;
  const auto x = text.find('x');
  std::string rest;
  try {
    std::size_t used = 0;
    if (x == std::string::npos) throw std::invalid_argument("no x");
    size.width = std::stod(text.substr(0, x), &used);
    if (used != x) throw std::invalid_argument("junk");
    const std::string tail = text.substr(x + 1);
    size.height = std::stod(tail, &used);
    rest = tail.substr(used);
  } catch (const std::exception&) {
    throw CommandError(exit_usage,
                       "--size: expected WxH followed by mm, in or px (e.g. "
                       "210x297mm), got '" +
                           text + "'");
  }
  if (rest == "mm") {
    size.unit = SizeUnit::mm;
  } else if (rest == "in") {
    size.unit = SizeUnit::in;
  } else if (rest == "px") {
    size.unit = SizeUnit::px;
  } else {
    throw CommandError(exit_usage, "--size: unit must be mm, in or px, got '" + text + "'");
  }
  if (!std::isfinite(size.width) || !std::isfinite(size.height) || size.width <= 0 ||
      size.height <= 0) {
    throw CommandError(exit_usage, "--size: both sides must be > 0, got '" + text + "'");
  }
  return size;
}

renderer::Page make_page(const RenderSettings& s, int image_width, int image_height) {
  if (!std::isfinite(s.dpi) || s.dpi < 1 || s.dpi > 10'000) {
    char message[120];
    std::snprintf(message, sizeof message, "--dpi must be between 1 and 10000, got %g", s.dpi);
    throw CommandError(exit_usage, message);
  }
  renderer::Page page;
  page.dpi = s.dpi;
  page.ink = s.edge_ink;
  page.paper = s.paper;
  page.transparent_paper = s.transparent_paper;
  const double per_unit = s.page_size.unit == SizeUnit::mm   ? 1.0
                          : s.page_size.unit == SizeUnit::in ? 25.4
                                                             : 25.4 / s.dpi;
  const double margin = s.page_size.margin * per_unit;
  if (!(std::isfinite(margin) && margin >= 0))
    throw CommandError(exit_usage, "page margin must be >= 0");
  page.margin_mm = margin;
  const double w = s.page_size.width * per_unit, h = s.page_size.height * per_unit;
  const double aspect = double(image_height) / image_width;
  if (w == 0 && h == 0) {
    // The picture's longer side is 200 mm: it fits A4 and a plotter's usual bed.
    const double long_side = 200.0;
    const double m = std::max(image_width, image_height);
    page.width_mm = long_side * image_width / m + 2 * margin;
    page.height_mm = long_side * image_height / m + 2 * margin;
  } else if (h == 0) {
    page.width_mm = w;
    page.height_mm = (w - 2 * margin) * aspect + 2 * margin;
  } else if (w == 0) {
    page.height_mm = h;
    page.width_mm = (h - 2 * margin) / aspect + 2 * margin;
  } else {
    page.width_mm = w;
    page.height_mm = h;
  }
  if (!(page.width_mm <= 10'000 && page.height_mm <= 10'000 && page.width_mm >= 1 &&
        page.height_mm >= 1)) {
    throw CommandError(exit_usage, "--size: each side must be between 1 mm and 10 m");
  }
  if (!(2 * margin < page.width_mm && 2 * margin < page.height_mm))
    throw CommandError(exit_usage, "page margin leaves no room for the picture");
  return page;
}

double mm_per_image_pixel(const renderer::Page& page, int image_width, int image_height) {
  return std::min((page.width_mm - 2 * page.margin_mm) / image_width,
                  (page.height_mm - 2 * page.margin_mm) / image_height);
}

RenderResult render_photo(const std::filesystem::path& input, const RenderSettings& s,
                          ProgressBar& progress) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!(std::isfinite(s.rmin) && s.rmin >= 0))
    throw CommandError(exit_usage, "--rmin must be >= 0");
  if (!positive(s.spacing)) throw CommandError(exit_usage, "density.spacing must be > 0");
  if (!(s.size_by_tone >= 0 && s.size_by_tone <= 1))
    throw CommandError(exit_usage, "dots.size_by_tone must be in [0, 1]");
  if (!positive(s.pen_scale)) throw CommandError(exit_usage, "svg.pen_width must be > 0");
  if (!(std::isfinite(s.contrast) && s.contrast >= 0))
    throw CommandError(exit_usage, "--contrast must be >= 0");
  if (s.resolution < 2 || s.resolution > 100'000)
    throw CommandError(exit_usage, "--resolution must be between 2 and 100000");
  if (!positive(s.dot_scale) || s.dot_scale > 10)
    throw CommandError(exit_usage, "--dot-scale must be in (0, 10]");
  if (!positive(s.stroke_scale) || s.stroke_scale > 10)
    throw CommandError(exit_usage, "--stroke-scale must be in (0, 10]");

  RenderResult result;
  Stopwatch clock;
  progress.stage("loading");
  sizing::GrayImage gray;
  try {
    sizing::ToneOptions tone = s.tone;
    tone.encoded_luma = s.ink_per_cell;
    gray = sizing::load_gray_image(input, tone);
  } catch (const sizing::ImageError& e) {
    throw CommandError(exit_input, e.what());
  } catch (const InvalidArgument& e) {
    throw CommandError(exit_usage, e.what());
  }
  result.image_width = gray.width;
  result.image_height = gray.height;
  result.page = make_page(s, gray.width, gray.height);
  result.times.load = clock.lap();

  progress.stage("sizing");
  const int long_side = std::max(gray.width, gray.height);
  const double mm_per_pixel = mm_per_image_pixel(result.page, gray.width, gray.height);
  const double rmin = s.rmin > 0 ? s.rmin
                      : s.spacing_unit == SpacingUnit::mm
                          ? s.spacing / mm_per_pixel
                          : s.spacing * std::max(1.0, double(long_side) / s.resolution);
  result.rmin = rmin;
  // The edges need only the photo: they are traced on a thread of their own while the
  // field is made and sampled and sifted.
  std::future<std::vector<sizing::Polyline>> edges;
  if (s.edges) {
    sizing::EdgeOptions edge_options = s.edge_options;
    // The fraction of the diagonal is the same in the working image as in the photo.
    if (s.edge_min_length_scale)
      edge_options.min_length =
          std::min(1.0, *s.edge_min_length_scale * rmin / std::hypot(gray.width, gray.height));
    if (s.edges_dark_side) edge_options.dark_side_offset = 0.5 * s.stroke_scale * rmin;
    edges = std::async(std::launch::async,
                       [&gray, edge_options] { return sizing::detect_edges(gray, edge_options); });
  }
  const double density = s.sift ? kSiftedDensity : kMpsDensity;
  // The gray a viewer sees: the sRGB encoding of the linear gray, a pow per pixel, side by
  // side (each value on its own, so the same for any thread count).
  sizing::GrayImage encoded = gray;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, encoded.values.size(), 1 << 14),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i)
                        encoded.values[i] = float(sizing::linear_to_srgb(encoded.values[i]));
                    });
  // Ink per cell: the field only spaces the samples (by the encoded gray, so that the density
  // follows what the eye sees) and the dots take the tone from the photo itself.
  // Otherwise the coverage target is 1 - the sRGB-encoded gray (the photo's pixel values, as
  // halftoning conventionally maps them; dot gain in print darkens like the encoding does).
  // Matching needs dots of one size for one spacing; relative dots grow with the spacing, so
  // their coverage is the same in every tone and only size_by_tone can carry it.
  sizing::GrayImage toned;
  if (s.ink_per_cell) {
    toned = encoded;
  } else if (s.match_tone && s.contrast > 0 && !s.dot_radius_relative) {
    toned = sizing::coverage_matched(encoded, s.contrast, density, s.dot_scale);
  }
  const sizing::GrayImage& field_gray = toned.empty() ? gray : toned;
  GridSizing field = [&] {
    try {
      return sizing::stippling_sizing_field(field_gray, rmin, s.contrast, s.max_slope);
    } catch (const InvalidArgument& e) {
      throw CommandError(exit_usage, e.what());
    }
  }();
  result.times.field = clock.lap();

  const double estimate = estimate_sample_count(field);
  if (estimate > s.max_points) {
    char message[200];
    std::snprintf(message, sizeof message,
                  "this render makes about %.3g dots, more than --max-points %.3g (raise "
                  "--rmin or lower --resolution)",
                  estimate, s.max_points);
    throw CommandError(exit_usage, message);
  }

  progress.stage("sampling");
  MpsOptions mps;
  mps.seed = s.seed;
  mps.progress = progress.callback();
  result.samples = maximal_poisson_disk_sample(field, mps);
  result.sampled = result.samples.size();
  result.times.sample = clock.lap();

  if (s.sift) {
    progress.stage("sifting");
    SiftOptions options;
    options.seed = s.seed;
    options.progress = progress.callback();
    result.samples = sift(result.samples, field, options);
    result.times.sift = clock.lap();
  }

  renderer::Drawing& drawing = result.drawing;
  drawing.width = gray.width;
  drawing.height = gray.height;
  drawing.stroke_width = s.stroke_scale * rmin;
  if (edges.valid()) {
    progress.stage("edges");
    try {
      for (auto& stroke : edges.get()) drawing.strokes.push_back(std::move(stroke));
    } catch (const InvalidArgument& e) {
      throw CommandError(exit_usage, e.what());
    }
  }
  drawing.shape = s.shape;
  drawing.inks = {renderer::Ink{"dots", s.ink}};
  drawing.metadata = s.metadata;
  drawing.dots.reserve(result.samples.size());
  if (s.ink_per_cell) {
    progress.stage("inking");
    sizing::DarknessMap darkness{gray.width, gray.height,
                                 std::vector<float>(encoded.values.size())};
    for (std::size_t i = 0; i < darkness.values.size(); ++i)
      darkness.values[i] = std::clamp(1.0f - encoded.values[i], 0.0f, 1.0f);
    sizing::give_way_to_strokes(darkness, drawing.strokes, drawing.stroke_width);
    for (const sizing::InkDot& d : sizing::ink_dots(result.samples, darkness)) {
      // ink_dots gives a disk's radius; a square of the same area has half-side r sqrt(pi) / 2.
      const double radius = s.shape == renderer::DotShape::square
                                ? d.radius * std::sqrt(std::numbers::pi) / 2
                                : d.radius;
      drawing.dots.push_back({d.x, d.y, radius});
    }
  } else {
    for (const Sample& p : result.samples) {
      double radius = s.dot_scale * (s.dot_radius_relative ? p.r : rmin);
      if (s.size_by_tone > 0) {
        // The gray a viewer sees (sRGB-encoded), at the dot's pixel.
        const int x = std::clamp(int(p.x), 0, gray.width - 1);
        const int y = std::clamp(int(p.y), 0, gray.height - 1);
        radius *= 1 - s.size_by_tone * sizing::linear_to_srgb(gray.at(x, y));
      }
      // A dot shrunk to nothing by size_by_tone is not drawn (the points file keeps it).
      if (radius > 1e-3 * rmin) drawing.dots.push_back({p.x, p.y, radius});
    }
  }
  if (s.optimize_travel) renderer::order_for_plotting(drawing);
  result.svg.mode = s.svg_mode;
  result.svg.pen_width_mm = s.pen_scale * rmin * mm_per_pixel;
  result.svg.layer_per_ink = s.layer_per_ink;
  result.times.edges = clock.lap();
  progress.update(1.0);
  return result;
}

}  // namespace stipple::app
