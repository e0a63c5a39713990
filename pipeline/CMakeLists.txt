# stipple::pipeline — photo -> drawing: gray values, sizing field, sample, sifting, edges, page,
# and the style -> settings mapping. Above sizing, renderer and styles (whose types its headers
# use, hence PUBLIC), below app; it prints nothing and picks no exit codes.
file(GLOB pipeline_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(stipple_pipeline STATIC ${pipeline_sources})
add_library(stipple::pipeline ALIAS stipple_pipeline)
target_include_directories(stipple_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stipple_pipeline PUBLIC stipple::sampling stipple::sizing stipple::renderer
                                              stipple::styles
                                       PRIVATE TBB::tbb stipple_warnings)
# The version's one source is project(VERSION) (pipeline/src/version.cpp).
target_compile_definitions(stipple_pipeline PRIVATE STIPPLE_VERSION="${PROJECT_VERSION}")
