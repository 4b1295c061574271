# The readers (anchors in every format with .npz/.npy, OBJ, result folders, the asset
# index, 3D-FRONT houses) and the little they call, as a static library without libtorch
# or OpenVDB. Two builds use it instead of voxscene_core: the libFuzzer targets (fuzz/,
# VOXSCENE_FUZZ) and the sanitized reader tests (tests/, VOXSCENE_READER_TESTS_ONLY).
find_package(TBB CONFIG REQUIRED COMPONENTS tbb)
find_package(embree 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(nlohmann_json REQUIRED)
find_package(glm REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

# The asset index needs the voxeliser its key is derived from (and what that calls).
set(VOXSCENE_READER_SOURCES
  io/anchors.cpp io/upstream_anchors.cpp io/upstream/fields.cpp io/upstream/array_formats.cpp io/upstream/layoutgpt.cpp
  io/upstream/planner_vocabulary.cpp io/upstream/m3dlayout.cpp io/upstream/midiffusion.cpp io/pickle.cpp
  io/npy.cpp io/zip_archive.cpp io/class_table.cpp io/json_io.cpp io/atomic_file.cpp
  io/obj_io.cpp io/result_folder.cpp io/result_manifest.cpp io/future_db.cpp io/front_reader.cpp io/safe_name.cpp
  geometry/box.cpp geometry/mesh.cpp geometry/polygon.cpp geometry/squaring.cpp
  util/error.cpp io/config.cpp util/progress.cpp util/embree_device.cpp util/limits.cpp util/checksum.cpp util/random.cpp util/data_dir.cpp util/cores.cpp
  retrieve/asset_index.cpp retrieve/unit_shape.cpp
  voxel/voxelizer.cpp voxel/room_voxelizer.cpp voxel/distance_transform.cpp voxel/instance_grid.cpp scene/room_scene.cpp)
list(TRANSFORM VOXSCENE_READER_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/src/)

# voxscene_add_reader_library(NAME [extra sources...]): the library, OBJ parser not
# included (Debian's tinyobjloader, or the fuzz build's own instrumented copy).
function(voxscene_add_reader_library name)
  add_library(${name} STATIC ${VOXSCENE_READER_SOURCES} ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/include PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_compile_definitions(${name} PUBLIC
    VOXSCENE_VERSION="${PROJECT_VERSION}" VOXSCENE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(${name}
    PUBLIC glm::glm nlohmann_json::nlohmann_json spdlog::spdlog PkgConfig::LIBZIP
    PRIVATE TBB::tbb embree OpenSSL::Crypto voxscene_warnings)
endfunction()
