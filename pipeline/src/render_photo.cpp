#include "stipple/pipeline/render_photo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <numbers>
#include <string_view>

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
  if (s.edges) {
    sizing::EdgeOptions edge_options = s.edge_options;
    // The fraction of the diagonal is the same in the working image as in the photo.
    if (s.edge_min_length_scale)
      edge_options.min_length =
          std::min(1.0, *s.edge_min_length_scale * rmin / std::hypot(gray.width, gray.height));
    // Half the stroke's width: the stroke then lies on the dark side of the edge.
    if (s.edges_dark_side) edge_options.dark_side_offset = 0.5 * s.stroke_scale * rmin;
    edges = std::async(std::launch::async,
                       [&gray, edge_options] { return sizing::detect_edges(gray, edge_options); });
  }
  const GridSizing field = photo_sizing_field(gray, s, rmin);
  result.times.field = clock.lap();

  const double estimate = estimate_sample_count(field);
  if (estimate > s.max_points) throw TooManyDots(estimate, s.max_points);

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
    for (auto& stroke : edges.get()) drawing.strokes.push_back(std::move(stroke));
  }
  drawing.shape = s.shape;
  drawing.inks = {renderer::Ink{"dots", s.ink}};
  drawing.metadata = s.metadata;
  drawing.dots.reserve(result.samples.size());
  if (s.ink_per_cell) {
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
