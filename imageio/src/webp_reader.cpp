#include "webp_reader.hpp"

#include <webp/decode.h>
#include <webp/demux.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "exif.hpp"

namespace stipple::imageio {
namespace {

bool read_whole_file(const std::filesystem::path& path, std::vector<std::uint8_t>& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  std::uint8_t buffer[65536];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0)
    bytes.insert(bytes.end(), buffer, buffer + n);
  const bool ok = !std::ferror(f);
  std::fclose(f);
  return ok;
}

class WebpReader final : public ImageReader {
 public:
  WebpReader() = default;
  WebpReader(const WebpReader&) = delete;
  WebpReader& operator=(const WebpReader&) = delete;
  ~WebpReader() override {
    if (demux_) WebPDemuxDelete(demux_);
  }

  /// False with error_ set for a damaged file; true with left_to_oiio_ for files this reader
  /// does not take on. The pixels are decoded on the first read, after the caller has checked
  /// the size.
  bool open(const std::filesystem::path& path) {
    if (!read_whole_file(path, file_)) return error_ = "cannot read", false;
    const WebPData data{file_.data(), file_.size()};
    demux_ = WebPDemux(&data);
    if (!demux_) return error_ = "truncated or corrupt WebP file", false;
    return read_header();
  }

  bool left_to_oiio() const { return left_to_oiio_; }
  const std::string& message() const { return error_; }
  const ImageHeader& header() const override { return header_; }

  bool read_rows(int y0, int y1, float* out) override {
    if (pixels_.empty() && !decode()) return false;
    if (y0 < 0 || y1 > header_.height || y0 > y1) return error_ = "rows out of range", false;
    const std::size_t row = std::size_t(header_.width) * header_.channels;
    const std::uint8_t* in = pixels_.data() + std::size_t(y0) * row;
    const std::size_t n = std::size_t(y1 - y0) * row;
    for (std::size_t k = 0; k < n; ++k) out[k] = float(in[k]) * (1.0f / 255.0f);
    return true;
  }

  bool read_all(float* out) override { return read_rows(0, header_.height, out); }

  std::string error() override { return error_; }

 private:
  bool read_header() {
    WebPDemuxer* demux = demux_;
    const std::uint32_t flags = WebPDemuxGetI(demux, WEBP_FF_FORMAT_FLAGS);
    if (flags & ANIMATION_FLAG) return left_to_oiio_ = true, true;
    const int w = int(WebPDemuxGetI(demux, WEBP_FF_CANVAS_WIDTH));
    const int h = int(WebPDemuxGetI(demux, WEBP_FF_CANVAS_HEIGHT));
    const int nc = (flags & ALPHA_FLAG) ? 4 : 3;
    header_.width = w;
    header_.height = h;
    header_.channels = nc;
    header_.alpha = nc == 4 ? 3 : -1;
    header_.straight_alpha = true;  // what OpenImageIO's header says
    header_.format = "webp";
    WebPChunkIterator chunk;
    if ((flags & EXIF_FLAG) && WebPDemuxGetChunk(demux, "EXIF", 1, &chunk)) {
      if (chunk.chunk.size >= 6) {
        if (auto o = exif_orientation(chunk.chunk.bytes + 6, chunk.chunk.size - 6)) {
          header_.orientation = *o;
        }
      }
      WebPDemuxReleaseChunkIterator(&chunk);
    }
    return true;
  }

  bool decode() {
    const int w = header_.width, h = header_.height, nc = header_.channels;
    if (w <= 0 || h <= 0) return error_ = "WebP image without pixels", false;
    WebPIterator frame;
    if (!WebPDemuxGetFrame(demux_, 1, &frame)) return error_ = "WebP file without an image", false;
    const std::size_t stride = std::size_t(w) * nc;
    pixels_.assign(stride * h, 0);
    const std::size_t offset = (std::size_t(frame.y_offset) * w + frame.x_offset) * nc;
    std::uint8_t* ok = nullptr;
    if (offset < pixels_.size()) {
      ok = nc == 3
               ? WebPDecodeRGBInto(frame.fragment.bytes, frame.fragment.size,
                                   pixels_.data() + offset, pixels_.size() - offset, int(stride))
               : WebPDecodeRGBAInto(frame.fragment.bytes, frame.fragment.size,
                                    pixels_.data() + offset, pixels_.size() - offset, int(stride));
    }
    WebPDemuxReleaseIterator(&frame);
    if (!ok) return error_ = "truncated or corrupt WebP image data", false;
    if (nc == 4) premultiply();
    return true;
  }

  // OpenImageIO 2.4 premultiplies WebP colour in 8 bits, in float, rounding to nearest.
  void premultiply() {
    for (std::size_t p = 0; p + 4 <= pixels_.size(); p += 4) {
      const float a = float(pixels_[p + 3]) * (1.0f / 255.0f);
      for (int c = 0; c < 3; ++c) {
        const float v = float(pixels_[p + c]) * (1.0f / 255.0f) * a;
        pixels_[p + c] = std::uint8_t(std::clamp(v * 255.0f + 0.5f, 0.0f, 255.0f));
      }
    }
  }

  std::vector<std::uint8_t> file_;  // never resized while demux_ points into it
  WebPDemuxer* demux_ = nullptr;
  ImageHeader header_;
  std::vector<std::uint8_t> pixels_;
  std::string error_;
  bool left_to_oiio_ = false;
};

}  // namespace

std::unique_ptr<ImageReader> open_webp(const std::filesystem::path& path, std::string& error) {
  auto reader = std::make_unique<WebpReader>();
  if (!reader->open(path)) {
    error = reader->message().empty() ? "not a readable WebP file" : reader->message();
    return nullptr;
  }
  if (reader->left_to_oiio()) return nullptr;
  return reader;
}

}  // namespace stipple::imageio
