#pragma once
// The program's version, recorded in every output. Its one source is project(VERSION) in the
// top CMakeLists.txt.

#include <string_view>

namespace stipple::pipeline {

/// "MAJOR.MINOR.PATCH", as project(VERSION) gives it.
std::string_view version();

}  // namespace stipple::pipeline
