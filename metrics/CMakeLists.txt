# stipple::metrics — how faithfully a render reproduces its photo's tone (issue 15) and colours
# (issue 16). Files come through stipple::imageio; OpenCV (blur, Sobel, resize, distance
# transform, the CIELAB blur) stays PRIVATE, so nothing that includes our headers sees its types.
find_package(OpenCV REQUIRED core imgproc)
file(GLOB metrics_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(stipple_metrics STATIC ${metrics_sources})
add_library(stipple::metrics ALIAS stipple_metrics)
target_include_directories(stipple_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(stipple_metrics SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(stipple_metrics PRIVATE stipple::imageio ${OpenCV_LIBS} stipple_warnings)
