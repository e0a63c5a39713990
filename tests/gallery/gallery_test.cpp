// gallery/build.py end to end: it renders every photo in every bundled style, and the
// index.html it writes shows every thumbnail in a real browser, each linking to files that
// exist, with the preset, dot count and seconds of each render; the sheet fits a 1400 px
// window without scrolling sideways, and a non-square photo's thumbnails keep its aspect
// ratio, letterboxed on their preset's paper colour instead of black bars.

#include <OpenImageIO/imagebuf.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include "test_support.hpp"

namespace stipple::test {
namespace {

namespace fs = std::filesystem;

// Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on "'" + string + "'".
std::string q(const fs::path& p) {
  std::string quoted = "'";
  quoted += p.string();
  quoted += '\'';
  return quoted;
}

std::vector<std::string> bundled_styles() {
  const auto listing = run_stipple("styles");
  std::vector<std::string> styles;
  std::istringstream lines(listing.output);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    if (std::string name; words >> name) styles.push_back(name);
  }
  return styles;
}

// Headless Chromium with a fixed 1400 x 1400 CSS px window at one device pixel per CSS px, so
// the rectangles a page script reports are the screenshot's pixel coordinates. No scrollbars:
// the report the script appends makes a sheet of many presets taller than the window, and a
// scrollbar appearing then would narrow the grid after the boxes were measured.
std::string chromium(const fs::path& profile, const std::string& action, const fs::path& page) {
  return run_command(
             "timeout 120 /usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-quic "
             "--no-first-run --disable-background-networking --disable-component-update "
             "--disable-sync --allow-file-access-from-files --virtual-time-budget=10000 "
             "--hide-scrollbars "
             "--window-size=1400,1400 --force-device-scale-factor=1 --user-data-dir=" +
             q(profile) + " " + action + " " + q("file://" + page.string()) + " 2>/dev/null")
      .output;
}

// After every image has settled: how many loaded with pixels (naturalWidth > 0) and which did
// not, the window and scroll widths, and each image's box and natural size.
constexpr const char* report_script = R"(<script>
window.addEventListener('load', () => {
  const images = [...document.images];
  const broken = images.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src);
  const e = document.documentElement;
  const lines = ['images=' + images.length + ' broken=' + broken.length + ' ' + broken.join(' '),
                 'window=' + innerWidth + ' dpr=' + devicePixelRatio + ' scroll=' + e.scrollWidth +
                     ' client=' + e.clientWidth];
  for (const i of images) {
    const r = i.getBoundingClientRect();
    lines.push('image ' + i.getAttribute('src') + ' ' +
               [r.left, r.top, r.width, r.height, i.naturalWidth, i.naturalHeight].join(' '));
  }
  const p = document.createElement('pre');
  p.id = 'result';
  p.textContent = lines.join('\n');
  document.body.appendChild(p);
});
</script>)";

struct Box {
  double x = 0, y = 0, width = 0, height = 0;
  int natural_width = 0, natural_height = 0;
};

std::map<std::string, Box> image_boxes(const std::string& dom) {
  std::map<std::string, Box> boxes;
  const std::regex line(
      "image (\\S+) ([-0-9.e]+) ([-0-9.e]+) ([-0-9.e]+) ([-0-9.e]+) (\\d+) (\\d+)");
  for (std::sregex_iterator it(dom.begin(), dom.end(), line), end; it != end; ++it) {
    const auto& m = *it;
    boxes[m[1]] = {std::stod(m[2]), std::stod(m[3]), std::stod(m[4]),
                   std::stod(m[5]), std::stoi(m[6]), std::stoi(m[7])};
  }
  return boxes;
}

struct Size {
  int width = 0, height = 0;
};

Size image_size(const fs::path& path) {
  OIIO::ImageBuf image(path.string());
  EXPECT_TRUE(image.init_spec(path.string(), 0, 0)) << path << image.geterror();
  return {image.spec().width, image.spec().height};
}

// Whether a is b's aspect ratio to within one pixel of either's larger side.
bool same_aspect(Size a, Size b) {
  const long cross = static_cast<long>(a.width) * b.height - static_cast<long>(a.height) * b.width;
  return std::abs(cross) <= std::max({a.width, a.height, b.width, b.height});
}

// The smallest and largest channel values (0..255) of the letterbox bands above and below an
// object-fit: contain image drawn inside `box` (with its 1 px border), two pixels in from
// every band edge; the band height goes to *band_height.
std::pair<float, float> letterbox_range(const OIIO::ImageBuf& shot, const Box& box,
                                        double* band_height) {
  const double inner_w = box.width - 2, inner_h = box.height - 2;
  const double scale = std::min(inner_w / box.natural_width, inner_h / box.natural_height);
  *band_height = (inner_h - box.natural_height * scale) / 2;
  float low = 255, high = 0;
  const int x0 = static_cast<int>(std::ceil(box.x + 1 + 2));
  const int x1 = static_cast<int>(std::floor(box.x + 1 + inner_w - 2));
  for (double top : {box.y + 1, box.y + 1 + inner_h - *band_height}) {
    const int y0 = static_cast<int>(std::ceil(top + 2));
    const int y1 = static_cast<int>(std::floor(top + *band_height - 2));
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        for (int c = 0; c < std::min(3, shot.nchannels()); ++c) {
          const float v = shot.getchannel(x, y, 0, c) * 255;
          low = std::min(low, v);
          high = std::max(high, v);
        }
      }
    }
  }
  return {low, high};
}

TEST(Gallery, SheetShowsEveryRenderFitsA1400PxWindowAndLetterboxesOnPaper) {
  TempDir dir;
  const fs::path out = dir / "out";
  const std::vector<std::string> styles = bundled_styles();
  ASSERT_GE(styles.size(), 6u) << "the old table scrolled sideways past five presets";
  // coins.png (384 x 303) is the non-square photo. Thumbnails of 240 px, like the default
  // 440, are larger than the sheet shows them (the old table showed eight at 220 px).
  const auto build = run_command("/usr/bin/python3 '" STIPPLE_SOURCE_DIR
                                 "/gallery/build.py' --stipple '" STIPPLE_BINARY
                                 "' --photos-dir '" STIPPLE_SOURCE_DIR
                                 "/gallery/photos' --photos camera.png,coins.png "
                                 "--dpi 40 --thumb 240 --out " +
                                 q(out));
  ASSERT_EQ(build.exit_code, 0) << build.output;
  const std::string index = read_file(out / "index.html");

  // Every render has a card linking to its PNG, SVG and PDF, which exist.
  const std::regex link("href=\"([^\"]+)\"");
  std::set<std::string> targets;
  for (std::sregex_iterator it(index.begin(), index.end(), link), end; it != end; ++it)
    targets.insert((*it)[1]);
  for (const char* photo : {"camera", "coins"}) {
    for (const std::string& style : styles) {
      for (const char* ext : {"png", "svg", "pdf"}) {
        const std::string file = std::string(photo) + "/" + style + "." + ext;
        EXPECT_TRUE(targets.count(file)) << file;
        EXPECT_GT(fs::file_size(out / file), 100u) << file;
      }
    }
  }
  const std::regex caption("<b>([a-z]+)</b><br>[0-9,]+ dots &middot; [0-9.]+ s<br>");
  EXPECT_EQ(std::distance(std::sregex_iterator(index.begin(), index.end(), caption),
                          std::sregex_iterator()),
            static_cast<long>(2 * styles.size()));

  // Each thumbnail has its render's aspect ratio, 240 px on its longer side: no padding to a
  // square. The paper preset's render has the photo's aspect.
  for (const char* photo : {"camera", "coins"}) {
    for (const std::string& style : styles) {
      const Size thumb = image_size(out / "thumbs" / (std::string(photo) + "-" + style + ".png"));
      const Size render = image_size(out / photo / (style + ".png"));
      EXPECT_EQ(std::max(thumb.width, thumb.height), 240) << photo << " " << style;
      EXPECT_TRUE(same_aspect(thumb, render))
          << photo << " " << style << ": thumbnail " << thumb.width << "x" << thumb.height
          << ", render " << render.width << "x" << render.height;
    }
  }
  EXPECT_TRUE(same_aspect(image_size(out / "coins" / "paper.png"), {384, 303}));

  if (::access("/usr/bin/chromium", X_OK) != 0) GTEST_SKIP() << "no /usr/bin/chromium";
  std::string checked = index;
  checked.insert(checked.rfind("</body>"), report_script);
  write_file(out / "check.html", checked);
  const std::string dom = chromium(dir / "chrome", "--dump-dom", out / "check.html");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("images=(\\d+) broken=(\\d+)([^\n<]*)")))
      << dom.substr(0, 2000);
  EXPECT_EQ(std::stoul(m[1]), 2 * styles.size());
  EXPECT_EQ(m[2], "0") << m[3];
  ASSERT_TRUE(std::regex_search(
      dom, m, std::regex("window=(\\d+) dpr=([0-9.]+) scroll=(\\d+) client=(\\d+)")));
  ASSERT_EQ(m[1], "1400");
  ASSERT_EQ(m[2], "1");
  EXPECT_LE(std::stoi(m[3]), std::stoi(m[4])) << "the sheet scrolls sideways in 1400 px";

  // In a screenshot of the same page, the bands above and below coins' thumbnails are the
  // paper colour: white for paper, black for inverted (both #ffffff / #000000 presets).
  const fs::path shot_path = dir / "shot.png";
  chromium(dir / "chrome-shot", "--screenshot=" + q(shot_path), out / "check.html");
  OIIO::ImageBuf shot(shot_path.string());
  ASSERT_TRUE(shot.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << shot.geterror();
  ASSERT_EQ(shot.spec().width, 1400);
  const auto boxes = image_boxes(dom);
  for (const auto& [style, paper] : {std::pair<const char*, float>{"paper", 255},
                                     std::pair<const char*, float>{"inverted", 0}}) {
    const std::string src = std::string("thumbs/coins-") + style + ".png";
    ASSERT_TRUE(boxes.count(src)) << src;
    const Box& box = boxes.at(src);
    ASSERT_LE(box.y + box.height, shot.spec().height) << src;
    EXPECT_NEAR(box.width, box.height, 0.5) << src << ": the frame is square";
    double band = 0;
    const auto [low, high] = letterbox_range(shot, box, &band);
    EXPECT_GE(band, 8) << src;
    EXPECT_NEAR(low, paper, 3) << src;
    EXPECT_NEAR(high, paper, 3) << src;
  }

  // The checks can fail: a missing image is reported as broken, and a 2000 px wide element
  // as a sideways scroll.
  std::string wide = checked;
  wide.insert(wide.rfind("<script>"),
              "<img src=\"missing.png\"><div style=\"width: 2000px\">wide</div>");
  write_file(out / "wide.html", wide);
  const std::string dom2 = chromium(dir / "chrome2", "--dump-dom", out / "wide.html");
  ASSERT_TRUE(std::regex_search(dom2, m, std::regex("images=(\\d+) broken=(\\d+)")))
      << dom2.substr(0, 2000);
  EXPECT_EQ(m[2], "1");
  ASSERT_TRUE(std::regex_search(dom2, m, std::regex("scroll=(\\d+) client=(\\d+)")));
  EXPECT_GT(std::stoi(m[1]), std::stoi(m[2]));
}

}  // namespace
}  // namespace stipple::test
