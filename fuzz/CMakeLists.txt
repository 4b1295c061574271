# libFuzzer targets for the readers (scripts/fuzz.sh; configure with VOXSCENE_FUZZ=ON and
# clang in a build folder of their own). The reader sources and the little they call are
# compiled here into voxscene_readers with the fuzzer's coverage and ASan/UBSan; no
# reader needs libtorch or OpenVDB, so neither is found, compiled or linked.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VOXSCENE_FUZZ needs clang for libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()

find_package(TBB CONFIG REQUIRED COMPONENTS tbb)
find_package(embree 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(nlohmann_json REQUIRED)
find_package(glm REQUIRED)
find_package(spdlog REQUIRED)

# UB aborts (no recovery) so that libFuzzer keeps the input as a crash.
set(VOXSCENE_FUZZ_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

# Readers: anchors (native and upstream, with .npz/.npy), OBJ, result folders, the asset
# index; the rest is what they call (class tables, JSON helpers, geometry, config, and
# for the index the voxeliser its key is derived from).
set(VOXSCENE_READER_SOURCES
  io/anchors.cpp io/upstream_anchors.cpp io/class_table.cpp io/json_io.cpp io/atomic_file.cpp
  io/obj_io.cpp io/result_folder.cpp io/future_db.cpp
  geometry/box.cpp geometry/mesh.cpp geometry/polygon.cpp
  util/error.cpp util/config.cpp util/progress.cpp util/embree_device.cpp
  retrieve/asset_index.cpp retrieve/unit_shape.cpp
  voxel/voxelizer.cpp voxel/room_voxelizer.cpp voxel/instance_grid.cpp scene/room_scene.cpp)
list(TRANSFORM VOXSCENE_READER_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/src/)
add_library(voxscene_readers STATIC ${VOXSCENE_READER_SOURCES} tinyobjloader_impl.cpp)
target_include_directories(voxscene_readers PUBLIC ${CMAKE_SOURCE_DIR}/include PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(voxscene_readers PUBLIC
  VOXSCENE_VERSION="${PROJECT_VERSION}" VOXSCENE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(voxscene_readers PUBLIC ${VOXSCENE_FUZZ_SANITIZE} -fsanitize=fuzzer-no-link -g)
target_link_options(voxscene_readers PUBLIC ${VOXSCENE_FUZZ_SANITIZE})
target_link_libraries(voxscene_readers
  PUBLIC glm::glm nlohmann_json::nlohmann_json spdlog::spdlog PkgConfig::LIBZIP
  PRIVATE TBB::tbb embree)

foreach(target fuzz_anchors fuzz_npz fuzz_npy fuzz_obj fuzz_result fuzz_asset_index)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE voxscene_readers)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# Seeds the fixtures do not provide (npz, objects.json, an index); a plain program.
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE voxscene_readers)
