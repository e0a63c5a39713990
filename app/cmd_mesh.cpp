// stipple mesh: the paper's meshing application (section 6.2). A uniform sample of a rectangle
// (MPS, DR or ODR, or a points file), optionally sifted, triangulated (Delaunay) and written as
// OFF or OBJ, with an SVG picture and the quality figures of the paper's Table 2.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "command.hpp"
#include "mesh_file.hpp"
#include "points_file.hpp"
#include "progress.hpp"
#include "sizing_args.hpp"
#include "stipple/renderer/atomic_output.hpp"
#include "stipple/sampling/analysis.hpp"
#include "stipple/sampling/delaunay_refinement.hpp"
#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sampling/mesh.hpp"
#include "stipple/sampling/sift.hpp"
#include "stipple/sampling/sizing_field.hpp"

namespace stipple::app {
namespace {

struct MeshArgs {
  std::string input;  // empty: generate with --method
  double width = 0, height = 0, radius = 0;
  std::string method = "mps";
  std::uint64_t seed = 1;
  bool sift = false;
  std::string output, svg, points_output;
  double border = -1;
  bool quiet = false;
};

void print_quality(const std::string& prefix, const PointSetAnalysis& a) {
  auto line = [&](const char* key, double v, const char* format) {
    std::printf("%s%s: ", prefix.c_str(), key);
    std::printf(format, v);
    std::printf("\n");
  };
  std::printf("%spoints: %zu\n", prefix.c_str(), a.whole.points);
  std::printf("%sinterior_points: %zu\n", prefix.c_str(), a.interior.points);
  line("interior_density", a.interior.normalized, "%.4f");
  line("min_angle", a.min_angle_degrees, "%.2f");
  line("max_angle", a.max_angle_degrees, "%.2f");
  line("min_voronoi_ratio", a.min_voronoi_aspect, "%.4f");
  line("max_voronoi_ratio", a.max_voronoi_aspect, "%.4f");
  line("min_edge_ratio", a.min_edge_ratio, "%.4f");
  line("max_edge_ratio", a.max_edge_ratio, "%.4f");
}

void write_text(const std::string& target, const std::function<void(std::ostream&)>& write) {
  renderer::write_atomically(target, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    write(out);
    out.flush();
    if (!out) throw renderer::OutputError(target, "cannot write");
  });
}

int run_mesh(const MeshArgs& args) {
  require_positive("--width", args.width);
  require_positive("--height", args.height);
  if (args.border >= 0) require_positive("--border", args.border, true);
  const Domain domain{args.width, args.height};
  std::string extension = std::filesystem::path(args.output).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (extension != ".off" && extension != ".obj")
    throw CommandError(exit_usage, "--output must end in .off or .obj: " + args.output);

  ProgressBar progress(!args.quiet);
  std::vector<Sample> samples;
  double r = args.radius;
  if (!args.input.empty()) {
    samples = read_points_file(args.input, &domain);
    if (samples.empty()) throw CommandError(exit_input, args.input + ": no points");
    r = samples.front().r;
    const bool constant =
        std::all_of(samples.begin(), samples.end(), [&](const Sample& s) { return s.r == r; });
    if (args.sift && !constant)
      throw CommandError(exit_usage, "--sift of a points file needs one radius for every point");
  } else {
    require_positive("--radius", args.radius);
    if (args.method == "mps") {
      progress.stage("MPS");
      MpsOptions options;
      options.seed = args.seed;
      options.progress = progress.callback();
      samples = maximal_poisson_disk_sample(ConstantSizing(domain, r), options);
    } else if (args.method == "dr" || args.method == "odr") {
      progress.stage(args.method == "dr" ? "DR" : "ODR");
      DelaunayRefinementOptions options;
      options.off_centers = args.method == "odr";
      options.seed = args.seed;
      options.progress = progress.callback();
      samples = delaunay_refinement_sample(domain, r, options);
    } else {
      throw CommandError(exit_usage, "--method must be mps, dr or odr: " + args.method);
    }
  }

  AnalysisOptions analysis;
  analysis.border = args.border;
  analysis.spectrum = false;
  const PointSetAnalysis before = analyze_point_set(samples, domain, analysis);
  PointSetAnalysis after = before;
  if (args.sift) {
    progress.stage("sift");
    SiftOptions options;
    options.seed = args.seed;
    options.progress = progress.callback();
    samples = sift(samples, ConstantSizing(domain, r), options);
    after = analyze_point_set(samples, domain, analysis);
  }
  progress.finish();

  const TriangleMesh mesh = delaunay_mesh(samples);
  write_text(args.output, [&](std::ostream& out) {
    extension == ".off" ? write_mesh_off(out, mesh) : write_mesh_obj(out, mesh);
  });
  if (!args.svg.empty()) {
    MeshSvgOptions svg;
    svg.border = after.border;
    write_text(args.svg, [&](std::ostream& out) { write_mesh_svg(out, mesh, domain, svg); });
  }
  if (!args.points_output.empty()) write_points_file(args.points_output, samples);

  std::printf("source: %s\n", args.input.empty() ? args.method.c_str() : args.input.c_str());
  std::printf("radius: %.17g\nborder: %.17g\n", r, after.border);
  if (args.input.empty() || args.sift)
    std::printf("seed: %llu\n", static_cast<unsigned long long>(args.seed));
  std::printf("sifted: %s\n", args.sift ? "yes" : "no");
  if (args.sift) {
    print_quality("unsifted_", before);
    const double reduction =
        before.interior.points ? 1 - double(after.interior.points) / before.interior.points : 0;
    std::printf("interior_reduction: %.1f%%\n", 100 * reduction);
  }
  print_quality("", after);
  std::printf("triangles: %zu\n", mesh.triangles.size());
  std::printf("mesh: %s\n", args.output.c_str());
  if (!args.svg.empty()) std::printf("svg: %s\n", args.svg.c_str());
  return exit_ok;
}

const CommandRegistration registration{Command{
    "mesh", "Delaunay mesh of a (sifted) uniform sample of a rectangle, with its quality", 70,
    [](CLI::App& sub) -> CommandRun {
      auto args = std::make_shared<MeshArgs>();
      sub.add_option("points", args->input, "Points file to mesh instead of sampling (CSV x,y,r)");
      sub.add_option("--width", args->width, "Domain width")->required();
      sub.add_option("--height", args->height, "Domain height")->required();
      sub.add_option("--radius,-r", args->radius, "Disk radius of the generated sample");
      sub.add_option("--method", args->method, "Sample to generate: mps, dr or odr")
          ->capture_default_str();
      sub.add_option("--seed", args->seed, "Random seed")->capture_default_str();
      sub.add_flag("--sift", args->sift, "Sift the sample before meshing it");
      sub.add_option("-o,--output", args->output, "Mesh file to write (.off or .obj)")->required();
      sub.add_option("--svg", args->svg, "Also draw the mesh as SVG");
      sub.add_option("--points-output", args->points_output, "Also write the meshed points");
      sub.add_option("--border", args->border,
                     "Band along the sides left out of the quality figures (default 2 r)");
      sub.add_flag("-q,--quiet", args->quiet, "No progress bar");
      return [args] { return run_mesh(*args); };
    }}};

}  // namespace
}  // namespace stipple::app
