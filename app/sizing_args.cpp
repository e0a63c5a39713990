#include "sizing_args.hpp"

#include <cstdio>

#include "command.hpp"
#include "stipple/sizing/gray_image.hpp"
#include "stipple/sizing/stippling_sizing.hpp"

namespace stipple::app {

void add_sizing_options(CLI::App& command, SizingArgs& args) {
  command.add_option("--sizing", args.image,
                     "Sample the stippling field of this image (domain = image in pixels)");
  command.add_option("--rmin", args.rmin, "Smallest disk radius in pixels (default sqrt 2)");
  command.add_option("--contrast", args.contrast, "A in r = rmin (1 + A g^2) (default 9)");
}

void require_positive(const std::string& option, double v, bool allow_zero) {
  if (std::isfinite(v) && (v > 0 || (allow_zero && v == 0))) return;
  char message[160];
  std::snprintf(message, sizeof message, "%s must be a finite number %s, got %g",
                option.c_str(), allow_zero ? ">= 0" : "> 0", v);
  throw CommandError(exit_usage, message);
}

std::unique_ptr<SizingField> load_sizing_field(const SizingArgs& args) {
  require_positive("--rmin", args.rmin);
  require_positive("--contrast", args.contrast, true);
  try {
    const sizing::GrayImage gray = sizing::load_gray_image(args.image);
    return std::make_unique<GridSizing>(
        sizing::stippling_sizing_field(gray, args.rmin, args.contrast));
  } catch (const sizing::ImageError& e) {
    throw CommandError(exit_input, e.what());
  }
}

}  // namespace stipple::app
