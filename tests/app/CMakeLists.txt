# End-to-end tests through the real `stipple` binary (STIPPLE_BINARY).
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(REMOVE_ITEM tests ${CMAKE_CURRENT_SOURCE_DIR}/memory_policy_test.cpp
                       ${CMAKE_CURRENT_SOURCE_DIR}/mesh_file_test.cpp)
foreach(test ${tests})
  stipple_add_gtest(${test} E2E LIBS stipple::sampling stipple::sizing)
endforeach()

# The process's heap policy, in a process of its own (it changes malloc for good).
stipple_add_gtest(memory_policy_test.cpp LIBS stipple::sampling)
target_sources(app_memory_policy_test PRIVATE ${CMAKE_SOURCE_DIR}/app/memory_policy.cpp)
target_include_directories(app_memory_policy_test PRIVATE ${CMAKE_SOURCE_DIR}/app)

# The mesh writers of `stipple mesh`, on their own.
stipple_add_gtest(mesh_file_test.cpp LIBS stipple::sampling)
target_sources(app_mesh_file_test PRIVATE ${CMAKE_SOURCE_DIR}/app/mesh_file.cpp)
target_include_directories(app_mesh_file_test PRIVATE ${CMAKE_SOURCE_DIR}/app)
