// stipple sample: a maximal Poisson-disk sample (optionally sifted) of a constant radius over
// a rectangle, or of a photo's stippling field, written as a points file.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "command.hpp"
#include "points_file.hpp"
#include "progress.hpp"
#include "sizing_args.hpp"
#include "stipple/sampling/delaunay_refinement.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sampling/sift.hpp"

namespace stipple::app {
namespace {

struct SampleArgs {
  double width = 0, height = 0, radius = 0;
  SizingArgs sizing;
  std::uint64_t seed = 1;
  std::string output;
  std::string method = "mps";
  bool sift = false;
  double max_points = 50e6;
  bool quiet = false;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int run_sample(const SampleArgs& args, CLI::App& sub) {
  std::unique_ptr<SizingField> field;
  const bool rectangle = sub.count("--width") || sub.count("--height") || sub.count("--radius");
  if (!args.sizing.image.empty()) {
    if (rectangle) {
      throw CommandError(exit_usage, "--sizing takes the domain from the image: drop "
                                     "--width, --height and --radius");
    }
    field = load_sizing_field(args.sizing);
  } else {
    if (!sub.count("--width") || !sub.count("--height") || !sub.count("--radius")) {
      throw CommandError(exit_usage,
                         "give --width, --height and --radius, or --sizing IMAGE");
    }
    require_positive("--width", args.width);
    require_positive("--height", args.height);
    require_positive("--radius", args.radius);
    field = std::make_unique<ConstantSizing>(Domain{args.width, args.height}, args.radius);
  }
  require_positive("--max-points", args.max_points);

  ProgressBar progress(!args.quiet);
  MpsOptions mps;
  mps.seed = args.seed;
  mps.max_points = args.max_points;
  mps.progress = progress.callback();
  const double estimate = estimate_sample_count(*field);
  if (estimate > args.max_points) {
    char message[240];
    std::snprintf(message, sizeof message,
                  "this request makes about %.3g points, more than --max-points %.3g; raise "
                  "--max-points to allow it",
                  estimate, args.max_points);
    throw CommandError(exit_usage, message);
  }

  if (args.method != "mps" && !args.sizing.image.empty()) {
    throw CommandError(exit_usage, "--method " + args.method +
                                       " refines a constant radius: use --width, --height "
                                       "and --radius (only mps samples --sizing)");
  }

  const auto start = std::chrono::steady_clock::now();
  progress.stage("sampling");
  std::vector<Sample> samples;
  if (args.method == "mps") {
    samples = maximal_poisson_disk_sample(*field, mps);
  } else {
    DelaunayRefinementOptions refinement;
    refinement.off_centers = args.method == "odr";
    refinement.seed = args.seed;
    refinement.progress = progress.callback();
    samples = delaunay_refinement_sample({args.width, args.height}, args.radius, refinement);
  }
  const double sample_seconds = seconds_since(start);
  const std::size_t sampled = samples.size();

  SiftStats stats;
  double sift_seconds = 0;
  if (args.sift) {
    const auto sift_start = std::chrono::steady_clock::now();
    progress.stage("sifting");
    SiftOptions options;
    options.seed = args.seed;
    options.progress = progress.callback();
    samples = sift(samples, *field, options, &stats);
    sift_seconds = seconds_since(sift_start);
  }
  progress.stage("writing");
  write_points_file(args.output, samples);
  progress.finish();

  if (!args.quiet) {
    std::printf("sampled %zu points (%s) in %.3f s (%.0f points/s)\n", sampled,
                args.method.c_str(), sample_seconds,
                sampled / std::max(sample_seconds, 1e-9));
    if (args.sift) {
      std::printf("sifted %zu -> %zu points (%.1f%% fewer), %zu pairs tried, %.3f s\n", sampled,
                  samples.size(), 100.0 * (1.0 - double(samples.size()) / double(sampled)),
                  stats.pairs_tried, sift_seconds);
    }
    std::printf("wrote %s\n", args.output.c_str());
  }
  return exit_ok;
}

const CommandRegistration registration{Command{
    "sample", "Maximal Poisson-disk sample of a rectangle or of an image's sizing field", 10,
    [](CLI::App& sub) -> CommandRun {
      auto args = std::make_shared<SampleArgs>();
      sub.add_option("--width", args->width, "Domain width");
      sub.add_option("--height", args->height, "Domain height");
      sub.add_option("--radius,-r", args->radius, "Constant disk radius");
      add_sizing_options(sub, args->sizing);
      sub.add_option("--seed", args->seed, "Random seed (same seed, same points)");
      sub.add_option("-o,--output", args->output, "Points file to write (CSV x,y,r)")
          ->required();
      sub.add_option("--method", args->method,
                     "mps (maximal Poisson disks), dr (Delaunay refinement, circumcenters) or "
                     "odr (off-centers); dr and odr take a constant radius")
          ->check(CLI::IsMember({"mps", "dr", "odr"}));
      sub.add_flag("--sift", args->sift, "Sift the sample before writing it");
      sub.add_option("--max-points", args->max_points,
                     "Refuse requests estimated above this many points (default 5e7)");
      sub.add_flag("-q,--quiet", args->quiet, "No progress bar and no summary");
      return [args, &sub] { return run_sample(*args, sub); };
    }}};

}  // namespace
}  // namespace stipple::app
