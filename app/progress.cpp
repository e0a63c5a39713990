#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace stipple::app {

ProgressBar::ProgressBar(bool enabled) : active_(enabled && ::isatty(STDERR_FILENO) == 1) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::stage(const std::string& label) {
  label_ = label;
  if (active_) draw(0.0);
}

void ProgressBar::update(double fraction) {
  if (!active_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_draw_ < std::chrono::milliseconds(50) && fraction < 1.0) return;
  last_draw_ = now;
  draw(fraction);
}

std::function<void(std::string_view, double)> ProgressBar::stage_callback() {
  return [this](std::string_view name, double fraction) {
    if (name != label_) {
      stage(std::string(name));
      if (fraction > 0) update(fraction);
    } else {
      update(fraction);
    }
  };
}

void ProgressBar::draw(double fraction) {
  fraction = std::clamp(fraction, 0.0, 1.0);
  constexpr int width = 30;
  const int filled = static_cast<int>(fraction * width + 0.5);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(width, '-');
  std::fprintf(stderr, "\r\033[K%-12s [%s] %3d%%", label_.c_str(), bar.c_str(),
               static_cast<int>(fraction * 100 + 0.5));
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (active_ && drawn_) {
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    drawn_ = false;
  }
}

}  // namespace stipple::app
