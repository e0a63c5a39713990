#pragma once
// Test images written with the reference libraries themselves (libjpeg, libtiff, libwebp), in
// the variants the in-process readers must decode as OpenImageIO does.

#include <jpeglib.h>
#include <tiffio.h>
#include <webp/encode.h>
#include <webp/mux.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace stipple::imageio::test_encode {

/// Deterministic pixels with smooth gradients and noise, so that lossy codecs give varied
/// values. `max` is the largest sample (255 or 65535).
inline std::vector<std::uint32_t> test_samples(int width, int height, int channels,
                                               std::uint32_t max) {
  std::vector<std::uint32_t> v(std::size_t(width) * height * channels);
  unsigned seed = 12345;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < channels; ++c) {
        seed = seed * 1103515245u + 12345u;
        const double smooth = double((x * (c + 1) + y * (3 - c % 3)) % 97) / 96.0;
        const double noise = double(seed >> 16 & 255) / 255.0;
        v[(std::size_t(y) * width + x) * channels + c] =
            std::uint32_t((0.8 * smooth + 0.2 * noise) * max + 0.5);
      }
    }
  }
  return v;
}

/// An EXIF block ("Exif\0\0" and a TIFF header) with one IFD holding Orientation.
inline std::string exif_block(int orientation, bool big_endian = false, bool prefix = true) {
  std::string b = prefix ? std::string("Exif\0\0", 6) : std::string();
  auto u16 = [&](unsigned v) {
    if (big_endian) {
      b += char(v >> 8), b += char(v & 255);
    } else {
      b += char(v & 255), b += char(v >> 8);
    }
  };
  auto u32 = [&](std::uint32_t v) {
    if (big_endian) {
      u16(v >> 16), u16(v & 0xffff);
    } else {
      u16(v & 0xffff), u16(v >> 16);
    }
  };
  b += big_endian ? "MM" : "II";
  u16(42);
  u32(8);
  u16(1);       // one entry
  u16(0x0112);  // Orientation
  u16(3);       // SHORT
  u32(1);
  u16(unsigned(orientation));
  u16(0);
  u32(0);  // no next IFD
  return b;
}

inline std::string xmp_packet(int orientation, bool element) {
  const std::string o = std::to_string(orientation);
  return std::string(
             "<?xpacket begin=\"\xEF\xBB\xBF\" id=\"W5M0MpCehiHzreSzNTczkc9d\"?>\n"
             "<x:xmpmeta xmlns:x=\"adobe:ns:meta/\">\n"
             " <rdf:RDF xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\">\n"
             "  <rdf:Description rdf:about=\"\" xmlns:tiff=\"http://ns.adobe.com/tiff/1.0/\"") +
         (element ? ">\n   <tiff:Orientation>" + o + "</tiff:Orientation>\n  </rdf:Description>\n"
                  : "\n   tiff:Orientation=\"" + o + "\"/>\n") +
         " </rdf:RDF>\n</x:xmpmeta>\n<?xpacket end=\"w\"?>";
}

struct JpegSpec {
  int width = 37, height = 23;
  J_COLOR_SPACE input = JCS_RGB;     // JCS_GRAYSCALE, JCS_RGB or JCS_CMYK
  J_COLOR_SPACE stored = JCS_YCbCr;  // as stored in the file: JCS_YCbCr, JCS_RGB, JCS_YCCK, ...
  bool progressive = false;
  int quality = 85;
  int h_sampling = 2, v_sampling = 2;  // of the first component
  std::string exif;                    // an APP1 block, or empty
  std::string xmp;                     // an XMP packet for APP1, or empty
};

inline bool write_jpeg(const std::filesystem::path& path, const JpegSpec& spec) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  jpeg_compress_struct cinfo;
  jpeg_error_mgr jerr;
  cinfo.err = jpeg_std_error(&jerr);
  jpeg_create_compress(&cinfo);
  jpeg_stdio_dest(&cinfo, f);
  const int nc = spec.input == JCS_GRAYSCALE ? 1 : spec.input == JCS_CMYK ? 4 : 3;
  cinfo.image_width = JDIMENSION(spec.width);
  cinfo.image_height = JDIMENSION(spec.height);
  cinfo.input_components = nc;
  cinfo.in_color_space = spec.input;
  jpeg_set_defaults(&cinfo);
  jpeg_set_colorspace(&cinfo, spec.stored);
  jpeg_set_quality(&cinfo, spec.quality, TRUE);
  cinfo.comp_info[0].h_samp_factor = spec.h_sampling;
  cinfo.comp_info[0].v_samp_factor = spec.v_sampling;
  if (spec.progressive) jpeg_simple_progression(&cinfo);
  jpeg_start_compress(&cinfo, TRUE);
  if (!spec.exif.empty()) {
    jpeg_write_marker(&cinfo, JPEG_APP0 + 1, reinterpret_cast<const JOCTET*>(spec.exif.data()),
                      unsigned(spec.exif.size()));
  }
  if (!spec.xmp.empty()) {
    const std::string app1 = std::string("http://ns.adobe.com/xap/1.0/\0", 29) + spec.xmp;
    jpeg_write_marker(&cinfo, JPEG_APP0 + 1, reinterpret_cast<const JOCTET*>(app1.data()),
                      unsigned(app1.size()));
  }
  const auto samples = test_samples(spec.width, spec.height, nc, 255);
  std::vector<JSAMPLE> row(std::size_t(spec.width) * nc);
  for (int y = 0; y < spec.height; ++y) {
    for (std::size_t k = 0; k < row.size(); ++k) row[k] = JSAMPLE(samples[y * row.size() + k]);
    JSAMPROW rows[1] = {row.data()};
    jpeg_write_scanlines(&cinfo, rows, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  return std::fclose(f) == 0;
}

struct TiffSpec {
  int width = 21, height = 13;
  int channels = 3;
  int bits = 8;
  int photometric = PHOTOMETRIC_RGB;
  std::vector<std::uint16_t> extra_samples;  // ExtraSamples values, or empty for no tag
  int compression = COMPRESSION_NONE;
  int planar = PLANARCONFIG_CONTIG;
  int tile = 0;  // tile side (a multiple of 16), or 0 for strips
  int rows_per_strip = 4;
  int orientation = 0;  // 0: no tag
  std::string xmp;      // an XMP packet, or empty
  bool big_endian = false;
};

inline bool write_tiff(const std::filesystem::path& path, const TiffSpec& spec) {
  TIFF* tif = TIFFOpen(path.c_str(), spec.big_endian ? "wb" : "wl");
  if (!tif) return false;
  TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, std::uint32_t(spec.width));
  TIFFSetField(tif, TIFFTAG_IMAGELENGTH, std::uint32_t(spec.height));
  TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, std::uint16_t(spec.channels));
  TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, std::uint16_t(spec.bits));
  TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, std::uint16_t(spec.photometric));
  TIFFSetField(tif, TIFFTAG_PLANARCONFIG, std::uint16_t(spec.planar));
  TIFFSetField(tif, TIFFTAG_COMPRESSION, std::uint16_t(spec.compression));
  if (!spec.extra_samples.empty()) {
    TIFFSetField(tif, TIFFTAG_EXTRASAMPLES, std::uint16_t(spec.extra_samples.size()),
                 spec.extra_samples.data());
  }
  if (spec.orientation) TIFFSetField(tif, TIFFTAG_ORIENTATION, std::uint16_t(spec.orientation));
  if (!spec.xmp.empty()) {
    TIFFSetField(tif, TIFFTAG_XMLPACKET, std::uint32_t(spec.xmp.size()), spec.xmp.data());
  }
  const int bytes = spec.bits / 8;
  const std::uint32_t max = spec.bits == 16 ? 65535 : 255;
  const auto samples = test_samples(spec.width, spec.height, spec.channels, max);
  auto store = [&](std::vector<unsigned char>& to, std::size_t at, std::uint32_t v) {
    if (bytes == 2) {
      const std::uint16_t s = std::uint16_t(v);
      std::memcpy(&to[2 * at], &s, 2);  // libtiff swaps native samples for a big-endian file
    } else {
      to[at] = static_cast<unsigned char>(v);
    }
  };
  const bool separate = spec.planar == PLANARCONFIG_SEPARATE;
  const int planes = separate ? spec.channels : 1;
  const int per_pixel = separate ? 1 : spec.channels;
  bool ok = true;
  if (spec.tile) {
    TIFFSetField(tif, TIFFTAG_TILEWIDTH, std::uint32_t(spec.tile));
    TIFFSetField(tif, TIFFTAG_TILELENGTH, std::uint32_t(spec.tile));
    std::vector<unsigned char> tile(std::size_t(spec.tile) * spec.tile * per_pixel * bytes);
    for (int p = 0; p < planes; ++p) {
      for (int ty = 0; ty < spec.height; ty += spec.tile) {
        for (int tx = 0; tx < spec.width; tx += spec.tile) {
          std::fill(tile.begin(), tile.end(), 0);
          for (int y = 0; y < spec.tile && ty + y < spec.height; ++y) {
            for (int x = 0; x < spec.tile && tx + x < spec.width; ++x) {
              for (int c = 0; c < per_pixel; ++c) {
                const std::size_t from =
                    (std::size_t(ty + y) * spec.width + tx + x) * spec.channels +
                    (separate ? p : c);
                store(tile, (std::size_t(y) * spec.tile + x) * per_pixel + c, samples[from]);
              }
            }
          }
          ok = ok && TIFFWriteTile(tif, tile.data(), std::uint32_t(tx), std::uint32_t(ty), 0,
                                   std::uint16_t(p)) >= 0;
        }
      }
    }
  } else {
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, std::uint32_t(spec.rows_per_strip));
    std::vector<unsigned char> row(std::size_t(spec.width) * per_pixel * bytes);
    for (int p = 0; p < planes; ++p) {
      for (int y = 0; y < spec.height; ++y) {
        for (int x = 0; x < spec.width; ++x) {
          for (int c = 0; c < per_pixel; ++c) {
            const std::size_t from =
                (std::size_t(y) * spec.width + x) * spec.channels + (separate ? p : c);
            store(row, std::size_t(x) * per_pixel + c, samples[from]);
          }
        }
        ok = ok && TIFFWriteScanline(tif, row.data(), std::uint32_t(y), std::uint16_t(p)) >= 0;
      }
    }
  }
  TIFFClose(tif);
  return ok;
}

struct WebpSpec {
  int width = 29, height = 17;
  bool alpha = false;
  bool lossless = false;
  std::string exif;  // an EXIF chunk's payload, or empty
  /// Every (colour, alpha) pair of 8-bit values, 256 x 256 pixels: for the premultiplication.
  bool every_pair = false;
};

inline bool write_webp(const std::filesystem::path& path, const WebpSpec& spec) {
  const int nc = spec.alpha ? 4 : 3;
  int w = spec.width, h = spec.height;
  std::vector<std::uint8_t> px;
  if (spec.every_pair) {
    w = h = 256;
    px.resize(std::size_t(w) * h * 4);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        std::uint8_t* p = &px[(std::size_t(y) * w + x) * 4];
        p[0] = p[1] = p[2] = std::uint8_t(x);
        p[3] = std::uint8_t(y);
      }
    }
  } else {
    const auto samples = test_samples(w, h, nc, 255);
    px.assign(samples.begin(), samples.end());
  }
  std::uint8_t* out = nullptr;
  std::size_t size = 0;
  const int stride = w * nc;
  if (spec.lossless || spec.every_pair) {
    size = nc == 4 ? WebPEncodeLosslessRGBA(px.data(), w, h, stride, &out)
                   : WebPEncodeLosslessRGB(px.data(), w, h, stride, &out);
  } else {
    size = nc == 4 ? WebPEncodeRGBA(px.data(), w, h, stride, 80, &out)
                   : WebPEncodeRGB(px.data(), w, h, stride, 80, &out);
  }
  if (!size) return false;
  WebPData assembled{out, size};
  WebPMux* mux = nullptr;
  if (!spec.exif.empty()) {
    mux = WebPMuxNew();
    const WebPData image{out, size};
    const WebPData exif{reinterpret_cast<const std::uint8_t*>(spec.exif.data()), spec.exif.size()};
    WebPDataInit(&assembled);
    if (WebPMuxSetImage(mux, &image, 1) != WEBP_MUX_OK ||
        WebPMuxSetChunk(mux, "EXIF", &exif, 1) != WEBP_MUX_OK ||
        WebPMuxAssemble(mux, &assembled) != WEBP_MUX_OK) {
      WebPMuxDelete(mux);
      WebPFree(out);
      return false;
    }
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  const bool ok = f && std::fwrite(assembled.bytes, 1, assembled.size, f) == assembled.size;
  if (f) std::fclose(f);
  if (mux) {
    WebPDataClear(&assembled);
    WebPMuxDelete(mux);
  }
  WebPFree(out);
  return ok;
}

}  // namespace stipple::imageio::test_encode
