// The PDF writer's pieces (renderer/src/pdf.hpp): numbers, text strings, and a whole file that
// poppler reads back.

#include "pdf.hpp"

#include <gtest/gtest.h>

#include <string>

#include "stipple/renderer/drawing.hpp"
#include "test_support.hpp"

namespace stipple::renderer::pdf {
namespace {

TEST(Pdf, NumbersAreFixedPointWithoutTrailingZeros) {
  ContentStream c(3);
  c << 1 << 0.5 << -0.25 << 2.0004 << 2.0005 << -0.0001 << 123456.789 << 1e-9;
  c.op("x");
  EXPECT_EQ(c.text(), "1 0.5 -0.25 2 2.001 0 123456.789 0 x\n");
  ContentStream d(0);
  d << 2.5 << 3.5 << 10;
  EXPECT_EQ(d.text(), "2 4 10 ");  // to_chars rounds half to even
  ContentStream e(2);
  e.color(1, 0.5, 1.0 / 3, false).color(0, 0, 0, true);
  EXPECT_EQ(e.text(), "1 0.5 0.3333 rg\n0 0 0 RG\n");
  EXPECT_EQ(e.decimals(), 2);  // colors keep their own decimals
}

TEST(Pdf, TextStringsAreEscapedOrUtf16) {
  EXPECT_EQ(text_string("stipple"), "(stipple)");
  EXPECT_EQ(text_string("a(b)c\\"), "(a\\(b\\)c\\\\)");
  EXPECT_EQ(text_string("a\nb"), "<FEFF0061000A0062>");
  EXPECT_EQ(text_string("\xC3\xA9"), "<FEFF00E9>");             // é
  EXPECT_EQ(text_string("\xF0\x9F\x96\x8B"), "<FEFFD83DDD8B>");  // U+1F58B, a surrogate pair
  EXPECT_EQ(text_string("\xC3"), "<FEFFFFFD>");                  // truncated: U+FFFD
  EXPECT_EQ(text_string("\xFF" "a"), "<FEFFFFFD0061>");
}

TEST(Pdf, AWrittenPageReadsBackWithItsInfo) {
  test::TempDir dir;
  ContentStream c(2);
  c.color(0, 0, 0, false);
  c << 10 << 10 << 20 << 20;
  c.op("re f");
  Info info{"stipple", "D:20000101000000Z", "k = \"v\"\n\xC3\xA9"};
  write(dir / "a.pdf", 200, 100, c, info);
  const std::string bytes = test::read_file(dir / "a.pdf");
  EXPECT_EQ(bytes.substr(0, 9), "%PDF-1.4\n");
  EXPECT_EQ(bytes.substr(bytes.size() - 6), "%%EOF\n");
  const auto r = test::run_command("pdfinfo '" + (dir / "a.pdf").string() + "' 2>&1");
  if (r.exit_code != 0 && r.output.find("not found") != std::string::npos)
    GTEST_SKIP() << "no pdfinfo";
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Page size:       200 x 100 pts"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Creator:         stipple"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Subject:         k = \"v\"\n\xC3\xA9"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Syntax"), std::string::npos) << r.output;  // no repairs
  EXPECT_THROW(write(dir / "no" / "such" / "a.pdf", 10, 10, c, info), RenderError);
}

}  // namespace
}  // namespace stipple::renderer::pdf
