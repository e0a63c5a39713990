#include "sizing_args.hpp"

#include <cstdio>

#include "command.hpp"
#include "stipple/pipeline/photo_sizing.hpp"
#include "stipple/pipeline/render_settings.hpp"
#include "stipple/pipeline/style_settings.hpp"
#include "stipple/sizing/gray_image.hpp"
#include "stipple/styles/load.hpp"

namespace stipple::app {

void add_sizing_options(CLI::App& command, SizingArgs& args) {
  command.add_option("--sizing", args.image,
                     "Sample the stippling field of this image (domain = image in pixels)");
  command.add_option("--rmin", args.rmin,
                     "Smallest disk radius in pixels (default: the default style's spacing)");
  command.add_option("--contrast", args.contrast,
                     "A in r = rmin (1 + A g^2) (default: the default style's tone.contrast)");
}

void require_positive(const std::string& option, double v, bool allow_zero) {
  if (std::isfinite(v) && (v > 0 || (allow_zero && v == 0))) return;
  char message[160];
  std::snprintf(message, sizeof message, "%s must be a finite number %s, got %g", option.c_str(),
                allow_zero ? ">= 0" : "> 0", v);
  throw CommandError(exit_usage, message);
}

std::unique_ptr<SizingField> load_sizing_field(const SizingArgs& args) {
  if (args.rmin) require_positive("--rmin", *args.rmin);
  if (args.contrast) require_positive("--contrast", *args.contrast, true);
  // The field `stipple render PHOTO --rmin R --contrast A` samples: the default style's
  // settings (tone matching included), then the flags' rmin and contrast.
  pipeline::RenderSettings settings =
      pipeline::settings_from_style(styles::load_style(styles::default_style_name));
  if (args.rmin) settings.rmin = *args.rmin;
  if (args.contrast) settings.style.tone.contrast = *args.contrast;
  try {
    return std::make_unique<GridSizing>(pipeline::photo_sizing_field(args.image, settings));
  } catch (const sizing::ImageError& e) {
    throw CommandError(exit_input, e.what());
  }
}

}  // namespace stipple::app
