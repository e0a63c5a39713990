#include "exif.hpp"

#include <cctype>

namespace stipple::imageio {

std::optional<int> exif_orientation(const std::uint8_t* data, std::size_t size) {
  if (!data || size < 8) return std::nullopt;
  bool big_endian;
  if (data[0] == 'I' && data[1] == 'I' && data[2] == 42 && data[3] == 0) {
    big_endian = false;
  } else if (data[0] == 'M' && data[1] == 'M' && data[2] == 0 && data[3] == 42) {
    big_endian = true;
  } else {
    return std::nullopt;
  }
  auto u16 = [&](std::size_t at) {
    return big_endian ? unsigned(data[at] << 8 | data[at + 1])
                      : unsigned(data[at + 1] << 8 | data[at]);
  };
  auto u32 = [&](std::size_t at) {
    return big_endian ? std::uint32_t(u16(at)) << 16 | u16(at + 2)
                      : std::uint32_t(u16(at + 2)) << 16 | u16(at);
  };
  const std::uint32_t ifd = u32(4);
  if (ifd < 8 || std::size_t(ifd) + 2 > size) return std::nullopt;
  const unsigned entries = u16(ifd);
  for (unsigned k = 0; k < entries; ++k) {
    const std::size_t entry = std::size_t(ifd) + 2 + std::size_t(k) * 12;
    if (entry + 12 > size) break;
    if (u16(entry) != 0x0112) continue;
    const unsigned type = u16(entry + 2);
    if (u32(entry + 4) < 1) return std::nullopt;
    if (type == 3) return int(u16(entry + 8));               // SHORT, the type EXIF prescribes
    if (type == 4) return int(u32(entry + 8) & 0x7fffffff);  // LONG
    return std::nullopt;
  }
  return std::nullopt;
}

std::optional<int> xmp_orientation(std::string_view xmp) {
  constexpr std::string_view key = "tiff:Orientation";
  for (std::size_t at = xmp.find(key); at != std::string_view::npos; at = xmp.find(key, at + 1)) {
    std::size_t k = at + key.size();
    auto skip_space = [&] {
      while (k < xmp.size() && std::isspace(static_cast<unsigned char>(xmp[k]))) ++k;
    };
    skip_space();
    if (k >= xmp.size()) break;
    // Only the element form: OpenImageIO 2.4 reads XMP element text, and ignores the
    // attribute form (tiff:Orientation="6").
    if (xmp[k] != '>') continue;
    ++k;
    skip_space();
    int value = 0, digits = 0;
    while (k < xmp.size() && digits < 6 && std::isdigit(static_cast<unsigned char>(xmp[k]))) {
      value = value * 10 + (xmp[k++] - '0');
      ++digits;
    }
    if (digits > 0) return value;
  }
  return std::nullopt;
}

}  // namespace stipple::imageio
