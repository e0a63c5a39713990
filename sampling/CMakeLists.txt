# stipple::sampling — the pure geometry core. Depends on the standard library and CGAL only.
file(GLOB sampling_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(stipple_sampling STATIC ${sampling_sources})
add_library(stipple::sampling ALIAS stipple_sampling)
target_include_directories(stipple_sampling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stipple_sampling PRIVATE CGAL::CGAL stipple_warnings)
