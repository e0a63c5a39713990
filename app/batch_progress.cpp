#include "batch_progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <utility>

namespace stipple::app {

namespace {

// Where each stage starts and ends within a photo, roughly in proportion to its time on the
// bundled photos (README, Speed). A colour style repeats sampling and sifting per ink: the
// bar never goes back.
struct StageSpan {
  std::string_view name;
  double from, to;
};
constexpr StageSpan stage_spans[] = {
    {"loading", 0.00, 0.10}, {"sizing", 0.10, 0.20}, {"sampling", 0.20, 0.40},
    {"sifting", 0.40, 0.80}, {"edges", 0.80, 0.85},  {"inking", 0.85, 0.90},
    {"writing", 0.90, 1.00},
};

int terminal_columns(std::FILE* stream) {
  winsize size{};
  if (::ioctl(::fileno(stream), TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
  return 80;
}

}  // namespace

BatchProgress::BatchProgress(std::size_t photos, bool bar) : photos_(photos) {
  const int copy = ::dup(STDERR_FILENO);
  std::FILE* stream = copy >= 0 ? ::fdopen(copy, "w") : nullptr;
  if (!stream && copy >= 0) ::close(copy);
  err_ = stream ? stream : stderr;
  owns_err_ = stream != nullptr;
  bar_ = bar && ::isatty(::fileno(err_)) == 1;
}

BatchProgress::~BatchProgress() {
  finish();
  if (owns_err_) std::fclose(err_);
}

void BatchProgress::started(std::size_t index, std::string label) {
  const std::lock_guard lock(mutex_);
  Photo& photo = photos_[index];
  photo.label = std::move(label);
  photo.stage.clear();
  photo.fraction = 0;
  photo.running = true;
  draw_locked(true);
}

void BatchProgress::stage(std::size_t index, std::string_view stage, double fraction) {
  if (!bar_) return;
  const std::lock_guard lock(mutex_);
  Photo& photo = photos_[index];
  for (const StageSpan& span : stage_spans) {
    if (span.name != stage) continue;
    const double f = span.from + (span.to - span.from) * std::clamp(fraction, 0.0, 1.0);
    photo.fraction = std::max(photo.fraction, f);
  }
  const bool new_stage = photo.stage != stage;
  if (new_stage) photo.stage = std::string(stage);
  draw_locked(new_stage);
}

void BatchProgress::finished(std::size_t index) {
  const std::lock_guard lock(mutex_);
  photos_[index].running = false;
  ++done_;
  draw_locked(true);
}

void BatchProgress::print_out(const std::string& text) {
  const std::lock_guard lock(mutex_);
  clear_locked();
  std::fputs(text.c_str(), stdout);
  std::fflush(stdout);
  draw_locked(true);
}

void BatchProgress::print_error(const std::string& line) {
  const std::lock_guard lock(mutex_);
  clear_locked();
  std::fflush(stdout);  // what was printed before this line shows before it
  std::fprintf(err_, "%s\n", line.c_str());
  std::fflush(err_);
  draw_locked(true);
}

void BatchProgress::finish() {
  const std::lock_guard lock(mutex_);
  clear_locked();
  bar_ = false;
}

// "3/9 [########------------]  41%  camera.png sifting, coins.png sampling", cut to the
// terminal's width so that it never wraps (a wrapped line is not redrawn in place).
void BatchProgress::draw_locked(bool force) {
  if (!bar_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && drawn_ && now - last_draw_ < std::chrono::milliseconds(50)) return;
  last_draw_ = now;
  double sum = double(done_);
  std::string running;
  for (const Photo& photo : photos_) {
    if (!photo.running) continue;
    sum += photo.fraction;
    running += (running.empty() ? "  " : ", ") + photo.label;
    if (!photo.stage.empty()) running += " " + photo.stage;
  }
  const double fraction = photos_.empty() ? 1.0 : std::clamp(sum / photos_.size(), 0.0, 1.0);
  constexpr int width = 24;
  std::string bar(std::size_t(fraction * width + 0.5), '#');
  bar.resize(width, '-');
  char head[96];
  std::snprintf(head, sizeof head, "%zu/%zu [%s] %3d%%", done_, photos_.size(), bar.c_str(),
                int(fraction * 100 + 0.5));
  std::string line = head + running;
  const std::size_t columns = std::size_t(std::max(20, terminal_columns(err_) - 1));
  if (line.size() > columns) {
    std::size_t cut = columns;
    while (cut > 0 && (static_cast<unsigned char>(line[cut]) & 0xC0) == 0x80) --cut;  // UTF-8
    line.resize(cut);
  }
  std::fprintf(err_, "\r\033[K%s", line.c_str());
  std::fflush(err_);
  drawn_ = true;
}

void BatchProgress::clear_locked() {
  if (!bar_ || !drawn_) return;
  std::fputs("\r\033[K", err_);
  std::fflush(err_);
  drawn_ = false;
}

}  // namespace stipple::app
