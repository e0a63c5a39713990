#pragma once
// What a batch of renders shows while it runs, from all its workers at once.

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace stipple::app {

/// One progress bar across all the photos of a batch, on stderr and only when stderr is a
/// terminal, and the lines that photos print when they finish: summaries on stdout, failures
/// on stderr. Every call is thread-safe and a line is printed whole, never torn by the bar
/// or by another photo's line; the bar is cleared before and redrawn after it.
///
/// Lines for stderr go to a copy of the stderr descriptor taken at construction: the image
/// reader sends the process's stderr to /dev/null while OpenImageIO reads a file
/// (imageio/src/image_io.cpp), which in a batch may be another photo's, at any moment.
class BatchProgress {
 public:
  /// `bar` false (or stderr not a terminal) draws no bar; lines are printed either way.
  BatchProgress(std::size_t photos, bool bar);
  ~BatchProgress();
  BatchProgress(const BatchProgress&) = delete;
  BatchProgress& operator=(const BatchProgress&) = delete;

  /// Photo `index` starts; `label` names it on the bar.
  void started(std::size_t index, std::string label);
  /// The pipeline's stage progress of photo `index` (stipple::pipeline::StageProgress, plus
  /// "writing" from the caller).
  void stage(std::size_t index, std::string_view stage, double fraction);
  /// Photo `index` is done (rendered or failed).
  void finished(std::size_t index);

  /// Prints `text` (whole lines) on stdout.
  void print_out(const std::string& text);
  /// Prints one line on stderr (a newline is added).
  void print_error(const std::string& line);
  /// Clears the bar for good.
  void finish();

 private:
  struct Photo {
    std::string label, stage;
    double fraction = 0;  // of the whole photo, from the stage weights
    bool running = false;
  };
  void draw_locked(bool force);
  void clear_locked();

  std::mutex mutex_;
  std::FILE* err_;  // the saved stderr (stderr itself if it could not be copied)
  bool owns_err_;
  bool bar_;
  std::vector<Photo> photos_;
  std::size_t done_ = 0;
  std::chrono::steady_clock::time_point last_draw_{};
  bool drawn_ = false;
};

}  // namespace stipple::app
