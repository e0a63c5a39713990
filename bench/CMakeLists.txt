# Benchmarks print figures (points per second, bytes per point, ratios); they are not tests.
# Every bench/<name>.cpp is one executable `bench_<name>`.
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${benches})
  get_filename_component(name ${source} NAME_WE)
  add_executable(bench_${name} ${source})
  target_link_libraries(bench_${name} PRIVATE stipple::sampling stipple::metrics TBB::tbb
                                              stipple_warnings)
  target_include_directories(bench_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(bench_${name} PRIVATE
    STIPPLE_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared" STIPPLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    STIPPLE_BINARY="$<TARGET_FILE:stipple>")
  foreach(lib sizing renderer styles)
    if(TARGET stipple::${lib})
      target_link_libraries(bench_${name} PRIVATE stipple::${lib})
    endif()
  endforeach()
endforeach()
