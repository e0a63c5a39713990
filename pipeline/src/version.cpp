#include "stipple/pipeline/version.hpp"

namespace stipple::pipeline {

// STIPPLE_VERSION is defined by pipeline/CMakeLists.txt from PROJECT_VERSION.
std::string_view version() {
  return STIPPLE_VERSION;
}

}  // namespace stipple::pipeline
