#include "pdf.hpp"

#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include "stipple/renderer/drawing.hpp"

namespace stipple::renderer::pdf {

namespace {

// bench_writers, 40k dots: level 1 deflates the content in 0.020 s to 469 kB, the default
// level 6 in 0.083 s to 393 kB. (camera.png's default render: 0.41 MB here, 1.09 MB from Cairo.)
constexpr int kDeflateLevel = 1;

std::string deflated(const std::string& text) {
  uLongf size = compressBound(uLong(text.size()));
  std::string out(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(out.data()), &size,
                reinterpret_cast<const Bytef*>(text.data()), uLong(text.size()),
                kDeflateLevel) != Z_OK) {
    throw RenderError("cannot compress the PDF's content");
  }
  out.resize(size);
  return out;
}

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
  const bool ascii = std::all_of(utf8.begin(), utf8.end(),
                                 [](char c) { return c >= 0x20 && c < 0x7F; });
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
  const std::string stream = deflated(content.text());
  ContentStream box(3);
  box << 0 << 0 << width_pt << height_pt;

  std::string out = "%PDF-1.4\n%\xE2\xE3\xCF\xD3\n";
  std::vector<std::size_t> offsets;
  const auto object = [&](const std::string& body) {
    offsets.push_back(out.size());
    out += std::to_string(offsets.size()) + " 0 obj\n" + body + "\nendobj\n";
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
  object("<< /Length " + std::to_string(stream.size()) + " /Filter /FlateDecode >>\nstream\n" +
         stream + "\nendstream");
  std::string dictionary = "<< /Producer " + text_string(info.creator) + " /Creator " +
                           text_string(info.creator);
  if (!info.creation_date.empty())
    dictionary += " /CreationDate " + text_string(info.creation_date);
  if (!info.subject.empty()) dictionary += " /Subject " + text_string(info.subject);
  object(dictionary + " >>");
  for (const Form& form : forms) {
    ContentStream bbox(6);
    for (const double v : form.bbox) bbox << v;
    std::string b = bbox.text();
    b.pop_back();
    const std::string body = deflated(form.content.text());
    object("<< /Type /XObject /Subtype /Form /BBox [" + b +
           "] /Group << /S /Transparency /I true >> /Length " + std::to_string(body.size()) +
           " /Filter /FlateDecode >>\nstream\n" + body + "\nendstream");
  }

  const std::size_t xref = out.size();
  out += "xref\n0 " + std::to_string(offsets.size() + 1) + "\n0000000000 65535 f \n";
  char line[32];
  for (const std::size_t at : offsets) {
    std::snprintf(line, sizeof line, "%010zu 00000 n \n", at);
    out += line;
  }
  out += "trailer\n<< /Size " + std::to_string(offsets.size() + 1) +
         " /Root 1 0 R /Info 5 0 R >>\nstartxref\n" + std::to_string(xref) + "\n%%EOF\n";

  std::ofstream f(file, std::ios::binary);
  f.write(out.data(), std::streamsize(out.size()));
  f.close();
  if (!f) throw RenderError("cannot write " + file.string());
}

}  // namespace stipple::renderer::pdf
