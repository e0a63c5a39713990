// gallery/build.py end to end: it renders every photo in every requested style, and the
// index.html it writes shows every thumbnail in a real browser, each linking to files that
// exist, with the preset, dot count and seconds of each render.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <regex>
#include <set>

#include "test_support.hpp"

namespace stipple::test {
namespace {

namespace fs = std::filesystem;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

TEST(Gallery, IndexShowsEveryRenderAndEveryImageLoadsInChromium) {
  TempDir dir;
  const fs::path out = dir / "out";
  const auto build = run_command(
      "/usr/bin/python3 '" STIPPLE_SOURCE_DIR "/gallery/build.py' --stipple '" STIPPLE_BINARY
      "' --photos-dir '" STIPPLE_SOURCE_DIR "/gallery/photos' --photos camera.png,coins.png "
      "--styles paper,inverted,plotter --dpi 40 --thumb 120 --out " + q(out));
  ASSERT_EQ(build.exit_code, 0) << build.output;
  const std::string index = read_file(out / "index.html");

  // Six cells, each linking to its PNG, SVG and PDF, which exist.
  const std::regex link("href=\"([^\"]+)\"");
  std::set<std::string> targets;
  for (std::sregex_iterator it(index.begin(), index.end(), link), end; it != end; ++it)
    targets.insert((*it)[1]);
  for (const char* photo : {"camera", "coins"}) {
    for (const char* style : {"paper", "inverted", "plotter"}) {
      for (const char* ext : {"png", "svg", "pdf"}) {
        const std::string file = std::string(photo) + "/" + style + "." + ext;
        EXPECT_TRUE(targets.count(file)) << file;
        EXPECT_GT(fs::file_size(out / file), 100u) << file;
      }
    }
  }
  const std::regex caption("<b>(paper|inverted|plotter)</b> &middot; [0-9,]+ dots &middot; "
                           "[0-9.]+ s");
  EXPECT_EQ(std::distance(std::sregex_iterator(index.begin(), index.end(), caption),
                          std::sregex_iterator()),
            6);

  if (::access("/usr/bin/chromium", X_OK) != 0) GTEST_SKIP() << "no /usr/bin/chromium";
  // The sheet beside itself with a script that reports, after every image has settled, how
  // many loaded with pixels (naturalWidth > 0) and which did not.
  std::string checked = index;
  checked.insert(checked.rfind("</body>"), R"(<script>
window.addEventListener('load', () => {
  const images = [...document.images];
  const broken = images.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src);
  const p = document.createElement('pre');
  p.id = 'result';
  p.textContent = 'images=' + images.length + ' broken=' + broken.length + ' ' + broken.join(' ');
  document.body.appendChild(p);
});
</script>)");
  write_file(out / "check.html", checked);
  const auto c = run_command(
      "timeout 120 /usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-quic "
      "--no-first-run --disable-background-networking --disable-component-update "
      "--disable-sync --allow-file-access-from-files --virtual-time-budget=10000 "
      "--user-data-dir=" + q(dir / "chrome") + " --dump-dom " +
      q("file://" + (out / "check.html").string()) + " 2>/dev/null");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(c.output, m, std::regex("images=(\\d+) broken=(\\d+)([^<]*)")))
      << c.output.substr(0, 2000);
  EXPECT_EQ(m[1], "6");
  EXPECT_EQ(m[2], "0") << m[3];

  // A broken image is reported: the check itself can fail.
  fs::remove(out / "thumbs" / "coins-plotter.png");
  fs::remove(out / "coins" / "plotter.png");
  const auto c2 = run_command(
      "timeout 120 /usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-quic "
      "--no-first-run --disable-background-networking --disable-component-update "
      "--disable-sync --allow-file-access-from-files --virtual-time-budget=10000 "
      "--user-data-dir=" + q(dir / "chrome2") + " --dump-dom " +
      q("file://" + (out / "check.html").string()) + " 2>/dev/null");
  ASSERT_TRUE(std::regex_search(c2.output, m, std::regex("images=(\\d+) broken=(\\d+)")))
      << c2.output.substr(0, 2000);
  EXPECT_EQ(m[2], "1");
}

}  // namespace
}  // namespace stipple::test
