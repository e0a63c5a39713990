#include "pdf.hpp"

#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string_view>
#include <vector>

#include "stipple/renderer/drawing.hpp"

namespace stipple::renderer::pdf {

namespace {

// bench_writers, 40k dots: level 1 deflates the content in 0.020 s to 469 kB, the default
// level 6 in 0.083 s to 393 kB. (camera.png's default render: 0.41 MB here, 1.09 MB from Cairo.)
constexpr int kDeflateLevel = 1;

// Text is deflated a MiB at a time while the stream is composed.
constexpr std::size_t kDeflateChunk = std::size_t(1) << 20;

// The next code point of UTF-8 `s` at `i` (advanced past it); U+FFFD for a malformed one.
char32_t next_code_point(std::string_view s, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b = byte(i);
  int extra = b < 0x80 ? 0 : (b >> 5) == 6 ? 1 : (b >> 4) == 14 ? 2 : (b >> 3) == 30 ? 3 : -1;
  if (extra < 0 || i + extra >= s.size() + (extra == 0 ? 1 : 0)) {
    ++i;
    return extra == 0 ? b : 0xFFFD;
  }
  char32_t c = extra == 0 ? b : b & (0x3F >> extra);
  for (int k = 1; k <= extra; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) {
      ++i;
      return 0xFFFD;
    }
    c = (c << 6) | (byte(i + k) & 0x3F);
  }
  i += std::size_t(extra) + 1;
  if (c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) return 0xFFFD;
  return c;
}

}  // namespace

// A zlib deflate stream as compress2() makes it (level kDeflateLevel, a 32 kB window, the
// default memory level and strategy): fed in pieces with Z_NO_FLUSH, it gives the bytes of
// deflating the whole input at once.
struct ContentStream::Compressor {
  z_stream z{};
  Compressor() {
    if (deflateInit(&z, kDeflateLevel) != Z_OK)
      throw RenderError("cannot start the PDF's compressor");
  }
  Compressor(const Compressor& other) {
    if (deflateCopy(&z, const_cast<z_stream*>(&other.z)) != Z_OK)
      throw RenderError("cannot copy the PDF's compressor");
  }
  Compressor& operator=(const Compressor&) = delete;
  ~Compressor() { deflateEnd(&z); }

  // Deflates `text`, appending to `out`; with `finish`, ends the stream.
  void deflate(const std::string& text, bool finish, std::string& out) {
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
    z.avail_in = uInt(text.size());
    const int flush = finish ? Z_FINISH : Z_NO_FLUSH;
    unsigned char buffer[1 << 16];
    for (;;) {
      z.next_out = buffer;
      z.avail_out = sizeof buffer;
      const int status = ::deflate(&z, flush);
      if (status == Z_STREAM_ERROR) throw RenderError("cannot compress the PDF's content");
      out.append(reinterpret_cast<const char*>(buffer), sizeof buffer - z.avail_out);
      if (finish ? status == Z_STREAM_END : z.avail_in == 0 && z.avail_out != 0) break;
    }
  }
};

ContentStream::ContentStream(int decimals) : decimals_(decimals) {}
ContentStream::~ContentStream() = default;
ContentStream::ContentStream(ContentStream&&) noexcept = default;
ContentStream& ContentStream::operator=(ContentStream&&) noexcept = default;

void ContentStream::deflate_text() {
  if (!z_) z_ = std::make_unique<Compressor>();
  z_->deflate(text_, false, deflated_);
  text_.clear();
}

ContentStream::Deflated ContentStream::deflated() const {
  Deflated d{deflated_, {}};
  Compressor rest = z_ ? Compressor(*z_) : Compressor();  // this stream stays open
  rest.deflate(text_, true, d.tail);
  return d;
}

ContentStream& ContentStream::operator<<(double v) {
  char buf[64];
  if (!std::isfinite(v)) v = 0;
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals_);
  if (ec != std::errc()) throw RenderError("a PDF number out of range");
  char* p = end;
  if (decimals_ > 0) {  // drop trailing zeros, then a trailing point
    while (p[-1] == '0') --p;
    if (p[-1] == '.') --p;
  }
  std::string_view number(buf, std::size_t(p - buf));
  if (number == "-0") number = "0";
  text_ += number;
  text_ += ' ';
  return *this;
}

ContentStream& ContentStream::op(std::string_view text) {
  text_ += text;
  text_ += '\n';
  if (text_.size() >= kDeflateChunk) deflate_text();
  return *this;
}

ContentStream& ContentStream::color(double r, double g, double b, bool stroke) {
  const int keep = decimals_;
  decimals_ = 4;  // 1/10000: finer than any 16-bit channel a viewer keeps
  *this << r << g << b;
  decimals_ = keep;
  return op(stroke ? "RG" : "rg");
}

std::string text_string(std::string_view utf8) {
  const bool ascii =
      std::all_of(utf8.begin(), utf8.end(), [](char c) { return c >= 0x20 && c < 0x7F; });
  if (ascii) {
    std::string out = "(";
    for (const char c : utf8) {
      if (c == '(' || c == ')' || c == '\\') out += '\\';
      out += c;
    }
    return out + ")";
  }
  std::string out = "<FEFF";
  char buf[8];
  const auto unit = [&](unsigned u) {
    std::snprintf(buf, sizeof buf, "%04X", u);
    out += buf;
  };
  for (std::size_t i = 0; i < utf8.size();) {
    const char32_t c = next_code_point(utf8, i);
    if (c >= 0x10000) {
      unit(0xD800 + ((c - 0x10000) >> 10));
      unit(0xDC00 + ((c - 0x10000) & 0x3FF));
    } else {
      unit(unsigned(c));
    }
  }
  return out + ">";
}

void write(const std::filesystem::path& file, double width_pt, double height_pt,
           const ContentStream& content, const Info& info, std::span<const Form> forms) {
  const ContentStream::Deflated stream = content.deflated();
  const std::size_t stream_size = stream.head.size() + stream.tail.size();
  ContentStream box(3);
  box << 0 << 0 << width_pt << height_pt;

  // Straight to the file, the deflated content in its two parts (never one more copy).
  std::ofstream f(file, std::ios::binary);
  std::size_t at = 0;  // bytes written
  const auto put = [&](std::string_view s) {
    f.write(s.data(), std::streamsize(s.size()));
    at += s.size();
  };
  put("%PDF-1.4\n%\xE2\xE3\xCF\xD3\n");
  std::vector<std::size_t> offsets;
  const auto begin_object = [&] {
    offsets.push_back(at);
    put(std::to_string(offsets.size()) + " 0 obj\n");
  };
  const auto object = [&](const std::string& body) {
    begin_object();
    put(body + "\nendobj\n");
  };
  object("<< /Type /Catalog /Pages 2 0 R >>");
  object("<< /Type /Pages /Kids [3 0 R] /Count 1 >>");
  std::string media = box.text();
  media.pop_back();  // the trailing space
  // Objects 1-5 are fixed; the forms follow from 6.
  std::string resources = "<< >>";
  if (!forms.empty()) {
    resources = "<< /ExtGState << /Multiply << /BM /Multiply >> >> /XObject <<";
    for (std::size_t i = 0; i < forms.size(); ++i)
      resources += " /Form" + std::to_string(i) + " " + std::to_string(6 + i) + " 0 R";
    resources += " >> >>";
  }
  object("<< /Type /Page /Parent 2 0 R /MediaBox [" + media + "] /Resources " + resources +
         " /Contents 4 0 R >>");
  begin_object();
  put("<< /Length " + std::to_string(stream_size) + " /Filter /FlateDecode >>\nstream\n");
  put(stream.head);
  put(stream.tail);
  put("\nendstream\nendobj\n");
  std::string dictionary =
      "<< /Producer " + text_string(info.creator) + " /Creator " + text_string(info.creator);
  if (!info.creation_date.empty())
    dictionary += " /CreationDate " + text_string(info.creation_date);
  if (!info.subject.empty()) dictionary += " /Subject " + text_string(info.subject);
  object(dictionary + " >>");
  for (const Form& form : forms) {
    ContentStream bbox(6);
    for (const double v : form.bbox) bbox << v;
    std::string b = bbox.text();
    b.pop_back();
    const ContentStream::Deflated body = form.content.deflated();
    begin_object();
    put("<< /Type /XObject /Subtype /Form /BBox [" + b +
        "] /Group << /S /Transparency /I true >> /Length " +
        std::to_string(body.head.size() + body.tail.size()) +
        " /Filter /FlateDecode >>\nstream\n");
    put(body.head);
    put(body.tail);
    put("\nendstream\nendobj\n");
  }

  const std::size_t xref = at;
  std::string out = "xref\n0 " + std::to_string(offsets.size() + 1) + "\n0000000000 65535 f \n";
  char line[32];
  for (const std::size_t offset : offsets) {
    std::snprintf(line, sizeof line, "%010zu 00000 n \n", offset);
    out += line;
  }
  out += "trailer\n<< /Size " + std::to_string(offsets.size() + 1) +
         " /Root 1 0 R /Info 5 0 R >>\nstartxref\n" + std::to_string(xref) + "\n%%EOF\n";
  put(out);
  f.close();
  if (!f) throw RenderError("cannot write " + file.string());
}

}  // namespace stipple::renderer::pdf
