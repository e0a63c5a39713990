#include "png_reader.hpp"

#include <png.h>

#include <cmath>
#include <csetjmp>
#include <cstring>
#include <vector>

#include "exif.hpp"

namespace stipple::imageio {
namespace {

struct File {
  std::FILE* f = nullptr;
  ~File() {
    if (f) std::fclose(f);
  }
};

// libpng reports errors by longjmp; the message is kept for error().
struct ErrorState {
  std::string message;
};

void on_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<ErrorState*>(png_get_error_ptr(png));
  if (state) state->message = message;
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}  // OpenImageIO's reader is quiet too

class PngReader final : public ImageReader {
 public:
  ~PngReader() override {
    if (png_) png_destroy_read_struct(&png_, &info_, nullptr);
  }

  /// False with error_ set for a damaged file.
  bool open(const std::filesystem::path& path) {
    file_.f = std::fopen(path.c_str(), "rb");
    if (!file_.f) {
      error_.message = "cannot open";
      return false;
    }
    png_ = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error_, on_error, on_warning);
    if (!png_) return false;
    info_ = png_create_info_struct(png_);
    if (!info_) return false;
    if (setjmp(png_jmpbuf(png_))) return false;
    png_init_io(png_, file_.f);
    png_read_info(png_, info_);
    const int color = png_get_color_type(png_, info_);
    const int bits = png_get_bit_depth(png_, info_);
    // As OpenImageIO: the orientation of an eXIf chunk before the image data (a TIFF header
    // and IFDs, without the "Exif\0\0" of JPEG).
    png_uint_32 exif_size = 0;
    png_bytep exif = nullptr;
    if (png_get_eXIf_1(png_, info_, &exif_size, &exif) && exif) {
      if (auto o = exif_orientation(exif, exif_size)) header_.orientation = *o;
    }
    // An interlaced image is decoded whole on the first read (its passes cover every row).
    interlaced_ = png_get_interlace_type(png_, info_) != PNG_INTERLACE_NONE;
    if (interlaced_) png_set_interlace_handling(png_);
    // The transformations OpenImageIO's PNG reader asks for.
    if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png_);
    if (color == PNG_COLOR_TYPE_GRAY && bits < 8) png_set_expand_gray_1_2_4_to_8(png_);
    if (png_get_valid(png_, info_, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png_);
    if (bits == 16) png_set_swap(png_);  // little-endian 16-bit samples
    png_read_update_info(png_, info_);
    header_.width = int(png_get_image_width(png_, info_));
    header_.height = int(png_get_image_height(png_, info_));
    header_.channels = png_get_channels(png_, info_);
    sixteen_ = png_get_bit_depth(png_, info_) == 16;
    header_.alpha = (header_.channels == 2 || header_.channels == 4) ? header_.channels - 1 : -1;
    header_.straight_alpha = true;
    header_.format = "png";
    // As OpenImageIO: a gAMA of 1 (to the hundredth) declares linear values, unless an sRGB
    // chunk says otherwise.
    double gamma = 0;
    int intent = 0;
    if (png_get_gAMA(png_, info_, &gamma) && gamma > 0) {
      const float g = std::round(100.0f * float(1.0 / gamma)) / 100.0f;
      header_.linear = g == 1.0f;
    }
    if (png_get_sRGB(png_, info_, &intent)) header_.linear = false;
    row_.resize(png_get_rowbytes(png_, info_));
    return true;
  }

  std::string message() const { return error_.message; }

  const ImageHeader& header() const override { return header_; }

  bool read_rows(int y0, int y1, float* out) override {
    if (setjmp(png_jmpbuf(png_))) return false;
    decode_rows(y0, y1, out);
    return true;
  }

  bool read_all(float* out) override { return read_rows(0, header_.height, out); }

  std::string error() override { return error_.message; }

 private:
  // Outside the function that calls setjmp, so that no local is live across the longjmp.
  [[gnu::noinline]] void decode_rows(int y0, int y1, float* out) {
    const std::size_t n = std::size_t(header_.width) * header_.channels;
    if (interlaced_ && image_.empty()) {
      const std::size_t row_bytes = row_.size();
      image_.resize(row_bytes * std::size_t(header_.height));
      rows_.resize(std::size_t(header_.height));
      for (std::size_t y = 0; y < rows_.size(); ++y) rows_[y] = image_.data() + y * row_bytes;
      png_read_image(png_, rows_.data());
    }
    for (int y = y0; y < y1; ++y, out += n) {
      if (interlaced_) {
        std::memcpy(row_.data(), image_.data() + std::size_t(y) * row_.size(), row_.size());
      } else {
        png_read_row(png_, row_.data(), nullptr);
      }
      if (sixteen_) {
        for (std::size_t k = 0; k < n; ++k) {
          std::uint16_t v;
          std::memcpy(&v, &row_[2 * k], 2);
          out[k] = float(v) * (1.0f / 65535.0f);
        }
      } else {
        for (std::size_t k = 0; k < n; ++k) out[k] = float(row_[k]) * (1.0f / 255.0f);
      }
    }
  }

  File file_;
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
  ErrorState error_;
  ImageHeader header_;
  bool sixteen_ = false;
  bool interlaced_ = false;
  std::vector<unsigned char> row_;
  std::vector<unsigned char> image_;  // an interlaced image, decoded whole
  std::vector<png_bytep> rows_;       // into these rows (a member: png_read_image may longjmp)
};

}  // namespace

bool has_png_signature(const std::filesystem::path& path) {
  File file;
  file.f = std::fopen(path.c_str(), "rb");
  unsigned char sig[8];
  return file.f && std::fread(sig, 1, 8, file.f) == 8 && png_sig_cmp(sig, 0, 8) == 0;
}

std::unique_ptr<ImageReader> open_png(const std::filesystem::path& path, std::string& error) {
  auto reader = std::make_unique<PngReader>();
  if (!reader->open(path)) {
    error = reader->message().empty() ? "not a readable PNG file" : reader->message();
    return nullptr;
  }
  return reader;
}

}  // namespace stipple::imageio
