#include "stipple/pipeline/render_photo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <numbers>
#include <string_view>

#include "stipple/pipeline/derived.hpp"
#include "stipple/pipeline/errors.hpp"
#include "stipple/pipeline/page.hpp"
#include "stipple/pipeline/photo_sizing.hpp"
#include "stipple/renderer/pen_order.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sampling/sift.hpp"
#include "stipple/sizing/edges.hpp"
#include "stipple/sizing/ink_dots.hpp"

namespace stipple::pipeline {

namespace {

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

// Remembers the current stage, so that the core's plain fraction callbacks report under it.
class StageReporter {
 public:
  explicit StageReporter(const StageProgress& progress) : progress_(progress) {}
  void stage(std::string_view name) {
    stage_ = name;
    update(0.0);
  }
  void update(double fraction) {
    if (progress_) progress_(stage_, fraction);
  }
  ProgressCallback callback() {
    if (!progress_) return {};
    return [this](double fraction) { update(fraction); };
  }

 private:
  const StageProgress& progress_;
  std::string_view stage_;
};

// The stages after loading. `clock` started before the photo was read: the load time
// includes the page.
RenderResult render_gray(const sizing::GrayImage& gray, const RenderSettings& s,
                         StageReporter& progress, Stopwatch& clock) {
  const styles::Style& style = s.style;
  const double stroke_width_per_rmin = stroke_scale(style);
  RenderResult result;
  result.image_width = gray.width;
  result.image_height = gray.height;
  result.page = make_page(s, gray.width, gray.height);
  result.times.load = clock.lap();

  progress.stage("sizing");
  const double mm_per_pixel = mm_per_image_pixel(result.page, gray.width, gray.height);
  const double rmin = rmin_pixels(s, gray.width, gray.height, result.page);
  result.rmin = rmin;
  // The edges need only the photo: they are traced on a thread of their own while the
  // field is made and sampled and sifted.
  std::future<std::vector<sizing::Polyline>> edges;
  if (style.edges.enabled) {
    sizing::EdgeOptions detector = edge_options(style);
    // The fraction of the diagonal is the same in the working image as in the photo.
    detector.min_length =
        std::min(1.0, edge_min_length_scale(style) * rmin / std::hypot(gray.width, gray.height));
    // Half the stroke's width: the stroke then lies on the dark side of the edge.
    if (style.edges.dark_side) detector.dark_side_offset = 0.5 * stroke_width_per_rmin * rmin;
    edges = std::async(std::launch::async,
                       [&gray, detector] { return sizing::detect_edges(gray, detector); });
  }
  const GridSizing field = photo_sizing_field(gray, s, rmin);
  result.times.field = clock.lap();

  const double estimate = estimate_sample_count(field);
  if (estimate > s.max_points) throw TooManyDots(estimate, s.max_points);

  progress.stage("sampling");
  MpsOptions mps;
  mps.seed = style.sampling.seed;
  mps.progress = progress.callback();
  result.samples = maximal_poisson_disk_sample(field, mps);
  result.sampled = result.samples.size();
  result.times.sample = clock.lap();

  if (style.sampling.sift) {
    progress.stage("sifting");
    SiftOptions options;
    options.seed = style.sampling.seed;
    options.progress = progress.callback();
    result.samples = sift(result.samples, field, options);
    result.times.sift = clock.lap();
  }

  renderer::Drawing& drawing = result.drawing;
  drawing.width = gray.width;
  drawing.height = gray.height;
  drawing.stroke_width = stroke_width_per_rmin * rmin;
  if (edges.valid()) {
    progress.stage("edges");
    for (auto& stroke : edges.get()) drawing.strokes.push_back(std::move(stroke));
  }
  drawing.shape = dot_shape(style);
  drawing.inks = {renderer::Ink{"dots", to_color(style.dots.color)}};
  drawing.metadata = s.metadata;
  drawing.dots.reserve(result.samples.size());
  if (ink_per_cell(style)) {
    progress.stage("inking");
    // The darkness the dots print: the photo's, less what the strokes already print.
    const sizing::GrayImage encoded = encoded_gray(gray);
    sizing::DarknessMap darkness{gray.width, gray.height,
                                 std::vector<float>(encoded.values.size())};
    for (std::size_t i = 0; i < darkness.values.size(); ++i)
      darkness.values[i] = std::clamp(1.0f - encoded.values[i], 0.0f, 1.0f);
    sizing::give_way_to_strokes(darkness, drawing.strokes, drawing.stroke_width);
    for (const sizing::InkDot& d : sizing::ink_dots(result.samples, darkness)) {
      // ink_dots gives a disk's radius; a square of the same area has half-side r sqrt(pi) / 2.
      const double radius = drawing.shape == renderer::DotShape::square
                                ? d.radius * std::sqrt(std::numbers::pi) / 2
                                : d.radius;
      drawing.dots.push_back({d.x, d.y, radius});
    }
  } else {
    const double scale = dot_scale(style), size_by_tone = style.dots.size_by_tone;
    const bool relative = dot_radius_relative(style);
    for (const Sample& p : result.samples) {
      double radius = scale * (relative ? p.r : rmin);
      if (size_by_tone > 0) {
        // The gray a viewer sees (sRGB-encoded), at the dot's pixel.
        const int x = std::clamp(int(p.x), 0, gray.width - 1);
        const int y = std::clamp(int(p.y), 0, gray.height - 1);
        radius *= 1 - size_by_tone * sizing::linear_to_srgb(gray.at(x, y));
      }
      // A dot shrunk to nothing by size_by_tone is not drawn (the points file keeps it).
      if (radius > 1e-3 * rmin) drawing.dots.push_back({p.x, p.y, radius});
    }
  }
  if (style.svg.optimize_travel) renderer::order_for_plotting(drawing);
  result.svg.mode = svg_mode(style);
  result.svg.pen_width_mm = pen_scale(style) * rmin * mm_per_pixel;
  result.svg.layer_per_ink = style.svg.layer_per_color;
  result.times.edges = clock.lap();
  progress.update(1.0);
  return result;
}

}  // namespace

RenderResult render_photo(const std::filesystem::path& photo, const RenderSettings& s,
                          const StageProgress& progress) {
  validate(s);
  Stopwatch clock;
  StageReporter reporter(progress);
  reporter.stage("loading");
  const sizing::GrayImage gray = load_photo(photo, s);
  return render_gray(gray, s, reporter, clock);
}

RenderResult render_photo(const sizing::GrayImage& gray, const RenderSettings& s,
                          const StageProgress& progress) {
  validate(s);
  Stopwatch clock;
  StageReporter reporter(progress);
  reporter.stage("loading");
  return render_gray(gray, s, reporter, clock);
}

}  // namespace stipple::pipeline
