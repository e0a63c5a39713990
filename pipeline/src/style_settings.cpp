#include "stipple/pipeline/style_settings.hpp"

#include <string>

#include "stipple/pipeline/version.hpp"
#include "stipple/styles/load.hpp"

namespace stipple::pipeline {

RenderSettings settings_from_style(const styles::Style& style, RenderSettings s) {
  s.style = style;
  s.metadata.emplace_back("stipple:style", styles::to_toml(style, {.standalone = true}));
  s.metadata.emplace_back("stipple:seed", std::to_string(style.sampling.seed));
  s.metadata.emplace_back("stipple:version", std::string(version()));
  return s;
}

}  // namespace stipple::pipeline
