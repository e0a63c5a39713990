#include "png.hpp"

#include <tbb/concurrent_queue.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <vector>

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

void write(const std::filesystem::path& file, const Header& header, const BandFunction& band) {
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
  for (const auto& [key, value] : header.text)
    out.chunk("tEXt", key + std::string(1, '\0') + value);

  // The zlib stream, a band an IDAT chunk: its header (deflate, 32 kB window, level 1 or
  // less: 0x78 0x01) before the first band's raw deflate, the Adler-32 of all the rows after
  // the last one's. Gray pages are runs of paper and ink that the run-length strategy finds as
  // well as level 1 does, in less time; colors repeat every 3 or 4 bytes, which only level 1
  // matches.
  const int strategy = header.channels == 1 ? Z_RLE : Z_DEFAULT_STRATEGY;
  const std::size_t row_bytes = std::size_t(header.width) * header.channels + 1;
  const int bands = (header.height + band_rows - 1) / band_rows;
  if (header.width <= 0 || bands <= 0) throw RenderError("cannot write an empty PNG");
  // A band's chunk data (uninitialized until written: a band of a poster is megabytes).
  struct Deflated {
    std::unique_ptr<unsigned char[]> data;
    std::size_t size = 0, capacity = 0;
    uLong adler = 1;
    std::size_t length = 0;  // of the rows
    bool last = false;       // the stream's last band
    void grow(std::size_t bytes) {
      auto more = std::make_unique_for_overwrite<unsigned char[]>(bytes);
      if (size) std::memcpy(more.get(), data.get(), size);
      data = std::move(more);
      capacity = bytes;
    }
  };
  // Each thread's rows and compressor, kept from band to band.
  struct Scratch {
    std::vector<unsigned char> rows;
    z_stream z{};
    bool started = false;
    ~Scratch() {
      if (started) deflateEnd(&z);
    }
  };
  tbb::enumerable_thread_specific<Scratch> scratch;
  // The bands' buffers, reused: no more than the pipeline has bands in flight (a new buffer a
  // band would keep a freed one per band in a sanitizer's quarantine, and fault in new pages).
  std::mutex made_mutex;
  std::vector<std::unique_ptr<Deflated>> made;
  tbb::concurrent_queue<Deflated*> spare;
  const auto take_buffer = [&]() -> Deflated* {
    Deflated* d = nullptr;
    if (spare.try_pop(d)) return d;
    const std::lock_guard<std::mutex> lock(made_mutex);
    return made.emplace_back(std::make_unique<Deflated>()).get();
  };
  const auto deflate_band = [&](int b) {
    Scratch& s = scratch.local();
    const int first = b * band_rows, rows = std::min(band_rows, header.height - first);
    const std::size_t raw = row_bytes * std::size_t(rows);
    s.rows.resize(raw);
    // Isolated: while `band` waits for work of its own, this thread takes no other band,
    // which would reuse its scratch.
    tbb::this_task_arena::isolate([&] { band(first, rows, s.rows.data() + 1, row_bytes); });
    for (int y = 0; y < rows; ++y) s.rows[row_bytes * std::size_t(y)] = 0;  // filter: none
    if (!s.started) {
      if (deflateInit2(&s.z, 1, Z_DEFLATED, -15, 8, strategy) != Z_OK)
        throw RenderError("cannot start the PNG compressor");
      s.started = true;
    } else if (deflateReset(&s.z) != Z_OK) {
      throw RenderError("cannot start the PNG compressor");
    }
    Deflated* const d = take_buffer();
    const bool last = b + 1 == bands;
    // Room for the stream's header and trailer, and the flush's empty block.
    d->size = 0;
    const std::size_t bound = std::size_t(deflateBound(&s.z, uLong(raw))) + 16;
    if (d->capacity < bound) d->grow(bound);
    if (b == 0) {
      d->data[0] = 0x78;
      d->data[1] = 0x01;
      d->size = 2;
    }
    s.z.next_in = s.rows.data();
    s.z.avail_in = uInt(raw);
    while (true) {
      s.z.next_out = d->data.get() + d->size;
      s.z.avail_out = uInt(d->capacity - 4 - d->size);  // 4: the trailer's room
      const int status = deflate(&s.z, last ? Z_FINISH : Z_SYNC_FLUSH);
      if (status == Z_STREAM_ERROR) throw RenderError("PNG compression failed");
      d->size = d->capacity - 4 - s.z.avail_out;
      if (last ? status == Z_STREAM_END : s.z.avail_in == 0 && s.z.avail_out != 0) break;
      d->grow(2 * d->capacity);  // out of room
    }
    d->adler = adler32_z(adler32(0, nullptr, 0), s.rows.data(), raw);
    d->length = raw;
    d->last = last;
    return d;
  };
  uLong adler = adler32(0, nullptr, 0);
  int next = 0;
  const std::size_t tokens = 2 * std::size_t(std::max(1, tbb::this_task_arena::max_concurrency()));
  tbb::parallel_pipeline(
      tokens,
      tbb::make_filter<void, int>(tbb::filter_mode::serial_in_order,
                                  [&](tbb::flow_control& fc) {
                                    if (next == bands) {
                                      fc.stop();
                                      return 0;
                                    }
                                    return next++;
                                  }) &
          tbb::make_filter<int, Deflated*>(tbb::filter_mode::parallel, deflate_band) &
          tbb::make_filter<Deflated*, void>(tbb::filter_mode::serial_in_order, [&](Deflated* d) {
            adler = adler32_combine(adler, d->adler, z_off_t(d->length));
            if (d->last) {  // the trailer, big-endian, in the room kept for it
              for (int shift = 24; shift >= 0; shift -= 8)
                d->data[d->size++] = static_cast<unsigned char>(adler >> shift);
            }
            out.chunk("IDAT", d->data.get(), d->size);
            spare.push(d);
          }));
  out.chunk("IEND", nullptr, 0);
  out.close();
}

}  // namespace stipple::renderer::png
