// Golden sift digests: the FNV-1a of the output of sift() in 38 configurations (every path,
// pair order and placement; the configurations of `bench_sift digest`, whose const-1M line is
// the 1M hash of the grid path's tuning commits), compared with tests/sampling/data/
// sift_digests.txt. A refactor of the sifters keeps every byte; a change that alters outputs
// on purpose regenerates the file (STIPPLE_UPDATE_GOLDEN=1 ctest -R SiftGolden) and says why.
//
// Each line also holds the digest of the input (the sampler's output), so a failure says
// whether sift changed or its input did. Sanitizer builds may compile floating point
// differently: they check only that the outputs are deterministic against themselves.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "stipple/sampling/maximal_poisson_disk_sample.hpp"
#include "stipple/sampling/sift.hpp"
#include "stipple/sizing/gray_image.hpp"
#include "stipple/sizing/stippling_sizing.hpp"

namespace stipple {
namespace {

namespace fs = std::filesystem;

const fs::path kDigests = fs::path(STIPPLE_SOURCE_DIR) / "tests/sampling/data/sift_digests.txt";

std::uint64_t fnv(const std::vector<Sample>& s) {
  std::uint64_t h = 1469598103934665603ull;
  const auto* bytes = reinterpret_cast<const unsigned char*>(s.data());
  for (std::size_t i = 0; i < s.size() * sizeof(Sample); ++i) h = (h ^ bytes[i]) * 1099511628211ull;
  return h;
}

std::string hex(std::uint64_t h) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

struct Digest {
  std::string input, output, method;
  std::size_t in = 0, out = 0;
  bool operator==(const Digest&) const = default;
};

const char* method_name(SiftMethod m) {
  return m == SiftMethod::grid ? "grid" : m == SiftMethod::blocks ? "blocks" : "triangulation";
}

// The configurations of bench_sift's digest (bench/sift.cpp), keyed by its labels.
class Runner {
 public:
  std::map<std::string, Digest> digests;

  void run(const std::string& name, const SizingField& field, std::uint64_t mps_seed,
           const SiftOptions& options) {
    const std::string label = name + "/o" + std::to_string(int(options.order)) + "p" +
                              std::to_string(int(options.placement));
    auto it = inputs_.find(name);
    if (it == inputs_.end()) {
      MpsOptions mps;
      mps.seed = mps_seed;
      it = inputs_.emplace(name, maximal_poisson_disk_sample(field, mps)).first;
    }
    SiftStats stats;
    const std::vector<Sample> out = sift(it->second, field, options, &stats);
    digests[label] = {hex(fnv(it->second)), hex(fnv(out)), method_name(stats.method),
                      it->second.size(), out.size()};
  }

  void drop_input(const std::string& name) { inputs_.erase(name); }

 private:
  std::map<std::string, std::vector<Sample>> inputs_;
};

std::map<std::string, Digest> compute_all() {
  Runner run;
  const PairOrder orders[] = {PairOrder::sweep, PairOrder::random, PairOrder::shortest_first};
  const Placement placements[] = {Placement::uniform, Placement::max_slack};
  for (PairOrder order : orders) {
    for (Placement placement : placements) {
      for (int seed = 1; seed <= 3; ++seed) {
        ConstantSizing field(Domain{40 + 7.0 * seed, 30 + 3.0 * seed}, 1);
        SiftOptions options;
        options.seed = std::uint64_t(seed);
        options.order = order;
        options.placement = placement;
        run.run("const-small-" + std::to_string(seed), field, std::uint64_t(seed), options);
      }
    }
  }
  {
    const double side = std::sqrt(1e6 / 0.7);
    ConstantSizing field(Domain{side, side}, 1);
    run.run("const-1M", field, 1, {});
    run.drop_input("const-1M");
  }
  {
    const double side = std::sqrt(1e5 / 0.7);
    ConstantSizing field(Domain{side, 0.5 * side}, 0.7);
    SiftOptions options;
    options.seed = 9;
    run.run("const-100k", field, 9, options);
  }
  for (double span : {9.0, 100.0}) {
    const int columns = 300, rows = 200;
    std::vector<float> radii(std::size_t(columns) * rows);
    for (int j = 0; j < rows; ++j) {
      for (int i = 0; i < columns; ++i) {
        const double g = 0.5 + 0.5 * std::sin(0.11 * i) * std::cos(0.07 * j);
        radii[std::size_t(j) * columns + i] = float(0.5 * (1 + span * g * g * g * g));
      }
    }
    GridSizing field(columns, rows, 1.0, 1.0, radii);
    for (PairOrder order : orders) {
      for (Placement placement : placements) {
        SiftOptions options;
        options.seed = 5;
        options.order = order;
        options.placement = placement;
        run.run("var-" + std::to_string(int(span)), field, 5, options);
      }
    }
  }
  const sizing::GrayImage image =
      sizing::load_gray_image(std::string(STIPPLE_SHARED_DIR) + "/images/camera.png");
  const GridSizing field = sizing::stippling_sizing_field(image, std::sqrt(2.0), 9);
  for (PairOrder order : orders) {
    for (Placement placement : placements) {
      SiftOptions options;
      options.order = order;
      options.placement = placement;
      run.run("camera", field, 1, options);
    }
  }
  return run.digests;
}

std::map<std::string, Digest> read_digests() {
  std::map<std::string, Digest> digests;
  std::ifstream in(kDigests);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string label;
    Digest d;
    fields >> label >> d.method >> d.in >> d.out >> d.input >> d.output;
    digests[label] = d;
  }
  return digests;
}

bool sanitized_build() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#else
  return false;
#endif
}

TEST(SiftGolden, ThirtyEightConfigurationsKeepTheirBytes) {
  const std::map<std::string, Digest> now = compute_all();
  ASSERT_EQ(now.size(), 38u);
  if (std::getenv("STIPPLE_UPDATE_GOLDEN")) {
    std::ofstream out(kDigests);
    out << "# label method points_in points_out fnv1a(input) fnv1a(output) "
           "(tests/sampling/sift_golden_test.cpp)\n";
    for (const auto& [label, d] : now) {
      out << label << " " << d.method << " " << d.in << " " << d.out << " " << d.input << " "
          << d.output << "\n";
    }
    GTEST_SKIP() << "wrote " << now.size() << " digests to " << kDigests;
  }
  if (sanitized_build()) {
    EXPECT_EQ(now, compute_all()) << "sifting is not deterministic";
    GTEST_SKIP() << "sanitizer build: digests are checked by the release and debug builds";
  }
  const std::map<std::string, Digest> golden = read_digests();
  ASSERT_EQ(golden.size(), now.size()) << kDigests;
  for (const auto& [label, d] : now) {
    const auto it = golden.find(label);
    ASSERT_NE(it, golden.end()) << label << " has no golden digest";
    const Digest& g = it->second;
    ASSERT_EQ(g.input, d.input) << label << ": the sampler's output changed, not sift's";
    EXPECT_EQ(g.method, d.method) << label;
    EXPECT_EQ(g.out, d.out) << label;
    EXPECT_EQ(g.output, d.output) << label << " changed";
  }
}

}  // namespace
}  // namespace stipple
