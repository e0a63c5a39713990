cmake_minimum_required(VERSION 3.25)
project(stipple VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STIPPLE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STIPPLE_BUILD_TESTS "Build the tests" ON)
option(STIPPLE_BUILD_BENCH "Build the benchmarks" ON)
option(STIPPLE_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang only; the fuzz preset)"
       OFF)

# Warnings for our own targets only (CGAL and friends are included as system headers).
add_library(stipple_warnings INTERFACE)
target_compile_options(stipple_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                  -Wnon-virtual-dtor -Wno-unused-parameter)
if(STIPPLE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# CGAL: header-only on Debian 12 (5.5); keep it behind a few translation units in sampling/.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)

# Dependencies point one way: app -> pipeline -> sizing, renderer, styles -> sampling (sizing
# and renderer also use imageio). Every module is required: a missing one fails here.
add_subdirectory(sampling)
add_subdirectory(imageio)
add_subdirectory(sizing)
add_subdirectory(renderer)
add_subdirectory(styles)
add_subdirectory(metrics)
add_subdirectory(pipeline)
add_subdirectory(app)

if(STIPPLE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STIPPLE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(STIPPLE_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
