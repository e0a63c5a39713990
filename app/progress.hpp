#pragma once
// A progress bar on stderr, drawn only when stderr is a terminal, and a summary line.

#include <chrono>
#include <functional>
#include <string>
#include <string_view>

#include "stipple/sampling/types.hpp"

namespace stipple::app {

class ProgressBar {
 public:
  /// `enabled` false (or stderr not a TTY) makes every call a no-op.
  explicit ProgressBar(bool enabled = true);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Starts a stage: its label is shown beside the bar.
  void stage(const std::string& label);
  /// Fraction of the current stage done, in [0, 1]; redrawn at most 20 times a second.
  void update(double fraction);
  /// A callback for the core's long computations.
  ProgressCallback callback() {
    return [this](double f) { update(f); };
  }
  /// A callback for the pipeline's stages (stipple::pipeline::StageProgress): a name other
  /// than the current label starts that stage, the same name updates it.
  std::function<void(std::string_view stage, double fraction)> stage_callback();
  /// Clears the bar's line (before a summary is printed).
  void finish();

 private:
  void draw(double fraction);
  bool active_;
  std::string label_;
  std::chrono::steady_clock::time_point last_draw_{};
  bool drawn_ = false;
};

}  // namespace stipple::app
