# The `stipple` command line: the only place that prints or picks exit codes.
# Commands live one per file (cmd_*.cpp) and register themselves (command.hpp).
find_package(CLI11 REQUIRED)
file(GLOB app_lib_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM app_lib_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)

# Commands are an OBJECT library so their static registrations are always linked in.
add_library(stipple_app OBJECT ${app_lib_sources})
target_include_directories(stipple_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stipple_app PUBLIC stipple::pipeline stipple::renderer stipple::styles
                                         stipple::sizing stipple::metrics stipple::sampling
                                         CLI11::CLI11 TBB::tbb
                                  PRIVATE stipple_warnings)

add_executable(stipple main.cpp)
target_link_libraries(stipple PRIVATE stipple_app stipple_warnings)
