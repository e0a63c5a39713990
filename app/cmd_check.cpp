// stipple check: the exact conflict and coverage checks of a points file.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "points_file.hpp"
#include "sizing_args.hpp"
#include "stipple/sampling/checks.hpp"

namespace stipple::app {
namespace {

struct CheckArgs {
  std::string input;
  double width = 0, height = 0;
};

// The checks of one sample, printed as `key: value` lines (each prefixed by `prefix`).
bool check_sample(const std::vector<Sample>& samples, const Domain& domain, const char* prefix) {
  const auto conflicts = find_conflicts(samples);
  const CoverageReport coverage = uncovered_power_vertices(samples, domain);
  double rmin = INFINITY, rmax = 0;
  for (const Sample& s : samples) rmin = std::min(rmin, s.r), rmax = std::max(rmax, s.r);

  std::printf("%spoints: %zu\n", prefix, samples.size());
  std::printf("%sconflicts: %zu\n", prefix, conflicts.size());
  std::printf("%spower_vertices: %zu\n", prefix, coverage.vertices_checked);
  std::printf("%suncovered: %zu\n", prefix, coverage.uncovered);
  std::printf("%shidden: %zu\n", prefix, coverage.hidden);
  if (!samples.empty()) {
    std::printf("%sradius_min: %.17g\n%sradius_max: %.17g\n", prefix, rmin, prefix, rmax);
    if (rmin == rmax) {
      std::printf("%sdensity: %.6f\n", prefix,
                  double(samples.size()) * rmin * rmin / domain.area());
    }
  }
  for (std::size_t k = 0; k < std::min<std::size_t>(conflicts.size(), 3); ++k) {
    const Sample& a = samples[conflicts[k].first];
    const Sample& b = samples[conflicts[k].second];
    std::printf("%sconflict_example: (%.17g, %.17g) and (%.17g, %.17g)\n", prefix, a.x, a.y, b.x,
                b.y);
  }
  for (std::size_t k = 0; k < std::min<std::size_t>(coverage.examples.size(), 3); ++k) {
    std::printf("%suncovered_example: (%.17g, %.17g)\n", prefix, coverage.examples[k].x,
                coverage.examples[k].y);
  }
  return conflicts.empty() && coverage.covered();
}

int run_check(const CheckArgs& args) {
  require_positive("--width", args.width);
  require_positive("--height", args.height);
  const Domain domain{args.width, args.height};
  std::vector<std::uint16_t> inks;
  const std::vector<Sample> samples = read_points_file(args.input, &domain, &inks);
  if (!inks.empty()) {
    // A colour render: each ink's samples are a maximal sample of their own.
    std::vector<std::vector<Sample>> by_ink;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (inks[i] >= by_ink.size()) by_ink.resize(inks[i] + 1u);
      by_ink[inks[i]].push_back(samples[i]);
    }
    bool valid = true;
    std::printf("inks: %zu\n", by_ink.size());
    for (std::size_t k = 0; k < by_ink.size(); ++k) {
      const std::string prefix = "ink" + std::to_string(k) + "_";
      const bool ok = check_sample(by_ink[k], domain, prefix.c_str());
      std::printf("%svalid: %s\n", prefix.c_str(), ok ? "yes" : "no");
      valid = valid && ok;
    }
    std::printf("valid: %s\n", valid ? "yes" : "no");
    return valid ? exit_ok : exit_check_failed;
  }
  const bool valid = check_sample(samples, domain, "");
  std::printf("valid: %s\n", valid ? "yes" : "no");
  return valid ? exit_ok : exit_check_failed;
}

const CommandRegistration registration{Command{
    "check", "Exact conflict and coverage (maximality) check of a points file", 30,
    [](CLI::App& sub) -> CommandRun {
      auto args = std::make_shared<CheckArgs>();
      sub.add_option("points", args->input,
                     "Points file (CSV x,y,r, or x,y,r,ink: each ink checked on its own)")
          ->required();
      sub.add_option("--width", args->width, "Domain width")->required();
      sub.add_option("--height", args->height, "Domain height")->required();
      return [args] { return run_check(*args); };
    }}};

}  // namespace
}  // namespace stipple::app
