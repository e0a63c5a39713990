#pragma once
// A small PDF 1.4 writer for the vector writer: one page whose content stream the caller
// composes with ContentStream (PDF's own path operators, ISO 32000-1 section 8.5), deflated,
// plus the document information dictionary. A stipple page is tens of thousands of dots; Cairo
// spent most of a render's writing time formatting and compressing their four-Bezier circles
// through its generic operators, where a dot here is five numbers' worth of text.
// Internal to stipple::renderer.

#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace stipple::renderer::pdf {

/// Composes a content stream. Numbers are written in fixed point with `decimals` digits
/// (trailing zeros dropped), so the same calls give the same bytes. The text is deflated as it
/// grows (a MiB at a time), so a page of millions of dots holds its compressed stream, not
/// its text.
class ContentStream {
 public:
  explicit ContentStream(int decimals);
  ~ContentStream();
  ContentStream(ContentStream&&) noexcept;
  ContentStream& operator=(ContentStream&&) noexcept;

  /// Appends each number, then one space.
  ContentStream& operator<<(double v);
  /// Appends an operator (or any text), then a newline.
  ContentStream& op(std::string_view text);
  /// Appends a color: "r g b rg" (fill) or "r g b RG" (stroke), channels in [0, 1].
  ContentStream& color(double r, double g, double b, bool stroke);

  /// The text not deflated yet: for a stream under a MiB, all of it.
  const std::string& text() const { return text_; }
  int decimals() const { return decimals_; }
  void set_decimals(int decimals) { decimals_ = decimals; }

  /// The whole stream deflated (zlib, level 1), in two parts written one after the other:
  /// what was deflated while composing (`head`, never copied), and the rest (`tail`). The bytes
  /// are those of deflating the whole text at once.
  struct Deflated {
    const std::string& head;
    std::string tail;
  };
  Deflated deflated() const;

 private:
  void deflate_text();  // text_ into deflated_, through z_

  std::string text_;
  int decimals_;
  struct Compressor;
  std::unique_ptr<Compressor> z_;  // null until the text first reaches a MiB
  std::string deflated_;
};

struct Info {
  std::string creator;        // /Creator and /Producer
  std::string creation_date;  // a PDF date, "D:20000101000000Z"
  std::string subject;        // UTF-8; empty: none
};

/// A form XObject the page's content paints as /Form<index> (`/Form0 Do`): an isolated
/// transparency group, so that what it paints is composited as one, with the blend mode in
/// force at the `Do` (the page's resources name /Multiply, an ExtGState of /BM /Multiply).
struct Form {
  ContentStream content{6};
  double bbox[4] = {0, 0, 0, 0};  // x0 y0 x1 y1 in the form's space (the CTM at the Do)
};

/// Writes `file`: one page of width_pt x height_pt points whose content is `content`
/// (deflated), its forms, and `info`. Throws RenderError when the file cannot be written.
void write(const std::filesystem::path& file, double width_pt, double height_pt,
           const ContentStream& content, const Info& info, std::span<const Form> forms = {});

/// A PDF text string for a UTF-8 value: a literal (escaped) string when it is printable
/// ASCII, else UTF-16BE with a byte order mark, in hex (malformed UTF-8 becomes U+FFFD).
/// Exposed for tests.
std::string text_string(std::string_view utf8);

}  // namespace stipple::renderer::pdf
