# libFuzzer targets for the readers (scripts/fuzz.sh; configure with VOXSCENE_FUZZ=ON and
# clang in a build folder of their own). The reader library (cmake/readers.cmake) is
# compiled here with the fuzzer's coverage and ASan/UBSan; no reader needs libtorch, and
# only the VDB target links OpenVDB.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VOXSCENE_FUZZ needs clang for libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()

include(${CMAKE_SOURCE_DIR}/cmake/readers.cmake)

# UB aborts (no recovery) so that libFuzzer keeps the input as a crash.
set(VOXSCENE_FUZZ_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

voxscene_add_reader_library(voxscene_readers tinyobjloader_impl.cpp)
target_compile_options(voxscene_readers PUBLIC ${VOXSCENE_FUZZ_SANITIZE} -fsanitize=fuzzer-no-link -g)
target_link_options(voxscene_readers PUBLIC ${VOXSCENE_FUZZ_SANITIZE})

foreach(target fuzz_anchors fuzz_npz fuzz_npy fuzz_pickle fuzz_obj fuzz_result fuzz_asset_index fuzz_layoutgpt_prompt)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE voxscene_readers)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# The VDB reader: our vdb_io.cpp instrumented, over Debian's OpenVDB (not instrumented).
list(APPEND CMAKE_MODULE_PATH "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB")
find_package(OpenVDB REQUIRED COMPONENTS openvdb)
add_executable(fuzz_vdb fuzz_vdb.cpp ${CMAKE_SOURCE_DIR}/src/voxel/vdb_io.cpp)
target_link_libraries(fuzz_vdb PRIVATE voxscene_readers OpenVDB::openvdb TBB::tbb)
# Not OpenVDB's header templates (the file says why).
target_compile_options(fuzz_vdb PRIVATE -fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/openvdb_ignorelist.txt)
target_link_options(fuzz_vdb PRIVATE -fsanitize=fuzzer)

# Seeds the fixtures do not provide (npz, objects.json, an index); a plain program.
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE voxscene_readers)
target_include_directories(make_seeds PRIVATE ${CMAKE_SOURCE_DIR}/tests)
