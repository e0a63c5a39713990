// stipple analyze: the paper's point-set figures (densities, Delaunay/Voronoi quality, edge
// orientation, PSA-style spectrum) of a points file, as `key: value` lines or JSON.

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "points_file.hpp"
#include "sizing_args.hpp"
#include "stipple/renderer/atomic_output.hpp"
#include "stipple/renderer/plot.hpp"
#include "stipple/sampling/analysis.hpp"

namespace stipple::app {
namespace {

struct AnalyzeArgs {
  std::string input;
  double width = 0, height = 0;
  double border = -1;
  bool json = false;
  bool no_spectrum = false;
  double max_frequency = 2.5;
  std::string plot;
};

/// Collects named values once and prints them either way, so both formats list the same keys.
class Report {
 public:
  explicit Report(bool json) : json_(json) {}
  void number(const std::string& key, double v) { add(key, format(v)); }
  void count(const std::string& key, std::size_t v) { add(key, std::to_string(v)); }
  void text(const std::string& key, const std::string& v) {
    if (!json_) return add(key, v);
    std::string quoted = "\"";
    for (char c : v) {
      if (c == '"' || c == '\\') quoted += '\\';
      if (static_cast<unsigned char>(c) >= 0x20) quoted += c;
    }
    add(key, quoted + "\"");
  }
  template <class Container>
  void list(const std::string& key, const Container& values) {
    std::string text;
    for (const auto& v : values) {
      if (!text.empty()) text += json_ ? ", " : " ";
      text += format(double(v));
    }
    add(key, json_ ? "[" + text + "]" : text);
  }
  void print() const {
    if (json_) std::printf("{\n");
    for (std::size_t i = 0; i < keys_.size(); ++i) {
      if (json_)
        std::printf("  \"%s\": %s%s\n", keys_[i].c_str(), values_[i].c_str(),
                    i + 1 < keys_.size() ? "," : "");
      else
        std::printf("%s: %s\n", keys_[i].c_str(), values_[i].c_str());
    }
    if (json_) std::printf("}\n");
  }

 private:
  std::string format(double v) const {
    if (!std::isfinite(v)) return json_ ? "null" : "nan";
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.10g", v);
    return buffer;
  }
  void add(const std::string& key, std::string value) {
    keys_.push_back(key);
    values_.push_back(std::move(value));
  }
  bool json_;
  std::vector<std::string> keys_, values_;
};

void histogram(Report& report, const std::string& key, const Histogram& h) {
  report.number(key + "_lo", h.lo);
  report.number(key + "_bin", h.bin_width);
  report.list(key, h.counts);
}

int run_analyze(const AnalyzeArgs& args) {
  require_positive("--width", args.width);
  require_positive("--height", args.height);
  if (args.border >= 0) require_positive("--border", args.border, true);
  require_positive("--max-frequency", args.max_frequency);
  const Domain domain{args.width, args.height};
  const std::vector<Sample> samples = read_points_file(args.input, &domain);

  AnalysisOptions options;
  options.border = args.border;
  options.spectrum = !args.no_spectrum || !args.plot.empty();
  options.spectrum_max_frequency = args.max_frequency;
  const PointSetAnalysis a = analyze_point_set(samples, domain, options);

  Report r(args.json);
  r.count("points", a.whole.points);
  r.number("area", a.whole.area);
  r.number("radius_min", a.r_min);
  r.number("radius_max", a.r_max);
  r.number("density_per_area", a.whole.per_area);
  r.number("density", a.whole.normalized);
  r.number("relative_density", a.whole.relative);
  r.number("border", a.border);
  r.count("interior_points", a.interior.points);
  r.number("interior_area", a.interior.area);
  r.number("interior_density_per_area", a.interior.per_area);
  r.number("interior_density", a.interior.normalized);
  r.number("interior_relative_density", a.interior.relative);
  r.number("min_separation", a.min_separation);
  r.number("max_empty_circle", a.max_empty_circle);
  r.count("interior_triangles", a.interior_triangles);
  r.number("min_angle", a.min_angle_degrees);
  r.number("max_angle", a.max_angle_degrees);
  r.count("interior_edges", a.interior_edges);
  r.number("min_edge_ratio", a.min_edge_ratio);
  r.number("max_edge_ratio", a.max_edge_ratio);
  r.count("voronoi_cells", a.voronoi_cells);
  r.number("min_voronoi_aspect", a.min_voronoi_aspect);
  r.number("max_voronoi_aspect", a.max_voronoi_aspect);
  r.number("orientation_chi_square", a.orientation_chi_square);
  r.count("orientation_dof", std::size_t(a.orientation_dof));
  r.number("orientation_p_value", a.orientation_p_value);
  histogram(r, "angle_histogram", a.angles_degrees);
  histogram(r, "edge_ratio_histogram", a.edge_ratio);
  histogram(r, "voronoi_aspect_histogram", a.voronoi_aspect);
  histogram(r, "orientation_histogram", a.orientation_degrees);
  if (a.spectrum.computed) {
    const SpectrumFigures& s = a.spectrum;
    r.number("principal_frequency", s.principal_frequency);
    r.number("low_frequency_energy", s.low_frequency_energy);
    r.number("effective_nyquist", s.effective_nyquist);
    r.number("peak_frequency", s.peak_frequency);
    r.number("peak_power", s.peak_power);
    r.number("radial_bin_width", s.radial_bin_width / s.principal_frequency);
    r.list("radial_power", s.radial_power);
    r.list("anisotropy_db", s.anisotropy_db);
  }
  if (!args.plot.empty()) {
    renderer::write_atomically(args.plot, [&](const std::filesystem::path& temporary) {
      renderer::write_analysis_plot(samples, a, temporary);
    });
    r.text("plot", args.plot);
  }
  r.print();
  return exit_ok;
}

const CommandRegistration registration{Command{
    "analyze", "Point-set figures of the Sifted Disks paper: density, mesh quality, spectrum", 60,
    [](CLI::App& sub) -> CommandRun {
      auto args = std::make_shared<AnalyzeArgs>();
      sub.add_option("points", args->input, "Points file (CSV x,y,r)")->required();
      sub.add_option("--width", args->width, "Domain width")->required();
      sub.add_option("--height", args->height, "Domain height")->required();
      sub.add_option("--border", args->border,
                     "Band along the sides left out of the interior figures (default 2 r_max)");
      sub.add_flag("--json", args->json, "Print one JSON object instead of key: value lines");
      sub.add_flag("--no-spectrum", args->no_spectrum, "Skip the periodogram");
      sub.add_option("--max-frequency", args->max_frequency,
                     "Highest frequency of the spectrum, in principal frequencies")
          ->capture_default_str();
      sub.add_option("--plot", args->plot,
                     "Write a PNG of the points, spectrum, radial power and histograms");
      return [args] { return run_analyze(*args); };
    }}};

}  // namespace
}  // namespace stipple::app
