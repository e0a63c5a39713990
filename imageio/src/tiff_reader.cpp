#include "tiff_reader.hpp"

#include <tiffio.h>

#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <vector>

#include "exif.hpp"

namespace stipple::imageio {
namespace {

// Keeps the first error of a file: later ones tend to be its consequences.
int on_error(TIFF*, void* user_data, const char* module, const char* format, va_list args) {
  auto* message = static_cast<std::string*>(user_data);
  if (message && message->empty()) {
    char text[512];
    std::vsnprintf(text, sizeof text, format, args);
    std::string line = text;
    for (char& c : line) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    *message = line;
  }
  return 1;  // handled: libtiff's default handler would print it
}

// Unknown tags and the like: OpenImageIO ignores them too.
int on_warning(TIFF*, void*, const char*, const char*, va_list) {
  return 1;
}

class TiffReader final : public ImageReader {
 public:
  TiffReader() = default;
  TiffReader(const TiffReader&) = delete;
  TiffReader& operator=(const TiffReader&) = delete;
  ~TiffReader() override {
    if (tif_) TIFFClose(tif_);
  }

  /// False with message() set for a damaged file; true with left_to_oiio() for files this
  /// reader does not take on.
  bool open(const std::filesystem::path& path) {
    TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
    if (!options) return error_ = "out of memory", false;
    TIFFOpenOptionsSetErrorHandlerExtR(options, on_error, &error_);
    TIFFOpenOptionsSetWarningHandlerExtR(options, on_warning, nullptr);
    // "m": read() rather than mmap(), as OpenImageIO opens it.
    tif_ = TIFFOpenExt(path.c_str(), "rm", options);
    TIFFOpenOptionsFree(options);
    if (!tif_) {
      if (error_.empty()) error_ = "not a readable TIFF file";
      return false;
    }
    return read_header();
  }

  bool left_to_oiio() const { return left_to_oiio_; }
  const std::string& message() const { return error_; }
  const ImageHeader& header() const override { return header_; }

  bool read_rows(int y0, int y1, float* out) override {
    if (y0 < 0 || y1 > header_.height || y0 > y1) return error_ = "rows out of range", false;
    const std::size_t n = std::size_t(header_.width) * header_.channels;
    if (header_.tiled) {
      if (whole_.empty() && !read_tiles()) return false;
      for (int y = y0; y < y1; ++y, out += n)
        convert(whole_.data() + std::size_t(y) * n * bytes_, n, out);
      return true;
    }
    if (y0 < next_row_) return error_ = "rows asked for out of order", false;
    std::vector<unsigned char> row(std::size_t(TIFFScanlineSize64(tif_)));
    if (row.size() < n * bytes_) return error_ = "TIFF rows shorter than their pixels", false;
    for (; next_row_ < y1; ++next_row_) {
      if (TIFFReadScanline(tif_, row.data(), std::uint32_t(next_row_), 0) < 0) return fail();
      if (next_row_ >= y0) {
        convert(row.data(), n, out);
        out += n;
      }
    }
    return true;
  }

  bool read_all(float* out) override { return read_rows(0, header_.height, out); }

  std::string error() override { return error_; }

 private:
  bool fail() {
    if (error_.empty()) error_ = "truncated or corrupt TIFF data";
    return false;
  }

  bool read_header() {
    std::uint32_t width = 0, height = 0, depth = 1;
    std::uint16_t channels = 1, bits = 1, format = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG;
    TIFFGetField(tif_, TIFFTAG_IMAGEWIDTH, &width);
    TIFFGetField(tif_, TIFFTAG_IMAGELENGTH, &height);
    TIFFGetFieldDefaulted(tif_, TIFFTAG_IMAGEDEPTH, &depth);
    TIFFGetFieldDefaulted(tif_, TIFFTAG_SAMPLESPERPIXEL, &channels);
    TIFFGetFieldDefaulted(tif_, TIFFTAG_BITSPERSAMPLE, &bits);
    TIFFGetFieldDefaulted(tif_, TIFFTAG_SAMPLEFORMAT, &format);
    TIFFGetFieldDefaulted(tif_, TIFFTAG_PLANARCONFIG, &planar);
    // OpenImageIO's default when the tag is missing.
    std::uint16_t photometric = channels == 1 ? PHOTOMETRIC_MINISBLACK : PHOTOMETRIC_RGB;
    TIFFGetField(tif_, TIFFTAG_PHOTOMETRIC, &photometric);
    const int color_channels = photometric == PHOTOMETRIC_RGB ? 3 : 1;
    if ((bits != 8 && bits != 16) || format != SAMPLEFORMAT_UINT || depth != 1 ||
        (photometric != PHOTOMETRIC_MINISBLACK && photometric != PHOTOMETRIC_RGB) ||
        channels < color_channels || (planar != PLANARCONFIG_CONTIG && channels > 1)) {
      return left_to_oiio_ = true, true;
    }
    bytes_ = bits / 8;
    header_.width = int(width);
    header_.height = int(height);
    header_.channels = channels;
    header_.format = "tiff";
    header_.tiled = TIFFIsTiled(tif_) != 0;

    // Alpha as OpenImageIO 2.4 names it: channel 3 by default when there are four or more,
    // then the ExtraSamples tag decides; an image of 2 or 4 channels without a named alpha has
    // its last one taken as alpha (see oiio_backend.cpp).
    int alpha = channels >= 4 ? 3 : -1;
    bool unassociated = false;
    std::uint16_t extras = 0;
    std::uint16_t* info = nullptr;
    if (TIFFGetField(tif_, TIFFTAG_EXTRASAMPLES, &extras, &info) && info) {
      for (int k = 0, c = color_channels; k < extras && c < channels; ++k, ++c) {
        if (info[k] == EXTRASAMPLE_ASSOCALPHA) {
          alpha = c;
        } else if (info[k] == EXTRASAMPLE_UNASSALPHA) {
          alpha = c;
          unassociated = true;
        } else if (alpha == c) {
          alpha = -1;
        }
      }
    }
    if (alpha < 0 && (channels == 2 || channels == 4)) alpha = channels - 1;
    header_.alpha = alpha;
    header_.straight_alpha = unassociated;

    std::uint16_t orientation = 1;
    if (TIFFGetField(tif_, TIFFTAG_ORIENTATION, &orientation)) header_.orientation = orientation;
    std::uint32_t xmp_size = 0;
    const char* xmp = nullptr;
    if (TIFFGetField(tif_, TIFFTAG_XMLPACKET, &xmp_size, &xmp) && xmp && xmp_size) {
      if (auto o = xmp_orientation(std::string_view(xmp, xmp_size))) header_.orientation = *o;
    }
    return true;
  }

  // The whole image of a tiled file, samples as stored.
  bool read_tiles() {
    std::uint32_t tw = 0, th = 0;
    TIFFGetField(tif_, TIFFTAG_TILEWIDTH, &tw);
    TIFFGetField(tif_, TIFFTAG_TILELENGTH, &th);
    const std::size_t w = std::size_t(header_.width), h = std::size_t(header_.height);
    const std::size_t pixel = std::size_t(header_.channels) * bytes_;
    const std::size_t tile_bytes = std::size_t(TIFFTileSize64(tif_));
    if (tw == 0 || th == 0 || tile_bytes < std::size_t(tw) * th * pixel) {
      return error_ = "TIFF tiles smaller than their pixels", false;
    }
    std::vector<unsigned char> tile(tile_bytes);
    whole_.assign(w * h * pixel, 0);
    for (std::size_t ty = 0; ty < h; ty += th) {
      for (std::size_t tx = 0; tx < w; tx += tw) {
        if (TIFFReadTile(tif_, tile.data(), std::uint32_t(tx), std::uint32_t(ty), 0, 0) < 0) {
          whole_.clear();
          return fail();
        }
        const std::size_t cols = std::min<std::size_t>(tw, w - tx);
        for (std::size_t y = ty; y < std::min<std::size_t>(h, ty + th); ++y) {
          std::memcpy(&whole_[(y * w + tx) * pixel], &tile[(y - ty) * tw * pixel], cols * pixel);
        }
      }
    }
    return true;
  }

  void convert(const unsigned char* in, std::size_t n, float* out) const {
    if (bytes_ == 2) {
      for (std::size_t k = 0; k < n; ++k) {
        std::uint16_t v;
        std::memcpy(&v, in + 2 * k, 2);  // libtiff gives native byte order
        out[k] = float(v) * (1.0f / 65535.0f);
      }
    } else {
      for (std::size_t k = 0; k < n; ++k) out[k] = float(in[k]) * (1.0f / 255.0f);
    }
  }

  TIFF* tif_ = nullptr;
  std::string error_;
  ImageHeader header_;
  std::size_t bytes_ = 1;
  bool left_to_oiio_ = false;
  int next_row_ = 0;
  std::vector<unsigned char> whole_;
};

}  // namespace

std::unique_ptr<ImageReader> open_tiff(const std::filesystem::path& path, std::string& error) {
  auto reader = std::make_unique<TiffReader>();
  if (!reader->open(path)) {
    error = reader->message().empty() ? "not a readable TIFF file" : reader->message();
    return nullptr;
  }
  if (reader->left_to_oiio()) return nullptr;
  return reader;
}

}  // namespace stipple::imageio
