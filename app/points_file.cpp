#include "points_file.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <string_view>

#include "command.hpp"
#include "stipple/renderer/atomic_output.hpp"

namespace stipple::app {

namespace fs = std::filesystem;

void write_points_file(const fs::path& path, std::span<const Sample> samples,
                       std::span<const std::uint16_t> inks) {
  renderer::write_atomically(path, [&](const fs::path& temporary) {
    std::FILE* file = std::fopen(temporary.c_str(), "wb");
    if (!file) throw renderer::OutputError(path, "cannot open for writing");
    std::string buffer;
    buffer.reserve(1 << 16);
    const bool with_inks = !inks.empty();
    buffer += with_inks ? "x,y,r,ink\n" : "x,y,r\n";
    char number[32];
    auto append = [&](double v, char end) {
      auto [ptr, ec] = std::to_chars(number, number + sizeof number, v);
      buffer.append(number, ptr);
      buffer += end;
    };
    bool ok = true;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const Sample& s = samples[i];
      append(s.x, ',');
      append(s.y, ',');
      append(s.r, with_inks ? ',' : '\n');
      if (with_inks) buffer += std::to_string(inks[i]) + '\n';
      if (buffer.size() > (1 << 16) - 100) {
        ok = ok && std::fwrite(buffer.data(), 1, buffer.size(), file) == buffer.size();
        buffer.clear();
      }
    }
    ok = ok && std::fwrite(buffer.data(), 1, buffer.size(), file) == buffer.size();
    ok = (std::fclose(file) == 0) && ok;
    if (!ok) throw renderer::OutputError(path, "write failed (disk full?)");
  });
}

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

}  // namespace

std::vector<Sample> read_points_file(const fs::path& path, const Domain* domain,
                                     std::vector<std::uint16_t>* inks) {
  const std::string name = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw CommandError(exit_input, name + ": no such file");
  if (fs::is_directory(path, ec)) throw CommandError(exit_input, name + ": is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CommandError(exit_input, name + ": cannot open for reading");

  auto fail = [&](std::size_t line, const std::string& problem) {
    throw CommandError(exit_input, name + ":" + std::to_string(line) + ": " + problem);
  };

  std::string line;
  std::size_t line_number = 0;
  bool header_seen = false, with_inks = false;
  if (inks) inks->clear();
  std::vector<Sample> samples;
  while (std::getline(in, line)) {
    ++line_number;
    std::string_view text = trim(line);
    if (text.empty()) continue;
    if (!header_seen) {
      if (line_number == 1 && text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF) {
        text.remove_prefix(3);  // UTF-8 byte order mark
      }
      std::string header;
      for (char c : text) {
        if (c != ' ' && c != '\t') header += c;
      }
      with_inks = header == "x,y,r,ink";
      if (with_inks && !inks) {
        fail(line_number,
             "a colour render's points (x,y,r,ink): each ink is a sample of its own; "
             "stipple check checks each");
      }
      if (header != "x,y,r" && !with_inks) fail(line_number, "expected the header 'x,y,r'");
      header_seen = true;
      continue;
    }
    const std::size_t columns = with_inks ? 4 : 3;
    const char* names = with_inks ? "x,y,r,ink" : "x,y,r";
    double values[4];
    std::size_t column = 0;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = text.find(',', start);
      const std::string_view field =
          trim(text.substr(start, comma == std::string_view::npos ? comma : comma - start));
      if (column == columns) {
        fail(line_number, "expected " + std::to_string(columns) + " columns (" + names +
                              "), found more");
      }
      double v = 0;
      auto [ptr, err] = std::from_chars(field.data(), field.data() + field.size(), v);
      if (field.empty() || err != std::errc() || ptr != field.data() + field.size()) {
        fail(line_number, "column " + std::to_string(column + 1) + " is not a number: '" +
                              std::string(field) + "'");
      }
      if (!std::isfinite(v)) {
        fail(line_number, "column " + std::to_string(column + 1) + " is not finite");
      }
      values[column++] = v;
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (column != columns) {
      fail(line_number, "expected " + std::to_string(columns) + " columns (" + names +
                            "), found " + std::to_string(column));
    }
    if (with_inks) {
      const double ink = values[3];
      if (!(ink >= 0 && ink < 65536 && ink == std::floor(ink))) {
        fail(line_number, "the ink must be an index in [0, 65535]");
      }
      inks->push_back(static_cast<std::uint16_t>(ink));
    }
    const Sample s{values[0], values[1], values[2]};
    if (!(s.r > 0)) fail(line_number, "radius must be positive");
    if (domain && !domain->contains(s.x, s.y)) {
      char where[160];
      std::snprintf(where, sizeof where, "point (%g, %g) lies outside the domain %g x %g", s.x,
                    s.y, domain->width, domain->height);
      fail(line_number, where);
    }
    samples.push_back(s);
  }
  if (in.bad()) throw CommandError(exit_input, name + ": read error");
  if (!header_seen) throw CommandError(exit_input, name + ": empty file (expected 'x,y,r')");
  return samples;
}

}  // namespace stipple::app
