// The OpenImageIO plugin: reading every format it knows, writing the rasters the renderer
// does not encode itself. Built as a MODULE and loaded by image_io.cpp on first use.

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>

#include "backend.hpp"

namespace stipple::imageio {
namespace {

namespace OIIO = OIIO_NAMESPACE;

std::string first_line(std::string s) {
  return s.substr(0, s.find('\n'));
}

bool declares_linear(const OIIO::ImageSpec& spec, const std::string& format) {
  std::string cs = spec.get_string_attribute("oiio:ColorSpace");
  std::transform(cs.begin(), cs.end(), cs.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (cs.find("linear") != std::string::npos || cs == "scene_linear") return true;
  if (cs.empty()) return format == "openexr" || format == "hdr";
  return false;
}

class OiioReader final : public ImageReader {
 public:
  explicit OiioReader(std::unique_ptr<OIIO::ImageInput> in) : in_(std::move(in)) {
    const OIIO::ImageSpec& spec = in_->spec();
    header_.width = spec.width;
    header_.height = spec.height;
    header_.depth = spec.depth;
    header_.channels = spec.nchannels;
    header_.format = in_->format_name();
    const int nc = spec.nchannels;
    header_.alpha = spec.alpha_channel;
    if (header_.alpha < 0 && (nc == 2 || nc == 4)) header_.alpha = nc - 1;  // unnamed alpha
    const std::string& f = header_.format;
    header_.straight_alpha = spec.get_int_attribute("oiio:UnassociatedAlpha", 0) != 0 ||
                             f == "png" || f == "webp" || f == "bmp" || f == "targa" || f == "gif";
    header_.linear = declares_linear(spec, f);
    header_.tiled = spec.tile_width > 0;
    header_.orientation = spec.get_int_attribute("Orientation", 1);
  }
  ~OiioReader() override { in_->close(); }

  const ImageHeader& header() const override { return header_; }
  bool read_rows(int y0, int y1, float* out) override {
    return in_->read_scanlines(0, 0, y0, y1, 0, 0, header_.channels, OIIO::TypeDesc::FLOAT, out) &&
           !in_->has_error();
  }
  bool read_all(float* out) override {
    return in_->read_image(0, 0, 0, header_.channels, OIIO::TypeDesc::FLOAT, out) &&
           !in_->has_error();
  }
  std::string error() override { return first_line(in_->geterror()); }

 private:
  std::unique_ptr<OIIO::ImageInput> in_;
  ImageHeader header_;
};

class OiioBackend final : public Backend {
 public:
  std::unique_ptr<ImageReader> open(const std::filesystem::path& path,
                                    std::string& error) override {
    // Straight alpha where the format has it, so that compositing happens in linear light
    // in the caller rather than in OpenImageIO's encoded values.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path.string(), &config);
    if (!in) {
      std::string why = OIIO::geterror();
      if (why.empty() || why.find('\n') != std::string::npos) {
        why = "not an image OpenImageIO reads";
      }
      // OpenImageIO repeats the file name; keep the message one line and ours.
      if (why.rfind(path.string() + ": ", 0) == 0) why = why.substr(path.string().size() + 2);
      if (why.find("not a") == std::string::npos && why.find("format") != std::string::npos) {
        why = "not an image OpenImageIO reads (" + why + ")";
      }
      error = first_line(why);
      return nullptr;
    }
    return std::make_unique<OiioReader>(std::move(in));
  }

  bool write(const std::filesystem::path& path, const RasterFile& raster,
             std::string& error) override {
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out) {
      error = "no writer for " + path.extension().string();
      return false;
    }
    if (raster.alpha_last && !out->supports("alpha")) {
      error = path.extension().string() + " has no alpha channel for a transparent paper";
      return false;
    }
    OIIO::ImageSpec spec(raster.width, raster.height, raster.channels, OIIO::TypeDesc::UINT8);
    if (raster.alpha_last) spec.alpha_channel = raster.channels - 1;
    for (const auto& [key, value] : raster.attributes) spec.attribute(key, value);
    spec.attribute("XResolution", float(raster.dpi));
    spec.attribute("YResolution", float(raster.dpi));
    spec.attribute("ResolutionUnit", "in");
    spec.attribute("oiio:ColorSpace", "sRGB");
    spec.attribute("Software", "stipple");
    spec.attribute("Compression", "zip");
    // TIFF writers stamp the time of writing unless given one: a fixed one keeps the same
    // render byte-identical from one run to the next.
    spec.attribute("DateTime", "1970:01:01 00:00:00");
    if (!out->open(path.string(), spec) ||
        !out->write_image(OIIO::TypeDesc::UINT8, raster.pixels) || !out->close()) {
      error = first_line(out->geterror());
      if (error.empty()) error = "write failed";
      return false;
    }
    return true;
  }
};

}  // namespace
}  // namespace stipple::imageio

extern "C" __attribute__((visibility("default"))) stipple::imageio::Backend*
stipple_oiio_backend() {
  static stipple::imageio::OiioBackend backend;
  return &backend;
}
