// render_photo and the photo's sizing field on a bundled photo: the same seed gives the same
// dots and another seed others, the dots lie inside the photo with radii of the field, the
// auto page, `sample --sizing`'s field is the one the render samples, errors carry data.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "stipple/pipeline/derived.hpp"
#include "stipple/pipeline/errors.hpp"
#include "stipple/pipeline/photo_sizing.hpp"
#include "stipple/pipeline/render_photo.hpp"
#include "stipple/pipeline/style_settings.hpp"
#include "stipple/pipeline/version.hpp"
#include "stipple/sampling/checks.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/styles/load.hpp"

namespace stipple::pipeline {
namespace {

const std::filesystem::path kCamera =
    std::filesystem::path(STIPPLE_SOURCE_DIR) / "gallery/photos/camera.png";

// A coarser spacing than the presets' (about 5k dots instead of 60k) keeps each render quick.
RenderSettings quick_settings(std::uint64_t seed = 1) {
  RenderSettings s;
  s.rmin = 4;
  s.style.sampling.seed = seed;
  return s;
}

bool same_samples(const std::vector<Sample>& a, const std::vector<Sample>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].r != b[i].r) return false;
  }
  return true;
}

TEST(RenderPhoto, SameSeedSameDotsAnotherSeedOthers) {
  const RenderResult a = render_photo(kCamera, quick_settings(1));
  const RenderResult b = render_photo(kCamera, quick_settings(1));
  const RenderResult c = render_photo(kCamera, quick_settings(2));
  ASSERT_GT(a.drawing.dots.size(), 1000u);
  EXPECT_TRUE(same_samples(a.samples, b.samples));
  ASSERT_EQ(a.drawing.dots.size(), b.drawing.dots.size());
  for (std::size_t i = 0; i < a.drawing.dots.size(); ++i) {
    ASSERT_EQ(a.drawing.dots[i].x, b.drawing.dots[i].x) << i;
    ASSERT_EQ(a.drawing.dots[i].y, b.drawing.dots[i].y) << i;
    ASSERT_EQ(a.drawing.dots[i].radius, b.drawing.dots[i].radius) << i;
  }
  EXPECT_FALSE(same_samples(a.samples, c.samples));
}

TEST(RenderPhoto, DotsAreASiftedMaximalSampleInsideThePhoto) {
  const RenderSettings s = quick_settings();
  const RenderResult r = render_photo(kCamera, s);
  ASSERT_EQ(r.image_width, 512);
  ASSERT_EQ(r.image_height, 512);
  EXPECT_EQ(r.rmin, 4);
  EXPECT_LT(r.samples.size(), r.sampled);  // sifting removed some
  const Domain domain{512, 512};
  for (const Sample& p : r.samples) {
    ASSERT_TRUE(domain.contains(p.x, p.y)) << p.x << ", " << p.y;
    ASSERT_GE(p.r, s.rmin);
    ASSERT_LE(p.r, s.rmin * (1 + s.style.tone.contrast) * (1 + 1e-12));
  }
  EXPECT_TRUE(find_conflicts(r.samples).empty());
  EXPECT_TRUE(uncovered_power_vertices(r.samples, domain).covered());
  // Absolute dots: every dot of radius dot_scale rmin (size_by_tone is 0), all drawn.
  ASSERT_EQ(r.drawing.dots.size(), r.samples.size());
  for (const renderer::Dot& d : r.drawing.dots) {
    ASSERT_TRUE(domain.contains(d.x, d.y));
    ASSERT_EQ(d.radius, dot_scale(s.style) * s.rmin);
  }
  // dots.radius and edges.width are in spacings: 0.99 / sqrt 2 and 1 / sqrt 2 rmin.
  EXPECT_DOUBLE_EQ(dot_scale(s.style), 0.99 / std::sqrt(2.0));
  EXPECT_FALSE(r.drawing.strokes.empty());
  EXPECT_EQ(r.drawing.stroke_width, stroke_scale(s.style) * s.rmin);
  EXPECT_DOUBLE_EQ(r.drawing.stroke_width, 4 / std::sqrt(2.0));
}

TEST(RenderPhoto, AutoPagePutsTheLongSideAt200mm) {
  RenderSettings s = quick_settings();
  s.style.edges.enabled = false;
  RenderResult r = render_photo(kCamera, s);
  EXPECT_DOUBLE_EQ(r.page.width_mm, 200);
  EXPECT_DOUBLE_EQ(r.page.height_mm, 200);
  EXPECT_EQ(r.page.dpi, 300);
  EXPECT_TRUE(r.drawing.strokes.empty());
  // The pen width is pen_scale rmin on the page: 200 mm / 512 px a pixel.
  EXPECT_DOUBLE_EQ(r.svg.pen_width_mm, pen_scale(s.style) * 4 * 200.0 / 512);
  EXPECT_DOUBLE_EQ(r.svg.pen_width_mm, 0.5 / std::sqrt(2.0) * 4 * 200.0 / 512);

  // A margin is added around the picture; one fixed side keeps the aspect ratio.
  s.style.page.margin = 10;
  r = render_photo(kCamera, s);
  EXPECT_DOUBLE_EQ(r.page.width_mm, 220);
  EXPECT_DOUBLE_EQ(r.page.height_mm, 220);
  s.style.page.height = 100;
  s.style.page.margin = 5;
  r = render_photo(kCamera, s);
  EXPECT_DOUBLE_EQ(r.page.width_mm, 100);
  EXPECT_DOUBLE_EQ(r.page.height_mm, 100);
  // In inches, and the paper's colour and transparency from paper.color.
  s.style.page.unit = styles::Unit::in;
  s.style.page.height = 2;
  s.style.page.margin = 0;
  s.style.paper.color = {255, 0, 0, 0};
  r = render_photo(kCamera, s);
  EXPECT_DOUBLE_EQ(r.page.height_mm, 50.8);
  EXPECT_DOUBLE_EQ(r.page.width_mm, 50.8);
  EXPECT_EQ(r.page.paper.r, 1.0);
  EXPECT_EQ(r.page.paper.g, 0.0);
  EXPECT_TRUE(r.page.transparent_paper);
}

TEST(RenderPhoto, LoadedGrayGivesTheSameResultAsThePath) {
  const RenderSettings s = quick_settings(5);
  const RenderResult from_path = render_photo(kCamera, s);
  const RenderResult from_gray = render_photo(load_photo(kCamera, s), s);
  EXPECT_TRUE(same_samples(from_path.samples, from_gray.samples));
  EXPECT_EQ(from_path.drawing.strokes.size(), from_gray.drawing.strokes.size());
}

TEST(PhotoSizingField, IsTheFieldTheRenderSamples) {
  // Unsifted, the render's dots are the MPS of its field: the field from the file must give
  // them exactly, tone matching included.
  RenderSettings s = quick_settings(3);
  s.style.sampling.sift = false;
  s.style.edges.enabled = false;
  s.style.svg.optimize_travel = false;
  const RenderResult r = render_photo(kCamera, s);
  const GridSizing field = photo_sizing_field(kCamera, s);
  EXPECT_EQ(field.domain().width, 512);
  EXPECT_EQ(field.domain().height, 512);
  MpsOptions mps;
  mps.seed = 3;
  EXPECT_TRUE(same_samples(r.samples, maximal_poisson_disk_sample(field, mps)));

  // Tone matching changes the field: the plain r(g) of the same photo is another one.
  RenderSettings plain = s;
  plain.match_tone = false;
  const GridSizing plain_field = photo_sizing_field(kCamera, plain);
  int differ = 0;
  for (double y = 0.5; y < 512; y += 16) {
    for (double x = 0.5; x < 512; x += 16) differ += field.radius(x, y) != plain_field.radius(x, y);
  }
  EXPECT_GT(differ, 100);
}

TEST(RenderPhoto, ReportsEveryStageInOrderAndEndsAtOne) {
  std::vector<std::string> stages;
  double last = -1;
  bool fractions_in_range = true;
  render_photo(kCamera, quick_settings(), [&](std::string_view stage, double fraction) {
    if (stages.empty() || stages.back() != stage) {
      stages.emplace_back(stage);
      if (fraction != 0) fractions_in_range = false;
    }
    if (!(fraction >= 0 && fraction <= 1)) fractions_in_range = false;
    last = fraction;
  });
  EXPECT_EQ(stages,
            (std::vector<std::string>{"loading", "sizing", "sampling", "sifting", "edges"}));
  EXPECT_TRUE(fractions_in_range);
  EXPECT_EQ(last, 1.0);
}

TEST(RenderPhoto, ErrorsCarryTheSettingAndTheFigures) {
  RenderSettings s = quick_settings();
  s.style.page.dpi = 0;
  try {
    render_photo(kCamera, s);
    FAIL() << "dpi 0 accepted";
  } catch (const SettingsError& e) {
    EXPECT_EQ(e.setting(), Setting::dpi);
    EXPECT_EQ(e.problem(), "must be between 1 and 10000, got 0");
    EXPECT_EQ(std::string(e.what()), "dpi: must be between 1 and 10000, got 0");
  }
  s = quick_settings();
  s.style.dots.radius = 0;
  EXPECT_THROW(render_photo(kCamera, s), SettingsError);
  // A dot radius above 10 spacings is refused as the derived dot_scale.
  s = quick_settings();
  s.style.dots.radius = 20 * s.style.density.spacing;
  try {
    render_photo(kCamera, s);
    FAIL() << "dot_scale 20 accepted";
  } catch (const SettingsError& e) {
    EXPECT_EQ(std::string(e.what()), "dot_scale: must be in (0, 10]");
  }
  s = quick_settings();
  s.style.page.margin = 150;  // auto sides would add the margins; a 250 mm side has no room
  s.style.page.width = 250;
  try {
    render_photo(kCamera, s);
    FAIL() << "margin accepted";
  } catch (const SettingsError& e) {
    EXPECT_EQ(e.setting(), Setting::page_margin);
  }
  s = quick_settings();
  s.max_points = 100;
  try {
    render_photo(kCamera, s);
    FAIL() << "max_points ignored";
  } catch (const TooManyDots& e) {
    EXPECT_EQ(e.limit(), 100);
    EXPECT_GT(e.estimate(), 1000);
  }
  EXPECT_THROW(render_photo(kCamera.parent_path() / "missing.png", quick_settings()),
               sizing::ImageError);
}

TEST(StyleSettings, RecordTheStyleSeedAndVersion) {
  styles::Style style = styles::load_style("bold");
  styles::apply_overrides(style, {"sampling.seed=42"});
  RenderSettings base;
  base.rmin = 3;
  base.metadata.emplace_back("caller", "kept");
  const RenderSettings s = settings_from_style(style, base);
  EXPECT_EQ(s.style, style);
  EXPECT_EQ(s.rmin, 3);
  ASSERT_EQ(s.metadata.size(), 4u);
  EXPECT_EQ(s.metadata[0].first, "caller");
  EXPECT_EQ(version(), STIPPLE_VERSION);
  bool has_seed = false, has_version = false, has_style = false;
  for (const auto& [key, value] : s.metadata) {
    has_seed = has_seed || (key == "stipple:seed" && value == "42");
    has_version = has_version || (key == "stipple:version" && value == version());
    has_style =
        has_style || (key == "stipple:style" && value.find("seed = 42") != std::string::npos);
  }
  EXPECT_TRUE(has_seed && has_version && has_style);
}

}  // namespace
}  // namespace stipple::pipeline
