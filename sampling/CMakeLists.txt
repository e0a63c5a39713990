# stipple::sampling — the pure geometry core. Depends on the standard library, CGAL and oneTBB
# (the sampler's read-only loops run in parallel, with results independent of the threads).
file(GLOB sampling_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(stipple_sampling STATIC ${sampling_sources})
add_library(stipple::sampling ALIAS stipple_sampling)
target_include_directories(stipple_sampling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stipple_sampling PRIVATE CGAL::CGAL TBB::tbb stipple_warnings)
