find_package(Catch2 REQUIRED)
include(Catch)

# The reader/IO/geometry tests alone, over the reader library (VOXSCENE_READER_TESTS_ONLY,
# the sanitized build of scripts/test_sanitized.sh).
if(VOXSCENE_READER_TESTS_ONLY)
  find_package(tinyobjloader REQUIRED)
  voxscene_add_reader_library(voxscene_readers)
  target_link_libraries(voxscene_readers PRIVATE tinyobjloader::tinyobjloader)
  set(VOXSCENE_READER_TEST_SOURCES test_anchors.cpp test_upstream_anchors.cpp test_result_folder.cpp
      test_geometry.cpp test_front_reader.cpp test_voxelizer.cpp test_reader_robustness.cpp test_pickle.cpp)
  add_executable(voxscene_reader_tests ${VOXSCENE_READER_TEST_SOURCES})
  target_link_libraries(voxscene_reader_tests PRIVATE voxscene_readers Catch2::Catch2WithMain voxscene_warnings)
  target_compile_definitions(voxscene_reader_tests PRIVATE VOXSCENE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_test(NAME voxscene_reader_tests COMMAND voxscene_reader_tests --order lex)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
  set_tests_properties(voxscene_reader_tests PROPERTIES ENVIRONMENT "TMPDIR=${CMAKE_BINARY_DIR}/test-tmp")
  return()
endif()

# One test binary: every process linked to libtorch pays ~0.7 s before main.
file(GLOB VOXSCENE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(voxscene_tests ${VOXSCENE_TEST_SOURCES})
target_include_directories(voxscene_tests PRIVATE ${CMAKE_SOURCE_DIR}/src)
# torch: test_image_metrics.cpp writes a TorchScript file.
target_link_libraries(voxscene_tests PRIVATE voxscene_core Catch2::Catch2WithMain voxscene_warnings ${TORCH_LIBRARIES})
target_compile_definitions(voxscene_tests PRIVATE
  VOXSCENE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  VOXSCENE_BUILD_DIR="${CMAKE_BINARY_DIR}"
  VOXSCENE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  VOXSCENE_BINARY="$<TARGET_FILE:voxscene>")
add_dependencies(voxscene_tests voxscene)

# Every Catch2 case is its own ctest test (`ctest -N` lists them, `ctest -R NAME` runs
# one, `ctest -j2` two at a time), labelled: `unit`, `cli` (runs the voxscene binary) and
# `distributed` (several processes that talk over sockets: run one at a time). The
# environment they need is set by the suite itself (test_environment.cpp). The [.slow]
# and [.cuda] cases are hidden: build/tests/voxscene_tests "[.slow]" runs them.
catch_discover_tests(voxscene_tests TEST_SPEC "~[cli]~[durable]~[parallel]~[.]" EXTRA_ARGS --order lex --warn NoTests
  PROPERTIES LABELS unit)
catch_discover_tests(voxscene_tests TEST_SPEC "[cli]~[parallel]~[.],[durable]~[parallel]~[.]" EXTRA_ARGS --order lex --warn NoTests
  PROPERTIES LABELS cli)
catch_discover_tests(voxscene_tests TEST_SPEC "[parallel]~[.]" EXTRA_ARGS --order lex --warn NoTests
  PROPERTIES LABELS distributed RUN_SERIAL TRUE)

# The include graph keeps to the layers of docs/architecture.md.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME include_layers COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check_layers.py ${CMAKE_SOURCE_DIR})
  # ... and no function in src/ runs over 150 lines.
  add_test(NAME function_length
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check_function_length.py ${CMAKE_SOURCE_DIR})
endif()
