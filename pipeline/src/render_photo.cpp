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

// A maximal sample of `field`, sifted when the style says so: the "sampling" and "sifting"
// stages, their times added to result.times and the MPS's count to result.sampled.
std::vector<Sample> sample_and_sift(const GridSizing& field, std::uint64_t seed, bool sift_on,
                                    StageReporter& progress, RenderResult& result,
                                    Stopwatch& clock) {
  progress.stage("sampling");
  MpsOptions mps;
  mps.seed = seed;
  mps.progress = progress.callback();
  std::vector<Sample> samples = maximal_poisson_disk_sample(field, mps);
  result.sampled += samples.size();
  result.times.sample += clock.lap();
  if (sift_on) {
    progress.stage("sifting");
    SiftOptions options;
    options.seed = seed;
    options.progress = progress.callback();
    samples = sift(samples, field, options);
    result.times.sift += clock.lap();
  }
  return samples;
}

// Dots that ink `samples` with `darkness` (ink_dots), as the drawing's dots of ink `ink`.
void add_ink_dots(renderer::Drawing& drawing, std::span<const Sample> samples,
                  const sizing::DarknessMap& darkness, std::size_t ink) {
  for (const sizing::InkDot& d : sizing::ink_dots(samples, darkness)) {
    // ink_dots gives a disk's radius; a square of the same area has half-side r sqrt(pi) / 2.
    const double radius = drawing.shape == renderer::DotShape::square
                              ? d.radius * std::sqrt(std::numbers::pi) / 2
                              : d.radius;
    drawing.dots.push_back({d.x, d.y, radius, std::uint16_t(ink)});
  }
}

// The stages after loading. `clock` started before the photo was read: the load time
// includes the page.
// The seed of ink k's sample and sifting: the style's seed through SplitMix64 with k, so that
// inks are independent and each is reproducible.
std::uint64_t ink_seed(std::uint64_t seed, std::size_t k) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (k + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Ink k's coverage as the encoded gray its sizing field reads: 1 - c.
sizing::GrayImage coverage_gray(const std::vector<float>& coverage, int width, int height) {
  sizing::GrayImage g;
  g.width = width;
  g.height = height;
  g.values.resize(coverage.size());
  for (std::size_t i = 0; i < coverage.size(); ++i)
    g.values[i] = std::clamp(1.0f - coverage[i], 0.0f, 1.0f);
  return g;
}

RenderResult render_gray(const sizing::GrayImage& gray, const sizing::RgbImage* rgb,
                         const RenderSettings& s, StageReporter& progress, Stopwatch& clock) {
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
  // field is made and sampled and sifted, and so is their coverage of the photo's pixels,
  // which the dots give way to when they ink cells (colour styles and ink per cell).
  struct Edges {
    std::vector<sizing::Polyline> strokes;
    std::vector<float> coverage;  // empty when not needed or there are no strokes
  };
  const bool edge_coverage = rgb || ink_per_cell(style);
  const double stroke_width = stroke_width_per_rmin * rmin;
  std::future<Edges> edges;
  if (style.edges.enabled) {
    sizing::EdgeOptions detector = edge_options(style);
    // The fraction of the diagonal is the same in the working image as in the photo.
    detector.min_length =
        std::min(1.0, edge_min_length_scale(style) * rmin / std::hypot(gray.width, gray.height));
    // Half the stroke's width: the stroke then lies on the dark side of the edge.
    if (style.edges.dark_side) detector.dark_side_offset = 0.5 * stroke_width;
    edges = std::async(std::launch::async, [&gray, detector, edge_coverage, stroke_width] {
      Edges e{sizing::detect_edges(gray, detector), {}};
      if (edge_coverage && !e.strokes.empty()) {
        e.coverage = sizing::stroke_coverage(e.strokes, stroke_width, gray.width, gray.height);
      }
      return e;
    });
  }
  // A colour style: one coverage map per ink (sizing/separation.hpp), and per ink its own
  // field, sample and sifting, with its own seed.
  std::vector<std::vector<float>> coverage;
  std::vector<std::size_t> ink_end;  // a colour style: where each ink's samples end
  // Ink per cell in one ink: the gray a viewer sees, which both the field and the dots read.
  sizing::GrayImage encoded;
  if (rgb) {
    const std::vector<sizing::SeparationInk> inks = separation_inks(style);
    coverage = sizing::separate(*rgb, inks, to_rgb(style.paper.color), separation_options(style));
    // The inks' samples are independent, so their dots overlap: opaque inks each cover
    // enough to show their share under the later inks; overprinted ones are meant to
    // overlap, and the separation counts on their falling independently.
    if (style.colors.mixing == styles::Mixing::juxtapose) sizing::cover_for_overlap(coverage);
    std::vector<GridSizing> fields;
    double estimate = 0;
    for (const auto& c : coverage) {
      fields.push_back(encoded_sizing_field(coverage_gray(c, gray.width, gray.height), s, rmin));
      estimate += estimate_sample_count(fields.back());
    }
    result.times.field = clock.lap();
    if (estimate > s.max_points) throw TooManyDots(estimate, s.max_points);
    for (std::size_t k = 0; k < fields.size(); ++k) {
      std::vector<Sample> samples = sample_and_sift(fields[k], ink_seed(style.sampling.seed, k),
                                                    style.sampling.sift, progress, result, clock);
      result.sample_inks.insert(result.sample_inks.end(), samples.size(), std::uint16_t(k));
      result.samples.insert(result.samples.end(), samples.begin(), samples.end());
      ink_end.push_back(result.samples.size());
    }
  } else {
    if (ink_per_cell(style)) encoded = encoded_gray(gray);
    const GridSizing field = encoded.empty() ? photo_sizing_field(gray, s, rmin)
                                             : encoded_sizing_field(encoded, s, rmin);
    result.times.field = clock.lap();
    const double estimate = estimate_sample_count(field);
    if (estimate > s.max_points) throw TooManyDots(estimate, s.max_points);
    result.samples =
        sample_and_sift(field, style.sampling.seed, style.sampling.sift, progress, result, clock);
  }

  renderer::Drawing& drawing = result.drawing;
  drawing.width = gray.width;
  drawing.height = gray.height;
  drawing.stroke_width = stroke_width;
  std::vector<float> strokes;  // their coverage, when edge_coverage
  if (edges.valid()) {
    progress.stage("edges");
    Edges e = edges.get();
    for (auto& stroke : e.strokes) drawing.strokes.push_back(std::move(stroke));
    strokes = std::move(e.coverage);
  }
  drawing.shape = dot_shape(style);
  drawing.inks = {renderer::Ink{"dots", to_color(style.dots.color)}};
  drawing.metadata = s.metadata;
  drawing.dots.reserve(result.samples.size());
  if (rgb) {
    progress.stage("inking");
    drawing.inks.clear();
    drawing.overprint = style.colors.mixing == styles::Mixing::overprint;
    for (const styles::Ink& ink : style.colors.inks)
      drawing.inks.push_back({ink.name, to_color(ink.color)});
    // The strokes' coverage (from the edges' thread), once for all inks.
    std::size_t begin = 0;
    for (std::size_t k = 0; k < coverage.size(); ++k) {
      // Each ink prints its own coverage, less what the strokes already print.
      sizing::DarknessMap darkness{gray.width, gray.height, std::move(coverage[k])};
      if (!strokes.empty()) sizing::give_way_to_strokes(darkness, strokes);
      add_ink_dots(drawing, std::span(result.samples).subspan(begin, ink_end[k] - begin), darkness,
                   k);
      begin = ink_end[k];
    }
    result.overlap = ink_overlap(drawing);
  } else if (ink_per_cell(style)) {
    progress.stage("inking");
    // The darkness the dots print: the photo's, less what the strokes already print.
    sizing::DarknessMap darkness{gray.width, gray.height,
                                 std::vector<float>(encoded.values.size())};
    for (std::size_t i = 0; i < darkness.values.size(); ++i)
      darkness.values[i] = std::clamp(1.0f - encoded.values[i], 0.0f, 1.0f);
    if (!strokes.empty()) sizing::give_way_to_strokes(darkness, strokes);
    add_ink_dots(drawing, result.samples, darkness, 0);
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
  result.gcode = gcode_options(style, result.svg.pen_width_mm);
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
  if (colored(s.style)) {
    const sizing::RgbImage rgb = load_photo_rgb(photo, s);
    return render_gray(gray, &rgb, s, reporter, clock);
  }
  return render_gray(gray, nullptr, s, reporter, clock);
}

RenderResult render_photo(const sizing::GrayImage& gray, const RenderSettings& s,
                          const StageProgress& progress) {
  validate(s);
  Stopwatch clock;
  StageReporter reporter(progress);
  reporter.stage("loading");
  // Gray values alone have no colours to separate: a colour style stipples them in one ink.
  return render_gray(gray, nullptr, s, reporter, clock);
}

}  // namespace stipple::pipeline
