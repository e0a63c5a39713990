// stipple check: the exact conflict and coverage checks of a points file.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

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

int run_check(const CheckArgs& args) {
  require_positive("--width", args.width);
  require_positive("--height", args.height);
  const Domain domain{args.width, args.height};
  const std::vector<Sample> samples = read_points_file(args.input, &domain);

  const auto conflicts = find_conflicts(samples);
  const CoverageReport coverage = uncovered_power_vertices(samples, domain);
  double rmin = INFINITY, rmax = 0;
  for (const Sample& s : samples) rmin = std::min(rmin, s.r), rmax = std::max(rmax, s.r);

  std::printf("points: %zu\n", samples.size());
  std::printf("conflicts: %zu\n", conflicts.size());
  std::printf("power_vertices: %zu\n", coverage.vertices_checked);
  std::printf("uncovered: %zu\n", coverage.uncovered);
  std::printf("hidden: %zu\n", coverage.hidden);
  if (!samples.empty()) {
    std::printf("radius_min: %.17g\nradius_max: %.17g\n", rmin, rmax);
    if (rmin == rmax) {
      std::printf("density: %.6f\n", double(samples.size()) * rmin * rmin / domain.area());
    }
  }
  for (std::size_t k = 0; k < std::min<std::size_t>(conflicts.size(), 3); ++k) {
    const Sample& a = samples[conflicts[k].first];
    const Sample& b = samples[conflicts[k].second];
    std::printf("conflict_example: (%.17g, %.17g) and (%.17g, %.17g)\n", a.x, a.y, b.x, b.y);
  }
  for (std::size_t k = 0; k < std::min<std::size_t>(coverage.examples.size(), 3); ++k) {
    std::printf("uncovered_example: (%.17g, %.17g)\n", coverage.examples[k].x,
                coverage.examples[k].y);
  }
  const bool valid = conflicts.empty() && coverage.covered();
  std::printf("valid: %s\n", valid ? "yes" : "no");
  return valid ? exit_ok : exit_check_failed;
}

const CommandRegistration registration{Command{
    "check", "Exact conflict and coverage (maximality) check of a points file", 30,
    [](CLI::App& sub) -> CommandRun {
      auto args = std::make_shared<CheckArgs>();
      sub.add_option("points", args->input, "Points file (CSV x,y,r)")->required();
      sub.add_option("--width", args->width, "Domain width")->required();
      sub.add_option("--height", args->height, "Domain height")->required();
      return [args] { return run_check(*args); };
    }}};

}  // namespace
}  // namespace stipple::app
