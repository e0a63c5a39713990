# End-to-end tests of `stipple render` through the real binary; Chromium renders the SVG and
# pdftoppm the PDF when they are installed (scripts/setup.sh --test).
find_package(OpenImageIO CONFIG REQUIRED)
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test ${tests})
  stipple_add_gtest(${test} E2E LIBS stipple::sampling OpenImageIO::OpenImageIO)
  get_filename_component(name ${test} NAME_WE)
  target_include_directories(render_${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/sizing)
endforeach()
