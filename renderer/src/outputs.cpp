#include "stipple/renderer/outputs.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <numeric>
#include <thread>
#include <vector>

#include "stipple/renderer/atomic_output.hpp"
#include "stipple/renderer/writers.hpp"

namespace stipple::renderer {

namespace fs = std::filesystem;

void write_outputs(const Drawing& drawing, const Page& page, const OutputOptions& options,
                   std::span<const fs::path> outputs, std::size_t threads) {
  std::vector<OutputFormat> formats;
  formats.reserve(outputs.size());
  for (const fs::path& target : outputs) formats.push_back(output_format(target));

  auto cost_rank = [&](std::size_t i) {
    switch (formats[i]) {
      case OutputFormat::pdf:
        return 0;
      case OutputFormat::raster:
        return 1;
      case OutputFormat::svg:
      case OutputFormat::gcode:
        return 2;
    }
    return 3;
  };
  std::vector<std::size_t> by_cost(outputs.size());
  std::iota(by_cost.begin(), by_cost.end(), std::size_t(0));
  std::stable_sort(by_cost.begin(), by_cost.end(),
                   [&](std::size_t a, std::size_t b) { return cost_rank(a) < cost_rank(b); });

  std::vector<std::exception_ptr> failures(outputs.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k; (k = next++) < outputs.size();) {
      const std::size_t i = by_cost[k];
      try {
        if (formats[i] == OutputFormat::gcode) {
          write_gcode(drawing, page, outputs[i], options.gcode);  // atomic by itself
        } else {
          write_atomically(outputs[i], [&](const fs::path& temporary) {
            write_drawing(drawing, page, temporary, formats[i], options.svg);
          });
        }
      } catch (...) {
        failures[i] = std::current_exception();
      }
    }
  };
  const std::size_t workers =
      std::clamp<std::size_t>(threads, 1, std::max<std::size_t>(1, outputs.size()));
  {
    std::vector<std::jthread> pool;
    for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(work);
    work();
  }
  for (const auto& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
}

}  // namespace stipple::renderer
