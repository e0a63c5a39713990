// The PDF writer's pieces (renderer/src/pdf.hpp): numbers, text strings, and a whole file that
// poppler reads back.

#include "pdf.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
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
  EXPECT_EQ(text_string("\xC3\xA9"), "<FEFF00E9>");              // é
  EXPECT_EQ(text_string("\xF0\x9F\x96\x8B"), "<FEFFD83DDD8B>");  // U+1F58B, a surrogate pair
  EXPECT_EQ(text_string("\xC3"), "<FEFFFFFD>");                  // truncated: U+FFFD
  EXPECT_EQ(text_string("\xFF"
                        "a"),
            "<FEFFFFFD0061>");
}

// A stream of millions of dots is deflated as it is composed: it never holds much more than a
// MiB of text, and its bytes are those of deflating the whole text at once (as compress2 did
// before, so that every PDF keeps its bytes).
TEST(Pdf, ALongStreamIsDeflatedAsItGrowsToTheSameBytes) {
  ContentStream c(3);
  std::string whole;  // everything appended
  std::size_t most = 0;
  for (std::int64_t i = 0; i < 300'000; ++i) {
    const double x = 0.001 * double((i * 7919) % 1'000'003), y = 0.37 * double(i % 1000);
    c << x << y;
    c.op("m h");
    ContentStream one(3);
    one << x << y;
    whole += one.text() + "m h\n";
    most = std::max(most, c.text().size());
  }
  ASSERT_GT(whole.size(), std::size_t(4) << 20);
  EXPECT_LT(most, (std::size_t(1) << 20) + 64);
  uLongf size = compressBound(uLong(whole.size()));
  std::string expected(size, '\0');
  ASSERT_EQ(compress2(reinterpret_cast<Bytef*>(expected.data()), &size,
                      reinterpret_cast<const Bytef*>(whole.data()), uLong(whole.size()), 1),
            Z_OK);
  expected.resize(size);
  const ContentStream::Deflated d = c.deflated();
  EXPECT_GT(d.head.size(), expected.size() / 2);  // most of it deflated while composing
  EXPECT_TRUE(d.head + d.tail == expected);
  const ContentStream::Deflated again = c.deflated();  // the stream stays open
  EXPECT_TRUE(again.head + again.tail == expected);
  // Short streams are deflated at the end only, to the same bytes as well.
  ContentStream s(2);
  s << 1.5 << 2;
  s.op("m");
  const ContentStream::Deflated short_one = s.deflated();
  EXPECT_TRUE(short_one.head.empty());
  std::string text = "1.5 2 m\n", short_expected(compressBound(uLong(text.size())), '\0');
  size = uLongf(short_expected.size());
  compress2(reinterpret_cast<Bytef*>(short_expected.data()), &size,
            reinterpret_cast<const Bytef*>(text.data()), uLong(text.size()), 1);
  short_expected.resize(size);
  EXPECT_TRUE(short_one.tail == short_expected);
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
