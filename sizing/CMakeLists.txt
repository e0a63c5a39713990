# stipple::sizing — photo -> gray values -> sizing field; gray values -> edge polylines.
# Image files come through stipple::imageio (OpenImageIO loaded on demand); OpenCV stays
# PRIVATE: nothing that includes our headers sees its types.
find_package(OpenCV REQUIRED core imgproc)
file(GLOB sizing_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(stipple_sizing STATIC ${sizing_sources})
add_library(stipple::sizing ALIAS stipple_sizing)
target_include_directories(stipple_sizing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(stipple_sizing SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(stipple_sizing PUBLIC stipple::sampling stipple::imageio
                                     PRIVATE ${OpenCV_LIBS} TBB::tbb stipple_warnings)
