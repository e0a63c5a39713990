// stipple sift: sifts any points file (paper section 4): fewer points, still conflict-free and
// maximal. The input is checked exactly first, since sifting keeps a valid sample valid but
// cannot repair one.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "command.hpp"
#include "points_file.hpp"
#include "progress.hpp"
#include "sizing_args.hpp"
#include "stipple/sampling/checks.hpp"
#include "stipple/sampling/sift.hpp"

namespace stipple::app {
namespace {

struct SiftArgs {
  std::string input, output;
  double width = 0, height = 0;
  SizingArgs sizing;
  std::uint64_t seed = 1;
  std::string order = "sweep";
  std::string placement = "uniform";
  bool force = false;
  bool quiet = false;
};

PairOrder parse_order(const std::string& s) {
  if (s == "shortest") return PairOrder::shortest_first;
  if (s == "random") return PairOrder::random;
  return PairOrder::sweep;
}

int run_sift(const SiftArgs& args, CLI::App& sub) {
  std::unique_ptr<SizingField> field;
  Domain domain;
  if (!args.sizing.image.empty()) {
    field = load_sizing_field(args.sizing);
    domain = field->domain();
    if ((sub.count("--width") && args.width != domain.width) ||
        (sub.count("--height") && args.height != domain.height)) {
      char message[200];
      std::snprintf(message, sizeof message,
                    "--width/--height disagree with the --sizing image (%g x %g)", domain.width,
                    domain.height);
      throw CommandError(exit_usage, message);
    }
  } else {
    if (!sub.count("--width") || !sub.count("--height")) {
      throw CommandError(exit_usage, "give --width and --height (or --sizing IMAGE)");
    }
    require_positive("--width", args.width);
    require_positive("--height", args.height);
    domain = {args.width, args.height};
  }
  const std::vector<Sample> samples = read_points_file(args.input, &domain);
  if (!field) {
    double rmin = INFINITY, rmax = 0;
    for (const Sample& s : samples) rmin = std::min(rmin, s.r), rmax = std::max(rmax, s.r);
    if (samples.empty()) rmin = rmax = 1;
    if (rmin != rmax) {
      throw CommandError(exit_usage,
                         args.input + ": the radii vary (" + std::to_string(rmin) + " to " +
                             std::to_string(rmax) +
                             "): give the field they come from with --sizing IMAGE [--rmin R "
                             "--contrast A], which sets the radius of every new point");
    }
    field = std::make_unique<ConstantSizing>(domain, rmax);
  }

  // The exact checks: sifting needs a conflict-free, maximal input to promise the same of its
  // output.
  const auto conflicts = find_conflicts(samples);
  const CoverageReport coverage = uncovered_power_vertices(samples, domain);
  if ((!conflicts.empty() || !coverage.covered()) && !args.force) {
    char message[400];
    std::snprintf(message, sizeof message,
                  "%s is not a valid maximal sample: %zu conflicts (pairs closer than the "
                  "smaller radius) and %zu uncovered power vertices (holes) found; sifting "
                  "keeps a valid sample valid but cannot repair one (--force sifts anyway)",
                  args.input.c_str(), conflicts.size(), coverage.uncovered);
    throw CommandError(exit_check_failed, message);
  }
  if (!args.quiet && (!conflicts.empty() || !coverage.covered())) {
    std::fprintf(stderr,
                 "stipple: warning: sifting an invalid sample (--force): %zu conflicts, %zu "
                 "uncovered power vertices\n",
                 conflicts.size(), coverage.uncovered);
  }

  ProgressBar progress(!args.quiet);
  progress.stage("sifting");
  SiftOptions options;
  options.seed = args.seed;
  options.order = parse_order(args.order);
  options.placement = args.placement == "max_slack" ? Placement::max_slack : Placement::uniform;
  options.progress = progress.callback();
  SiftStats stats;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Sample> out = sift(samples, *field, options, &stats);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.stage("writing");
  write_points_file(args.output, out);
  progress.finish();

  if (!args.quiet) {
    const double reduction =
        samples.empty() ? 0 : 100.0 * (1.0 - double(out.size()) / double(samples.size()));
    std::printf("points in: %zu\n", samples.size());
    std::printf("points out: %zu\n", out.size());
    std::printf("reduction: %.1f%%\n", reduction);
    std::printf("pairs tried: %zu\n", stats.pairs_tried);
    std::printf("pairs replaced: %zu\n", stats.pairs_replaced);
    std::printf("hidden dropped: %zu\n", stats.hidden_dropped);
    std::printf("seconds: %.3f\n", seconds);
    std::printf("wrote %s\n", args.output.c_str());
  }
  return exit_ok;
}

const CommandRegistration registration{Command{
    "sift", "Sift a points file: fewer points, still conflict-free and maximal", 20,
    [](CLI::App& sub) -> CommandRun {
      auto args = std::make_shared<SiftArgs>();
      sub.add_option("points", args->input, "Points file to sift (CSV x,y,r)")->required();
      sub.add_option("--width", args->width, "Domain width");
      sub.add_option("--height", args->height, "Domain height");
      add_sizing_options(sub, args->sizing);
      sub.add_option("--seed", args->seed, "Random seed (same input and seed, same output)");
      sub.add_option("--order", args->order,
                     "Pair order: sweep (default, the densest), random or shortest")
          ->check(CLI::IsMember({"random", "shortest", "sweep"}));
      sub.add_option("--placement", args->placement,
                     "Where the new point is drawn: uniform or max_slack")
          ->check(CLI::IsMember({"uniform", "max_slack"}));
      sub.add_flag("--force", args->force,
                   "Sift even when the input has conflicts or holes (no guarantee then)");
      sub.add_option("-o,--output", args->output, "Points file to write (CSV x,y,r)")->required();
      sub.add_flag("--quiet,-q", args->quiet, "Print nothing but errors");
      return [args, &sub] { return run_sift(*args, sub); };
    }}};

}  // namespace
}  // namespace stipple::app
