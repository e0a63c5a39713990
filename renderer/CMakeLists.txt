# stipple::renderer — one list of dots and strokes, several writers (rasters: dots by our own
# exact-area rasterizer, edges by Cairo, PNG encoded with zlib, TIFF/... through stipple::imageio;
# SVG streamed by hand; PDF through Cairo), and write_outputs, which writes one drawing to
# several files side by side, each atomically. Libraries stay PRIVATE.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(ZLIB REQUIRED)
# A glob, so that more writers and plots (src/plot*.cpp) can be added without editing this.
file(GLOB renderer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(stipple_renderer STATIC ${renderer_sources})
add_library(stipple::renderer ALIAS stipple_renderer)
target_include_directories(stipple_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stipple_renderer PUBLIC stipple::sampling
                                       PRIVATE PkgConfig::CAIRO stipple::imageio ZLIB::ZLIB
                                               Threads::Threads stipple_warnings)
