#include "jpeg_reader.hpp"

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <vector>

// jpeglib.h needs FILE and size_t declared before it.
#include <jpeglib.h>

#include "exif.hpp"

namespace stipple::imageio {
namespace {

struct ErrorManager {
  jpeg_error_mgr pub;
  std::jmp_buf jump;
  std::string message;
};

void fail_with_message(j_common_ptr cinfo) {
  auto* errors = reinterpret_cast<ErrorManager*>(cinfo->err);
  char text[JMSG_LENGTH_MAX] = {};
  (*cinfo->err->format_message)(cinfo, text);
  errors->message = text;
  std::longjmp(errors->jump, 1);
}

// As OpenImageIO's reader: a warning (premature end of file, corrupt data) is an error, so a
// damaged file never gives a picture padded with grey.
void on_message(j_common_ptr cinfo, int level) {
  if (level < 0) fail_with_message(cinfo);
}

class JpegReader final : public ImageReader {
 public:
  JpegReader() {
    cinfo_.err = jpeg_std_error(&errors_.pub);
    errors_.pub.error_exit = fail_with_message;
    errors_.pub.emit_message = on_message;
  }
  ~JpegReader() override {
    if (created_) jpeg_destroy_decompress(&cinfo_);
    if (file_) std::fclose(file_);
  }
  JpegReader(const JpegReader&) = delete;
  JpegReader& operator=(const JpegReader&) = delete;

  /// False with message() set for a damaged file; true with left_to_oiio() for files this
  /// reader does not take on.
  bool open(const std::filesystem::path& path) {
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) {
      errors_.message = "cannot open";
      return false;
    }
    if (setjmp(errors_.jump)) return false;
    return read_header();
  }

  bool left_to_oiio() const { return left_to_oiio_; }
  const std::string& message() const { return errors_.message; }
  const ImageHeader& header() const override { return header_; }

  bool read_rows(int y0, int y1, float* out) override {
    if (y0 < next_row_ || y1 > header_.height || y0 > y1) {
      errors_.message = "rows asked for out of order";
      return false;
    }
    if (setjmp(errors_.jump)) return false;
    decode_rows(y0, y1, out);
    return true;
  }

  bool read_all(float* out) override { return read_rows(0, header_.height, out); }

  std::string error() override { return errors_.message; }

 private:
  // Outside the functions that call setjmp, so that no local is live across the longjmp.
  [[gnu::noinline]] bool read_header() {
    jpeg_create_decompress(&cinfo_);
    created_ = true;
    jpeg_stdio_src(&cinfo_, file_);
    jpeg_save_markers(&cinfo_, JPEG_APP0 + 1, 0xffff);  // EXIF and XMP
    if (jpeg_read_header(&cinfo_, FALSE) != JPEG_HEADER_OK) {
      errors_.message = "no image in the JPEG file";
      return false;
    }
    switch (cinfo_.jpeg_color_space) {
      case JCS_GRAYSCALE:
      case JCS_YCbCr:
      case JCS_RGB:
        break;
      case JCS_CMYK:
      case JCS_YCCK:
        cinfo_.out_color_space = JCS_CMYK;  // YCCK to CMYK in libjpeg, then C*K here
        cmyk_ = true;
        break;
      default:
        left_to_oiio_ = true;
        return true;
    }
    int orientation = 1;
    constexpr std::string_view exif = {"Exif\0\0", 6};
    constexpr std::string_view xmp = {"http://ns.adobe.com/xap/1.0/\0", 29};
    for (jpeg_saved_marker_ptr m = cinfo_.marker_list; m; m = m->next) {
      const std::string_view data(reinterpret_cast<const char*>(m->data), m->data_length);
      if (m->marker != JPEG_APP0 + 1) continue;
      if (data.substr(0, exif.size()) == exif) {
        if (auto o = exif_orientation(m->data + exif.size(), data.size() - exif.size())) {
          orientation = *o;
        }
      } else if (data.substr(0, xmp.size()) == xmp) {
        if (auto o = xmp_orientation(data.substr(xmp.size()))) orientation = *o;
      }
    }
    // The output size without the decoder's buffers, which start_decompress allocates (a
    // progressive file's whole coefficients): that waits for the first read, after the caller
    // has checked the size against its limits.
    jpeg_calc_output_dimensions(&cinfo_);
    header_.width = int(cinfo_.output_width);
    header_.height = int(cinfo_.output_height);
    header_.channels = cmyk_ ? 3 : cinfo_.output_components;
    header_.orientation = orientation;
    header_.format = "jpeg";
    row_.resize(std::size_t(cinfo_.output_width) * cinfo_.output_components);
    return true;
  }

  [[gnu::noinline]] void decode_rows(int y0, int y1, float* out) {
    const std::size_t w = std::size_t(header_.width);
    const std::size_t n = w * header_.channels;
    if (!started_) {
      jpeg_start_decompress(&cinfo_);
      started_ = true;
    }
    while (next_row_ < y0) read_row();
    for (int y = y0; y < y1; ++y, out += n) {
      read_row();
      if (cmyk_) {
        // OpenImageIO 2.4's conversion, operation for operation: the stored values are
        // inverted CMYK (Adobe's convention), so C*K is the red channel.
        for (std::size_t x = 0; x < w; ++x) {
          const unsigned char* p = &row_[4 * x];
          const float k = float(p[3]) * (1.0f / 255.0f);
          for (int c = 0; c < 3; ++c) {
            const float v = float(p[c]) * (1.0f / 255.0f) * k;
            const auto byte = (unsigned char)std::clamp(v * 255.0f + 0.5f, 0.0f, 255.0f);
            out[3 * x + c] = float(byte) * (1.0f / 255.0f);
          }
        }
      } else {
        for (std::size_t k = 0; k < n; ++k) out[k] = float(row_[k]) * (1.0f / 255.0f);
      }
    }
  }

  void read_row() {
    JSAMPROW rows[1] = {row_.data()};
    if (jpeg_read_scanlines(&cinfo_, rows, 1) != 1) {
      errors_.message = "no more rows in the JPEG data";
      std::longjmp(errors_.jump, 1);
    }
    ++next_row_;
  }

  std::FILE* file_ = nullptr;
  jpeg_decompress_struct cinfo_{};
  ErrorManager errors_{};
  bool created_ = false;
  bool cmyk_ = false;
  bool started_ = false;
  bool left_to_oiio_ = false;
  int next_row_ = 0;
  ImageHeader header_;
  std::vector<unsigned char> row_;
};

}  // namespace

std::unique_ptr<ImageReader> open_jpeg(const std::filesystem::path& path, std::string& error) {
  auto reader = std::make_unique<JpegReader>();
  if (!reader->open(path)) {
    error = reader->message().empty() ? "not a readable JPEG file" : reader->message();
    return nullptr;
  }
  if (reader->left_to_oiio()) return nullptr;
  return reader;
}

}  // namespace stipple::imageio
