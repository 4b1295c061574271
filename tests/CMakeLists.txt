find_package(Catch2 REQUIRED)
include(Catch)

# One test binary: every process linked to libtorch pays ~0.7 s before main.
file(GLOB VOXSCENE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(voxscene_tests ${VOXSCENE_TEST_SOURCES})
target_include_directories(voxscene_tests PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(voxscene_tests PRIVATE voxscene_core Catch2::Catch2WithMain)
target_compile_definitions(voxscene_tests PRIVATE
  VOXSCENE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  VOXSCENE_BINARY="$<TARGET_FILE:voxscene>")
add_dependencies(voxscene_tests voxscene)

# One ctest entry runs the whole (non-slow) suite; tags filter inside Catch2.
add_test(NAME voxscene_tests COMMAND voxscene_tests --order lex)

# Each build folder gets its own scratch space, so suites of different builds running at
# once never share temporary paths.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
set_tests_properties(voxscene_tests PROPERTIES ENVIRONMENT "TMPDIR=${CMAKE_BINARY_DIR}/test-tmp")
