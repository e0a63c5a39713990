# Benchmarks print figures (points per second, bytes per point, ratios); they are not tests.
# Every bench/<name>.cpp is one executable `bench_<name>`; they call the libraries directly.
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${benches})
  get_filename_component(name ${source} NAME_WE)
  add_executable(bench_${name} ${source})
  target_link_libraries(bench_${name} PRIVATE stipple::pipeline stipple::renderer stipple::sizing
                                              stipple::metrics stipple::sampling TBB::tbb
                                              stipple_warnings)
  target_include_directories(bench_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(bench_${name} PRIVATE
    STIPPLE_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared" STIPPLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
# The render figures are those of the command: the same heap policy as `stipple` (app/main.cpp).
target_sources(bench_render PRIVATE ${CMAKE_SOURCE_DIR}/app/memory_policy.cpp)
target_include_directories(bench_render PRIVATE ${CMAKE_SOURCE_DIR}/app)
# bench_batch times the `stipple` command itself, process starts included, as a user runs it.
target_compile_definitions(bench_batch PRIVATE STIPPLE_BINARY="$<TARGET_FILE:stipple>")
add_dependencies(bench_batch stipple)
