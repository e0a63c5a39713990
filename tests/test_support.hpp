#pragma once
// Helpers shared by the tests: running the real CLI, temporary folders, reading files.

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace stipple::test {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr, interleaved
};

/// Runs a shell command line, capturing its output.
inline CommandResult run_command(const std::string& command_line) {
  CommandResult result;
  std::FILE* pipe = ::popen((command_line + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

/// Runs the stipple binary with `arguments` (already shell-quoted where needed).
inline CommandResult run_stipple(const std::string& arguments) {
  return run_command(std::string("'") + STIPPLE_BINARY + "' " + arguments);
}

/// A fresh empty folder, removed at the end of the scope.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("stipple-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

inline void write_file(const std::filesystem::path& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
}

/// `path` in single quotes for a shell command line.
inline std::string shell_quote(const std::filesystem::path& path) {
  return "'" + path.string() + "'";
}

/// Headless Chromium's screenshot of `svg` shown 1:1 on a page of `css_px` x `css_px` CSS
/// pixels at `scale` device pixels per CSS pixel, into `png`; working files go to `dir`.
/// Returns Chromium's output (for a failure message); the caller checks that `png` exists.
inline std::string chromium_screenshot(const std::filesystem::path& svg, int css_px, int scale,
                                       const std::filesystem::path& png,
                                       const std::filesystem::path& dir) {
  const std::string size = std::to_string(css_px);
  std::string page = "<html><body style='margin:0'><img src='file://";
  page += std::filesystem::absolute(svg).string();
  page += "' style='width:" + size + "px;height:" + size + "px;display:block'></body></html>";
  write_file(dir / "page.html", page);
  std::string command =
      "timeout 120 /usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-quic "
      "--no-first-run --disable-background-networking --disable-component-update "
      "--disable-sync --hide-scrollbars --force-device-scale-factor=";
  command += std::to_string(scale);
  command += " --user-data-dir=" + shell_quote(dir / "chrome");
  command += " --window-size=" + size + "," + size;
  command += " --screenshot=" + shell_quote(png);
  command += " " + shell_quote("file://" + (dir / "page.html").string());
  return run_command(command).output;
}

/// A licensed photo bundled with the project (gallery/photos, copied from shared/images with
/// its LICENSES.md), so the tests need nothing outside the repository.
inline std::filesystem::path shared_image(const std::string& name) {
  return std::filesystem::path(STIPPLE_SOURCE_DIR) / "gallery" / "photos" / name;
}

}  // namespace stipple::test
