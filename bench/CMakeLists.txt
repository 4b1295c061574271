# Benchmarks: programs that print a table; never timed unit tests, never in ctest.

# OpenVDB's mesh-to-solid path, the reference the voxelizer is measured against.
add_library(voxscene_openvdb_reference STATIC openvdb_reference.cpp)
target_include_directories(voxscene_openvdb_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(voxscene_openvdb_reference PRIVATE voxscene_warnings)
target_link_libraries(voxscene_openvdb_reference PUBLIC voxscene_core PRIVATE OpenVDB::openvdb TBB::tbb)

add_executable(voxscene_bench_voxelize voxelize_bench.cpp)
target_link_libraries(voxscene_bench_voxelize PRIVATE voxscene_warnings)
target_link_libraries(voxscene_bench_voxelize PRIVATE voxscene_openvdb_reference voxscene_core TBB::tbb
                      PkgConfig::LIBZIP CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)

# Its tests (tests/test_openvdb_reference.cpp, tag [bench]) compile only when this
# library's include folder is visible, so the suite still builds with the bench off.
if(TARGET voxscene_tests)
  target_link_libraries(voxscene_tests PRIVATE voxscene_openvdb_reference)
endif()

# Retrieval: EDT vs FLANN Soft Chamfer on result folders (bench/retrieve.sh).
add_executable(voxscene_bench_retrieve retrieve_bench.cpp)
target_link_libraries(voxscene_bench_retrieve PRIVATE voxscene_warnings)
target_link_libraries(voxscene_bench_retrieve PRIVATE voxscene_core CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)

# Models: VQ-VAE and LDM throughput against the measured Conv3d peak (bench/models.sh).
add_executable(voxscene_bench_models model_bench.cpp)
target_link_libraries(voxscene_bench_models PRIVATE voxscene_warnings)
target_link_libraries(voxscene_bench_models PRIVATE voxscene_core ${TORCH_LIBRARIES} CLI11::CLI11
                      nlohmann_json::nlohmann_json spdlog::spdlog)

# The block cache: extraction, SDF, encode, decode per block at K = 32 (bench/blocks.sh).
add_executable(voxscene_bench_blocks blocks_bench.cpp)
# The hand-made grids it times are the block tests' fixture.
target_include_directories(voxscene_bench_blocks PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(voxscene_bench_blocks PRIVATE voxscene_warnings)
target_link_libraries(voxscene_bench_blocks PRIVATE voxscene_core CLI11::CLI11 nlohmann_json::nlohmann_json)
