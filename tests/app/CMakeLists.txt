# End-to-end tests through the real `stipple` binary (STIPPLE_BINARY).
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test ${tests})
  stipple_add_gtest(${test} E2E LIBS stipple::sampling stipple::sizing)
endforeach()
