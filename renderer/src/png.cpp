#include "png.hpp"

#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>

#include "stipple/renderer/drawing.hpp"

namespace stipple::renderer::png {

namespace {

class ChunkFile {
 public:
  explicit ChunkFile(const std::filesystem::path& file)
      : f_(std::fopen(file.c_str(), "wb"), std::fclose) {
    if (!f_) throw RenderError("cannot open for writing");
  }

  void raw(const void* data, std::size_t size) {
    if (size && std::fwrite(data, 1, size, f_.get()) != size)
      throw RenderError("write failed (disk full?)");
  }

  void chunk(const char type[4], const unsigned char* data, std::size_t size) {
    unsigned char head[8];
    put32(head, std::uint32_t(size));
    for (int i = 0; i < 4; ++i) head[4 + i] = static_cast<unsigned char>(type[i]);
    raw(head, 8);
    raw(data, size);
    uLong crc = crc32(0, head + 4, 4);
    if (size) crc = crc32_z(crc, data, size);  // (a null buffer would restart the CRC)
    unsigned char tail[4];
    put32(tail, std::uint32_t(crc));
    raw(tail, 4);
  }
  void chunk(const char type[4], const std::string& data) {
    chunk(type, reinterpret_cast<const unsigned char*>(data.data()), data.size());
  }

  void close() {
    if (std::fflush(f_.get()) != 0 || std::ferror(f_.get())) throw RenderError("write failed");
    if (std::fclose(f_.release()) != 0) throw RenderError("write failed");
  }

  static void put32(unsigned char* p, std::uint32_t v) {
    p[0] = static_cast<unsigned char>(v >> 24);
    p[1] = static_cast<unsigned char>(v >> 16);
    p[2] = static_cast<unsigned char>(v >> 8);
    p[3] = static_cast<unsigned char>(v);
  }

 private:
  std::unique_ptr<std::FILE, decltype(&std::fclose)> f_;
};

std::string be32(std::uint32_t v) {
  unsigned char b[4];
  ChunkFile::put32(b, v);
  return std::string(reinterpret_cast<char*>(b), 4);
}

}  // namespace

void write(const std::filesystem::path& file, const Header& header,
           const std::function<void(int y, unsigned char* out)>& row) {
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  static constexpr unsigned char kColorType[5] = {0, 0, 4, 2, 6};
  ChunkFile out(file);
  out.raw(kSignature, 8);
  out.chunk("IHDR", be32(std::uint32_t(header.width)) + be32(std::uint32_t(header.height)) +
                        std::string{8, char(kColorType[header.channels]), 0, 0, 0});
  // sRGB, with the gAMA and cHRM that the PNG specification pairs with it.
  out.chunk("gAMA", be32(45455));
  out.chunk("sRGB", std::string(1, '\x03'));
  std::string chrm;
  for (const std::uint32_t v : {31270u, 32900u, 64000u, 33000u, 30000u, 60000u, 15000u, 6000u})
    chrm += be32(v);
  out.chunk("cHRM", chrm);
  const auto per_meter = std::uint32_t(std::lround(header.dpi / 0.0254));
  out.chunk("pHYs", be32(per_meter) + be32(per_meter) + std::string(1, '\x01'));
  for (const auto& [key, value] : header.text) out.chunk("tEXt", key + std::string(1, '\0') + value);

  z_stream z{};
  // Gray pages are runs of paper and ink that the run-length strategy finds as well as level 1
  // does, in less time; colors repeat every 3 or 4 bytes, which only level 1 matches.
  const int strategy = header.channels == 1 ? Z_RLE : Z_DEFAULT_STRATEGY;
  if (deflateInit2(&z, 1, Z_DEFLATED, 15, 8, strategy) != Z_OK)
    throw RenderError("cannot start the PNG compressor");
  const std::unique_ptr<z_stream, int (*)(z_stream*)> guard(&z, deflateEnd);
  const std::size_t row_bytes = std::size_t(header.width) * header.channels + 1;
  std::vector<unsigned char> line(row_bytes, 0);  // filter byte 0 (none), then the pixels
  std::vector<unsigned char> buffer(1 << 18);  // IDAT chunks of 256 kB
  z.next_out = buffer.data();
  z.avail_out = uInt(buffer.size());
  const auto deflate_some = [&](int flush) {
    const int status = deflate(&z, flush);
    if (status == Z_STREAM_ERROR) throw RenderError("PNG compression failed");
    if (z.avail_out == 0 || status == Z_STREAM_END) {
      out.chunk("IDAT", buffer.data(), buffer.size() - z.avail_out);
      z.next_out = buffer.data();
      z.avail_out = uInt(buffer.size());
    }
    return status;
  };
  for (int y = 0; y < header.height; ++y) {
    row(y, line.data() + 1);
    z.next_in = line.data();
    z.avail_in = uInt(row_bytes);
    while (z.avail_in) deflate_some(Z_NO_FLUSH);
  }
  while (deflate_some(Z_FINISH) != Z_STREAM_END) {
  }
  out.chunk("IEND", nullptr, 0);
  out.close();
}

}  // namespace stipple::renderer::png
