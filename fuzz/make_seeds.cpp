// Writes the seed corpora of the fuzzers (fuzz/corpus/<format>/): small valid files in the
// variants the readers handle, made with the reference encoders (tests/imageio/encoders.hpp).
// Usage: make_seeds <corpus folder>

#include <png.h>

#include <filesystem>
#include <string>

#include "encoders.hpp"

namespace fs = std::filesystem;
using namespace stipple::imageio::test_encode;

namespace {

bool write_png(const fs::path& path, int color_type, int bits, bool interlaced) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, f);
  const int w = 9, h = 7;
  png_set_IHDR(png, info, w, h, bits, color_type,
               interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_color palette[4] = {{0, 0, 0}, {255, 0, 0}, {0, 255, 0}, {0, 0, 255}};
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_PLTE(png, info, palette, 4);
  png_write_info(png, info);
  const int channels = png_get_channels(png, info);
  const auto samples = test_samples(w, h, channels, bits == 16 ? 65535 : (1u << bits) - 1);
  std::vector<png_byte> row(png_get_rowbytes(png, info));
  for (int pass = 0; pass < (interlaced ? png_set_interlace_handling(png) : 1); ++pass) {
    for (int y = 0; y < h; ++y) {
      std::fill(row.begin(), row.end(), 0);
      for (int k = 0; k < w * channels; ++k) {
        const std::uint32_t v = samples[std::size_t(y) * w * channels + k] &
                                (color_type == PNG_COLOR_TYPE_PALETTE ? 3 : 0xffff);
        if (bits == 16) {
          row[2 * k] = png_byte(v >> 8), row[2 * k + 1] = png_byte(v);
        } else if (bits == 8) {
          row[k] = png_byte(v);
        } else {
          row[k * bits / 8] |= png_byte(v << (8 - bits - (k * bits) % 8));
        }
      }
      png_write_row(png, row.data());
    }
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::fclose(f) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds <corpus folder>\n");
    return 2;
  }
  const fs::path root = argv[1];
  for (const char* f : {"png", "jpeg", "tiff", "webp"}) fs::create_directories(root / f);
  bool ok = true;
  ok &= write_png(root / "png/rgb8.png", PNG_COLOR_TYPE_RGB, 8, false);
  ok &= write_png(root / "png/gray_alpha16.png", PNG_COLOR_TYPE_GRAY_ALPHA, 16, false);
  ok &= write_png(root / "png/palette2.png", PNG_COLOR_TYPE_PALETTE, 2, false);
  ok &= write_png(root / "png/rgba_interlaced.png", PNG_COLOR_TYPE_RGBA, 8, true);

  JpegSpec jpeg;
  jpeg.width = 17, jpeg.height = 11;
  ok &= write_jpeg(root / "jpeg/ycbcr420.jpg", jpeg);
  JpegSpec progressive = jpeg;
  progressive.progressive = true;
  progressive.exif = exif_block(6);
  ok &= write_jpeg(root / "jpeg/progressive_exif.jpg", progressive);
  JpegSpec gray = jpeg;
  gray.input = gray.stored = JCS_GRAYSCALE;
  gray.h_sampling = gray.v_sampling = 1;
  gray.xmp = xmp_packet(3, false);
  ok &= write_jpeg(root / "jpeg/gray_xmp.jpg", gray);
  JpegSpec cmyk = jpeg;
  cmyk.input = JCS_CMYK, cmyk.stored = JCS_YCCK;
  ok &= write_jpeg(root / "jpeg/ycck.jpg", cmyk);

  TiffSpec tiff;
  tiff.width = 13, tiff.height = 9;
  ok &= write_tiff(root / "tiff/rgb8.tif", tiff);
  TiffSpec lzw = tiff;
  lzw.bits = 16, lzw.channels = 4, lzw.compression = COMPRESSION_LZW;
  lzw.extra_samples = {EXTRASAMPLE_UNASSALPHA};
  lzw.orientation = 8;
  ok &= write_tiff(root / "tiff/rgba16_lzw.tif", lzw);
  TiffSpec tiled = tiff;
  tiled.tile = 16, tiled.channels = 1, tiled.photometric = PHOTOMETRIC_MINISBLACK;
  tiled.compression = COMPRESSION_ADOBE_DEFLATE;
  tiled.big_endian = true;
  ok &= write_tiff(root / "tiff/gray_tiled_deflate_be.tif", tiled);

  WebpSpec webp;
  webp.width = 15, webp.height = 10;
  ok &= write_webp(root / "webp/lossy.webp", webp);
  WebpSpec lossless = webp;
  lossless.lossless = true, lossless.alpha = true;
  ok &= write_webp(root / "webp/lossless_alpha.webp", lossless);
  WebpSpec exif = webp;
  exif.alpha = true, exif.exif = exif_block(5);
  ok &= write_webp(root / "webp/lossy_alpha_exif.webp", exif);
  if (!ok) std::fprintf(stderr, "make_seeds: could not write every seed\n");
  return ok ? 0 : 1;
}
