cmake_minimum_required(VERSION 3.25)
project(voxscene VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# One warning set for every target of every build. CI fails on any warning (setup.sh's
# VOXSCENE_FAIL_ON_WARNINGS); -DVOXSCENE_WERROR=ON makes them errors in a build of yours.
option(VOXSCENE_WERROR "Treat compiler warnings as errors" OFF)
add_library(voxscene_warnings INTERFACE)
target_compile_options(voxscene_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter
                       $<$<BOOL:${VOXSCENE_WERROR}>:-Werror>)

# The fuzz build (fuzz/, scripts/fuzz.sh) is a separate clang build of the readers only.
option(VOXSCENE_FUZZ "Build only the libFuzzer targets of the readers (clang; fuzz/)" OFF)
if(VOXSCENE_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

# ASan + UBSan for the whole build (scripts/test_sanitized.sh, build folder build-asan).
# Only our code is instrumented; libtorch, OpenVDB and the other Debian libraries are not.
option(VOXSCENE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(VOXSCENE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The sanitized reader tests (scripts/test_sanitized.sh): the reader library of
# cmake/readers.cmake and the reader/IO/geometry tests, without libtorch.
option(VOXSCENE_READER_TESTS_ONLY "Build only the readers and their Catch2 tests (no libtorch)" OFF)
if(VOXSCENE_READER_TESTS_ONLY)
  include(cmake/readers.cmake)
  enable_testing()
  add_subdirectory(tests)
  return()
endif()

# Order matters: TBB before OpenVDB; OpenVDB ships only a Find module.
find_package(Torch REQUIRED)
find_package(TBB CONFIG REQUIRED COMPONENTS tbb)
list(APPEND CMAKE_MODULE_PATH "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB")
find_package(OpenVDB REQUIRED COMPONENTS openvdb)
find_package(embree 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(tinyobjloader REQUIRED)
# libzip's CMake config names tools Debian ships separately; pkg-config is enough.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(nlohmann_json REQUIRED)
find_package(glm REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(flann REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# MuJoCo (libmujoco-dev) runs `voxscene simulate`; without it everything else builds and
# the command says how to get it.
find_package(mujoco CONFIG QUIET)
if(mujoco_FOUND)
  # Debian's config names /usr/include/libqhull_r/, which only libqhull-dev installs and
  # MuJoCo's public headers do not include: keep the include folders that exist.
  get_target_property(_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(_mujoco_existing "")
  foreach(_dir IN LISTS _mujoco_includes)
    if(EXISTS "${_dir}")
      list(APPEND _mujoco_existing "${_dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mujoco_existing}")
endif()

# The core library: every subcommand is a call into it. Sources are globbed so that
# a new concept is a new file pair, nothing else to edit.
file(GLOB_RECURSE VOXSCENE_CORE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER VOXSCENE_CORE_SOURCES EXCLUDE REGEX "/src/cli/")
add_library(voxscene_core STATIC ${VOXSCENE_CORE_SOURCES})
target_include_directories(voxscene_core PUBLIC include PRIVATE src)
target_compile_definitions(voxscene_core PUBLIC VOXSCENE_VERSION="${PROJECT_VERSION}")
# The source tree is named in one file (util/data_dir.cpp): the other objects do not
# depend on where the clone is, so ccache serves them across clones.
set_source_files_properties(src/util/data_dir.cpp PROPERTIES
  COMPILE_DEFINITIONS VOXSCENE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(voxscene_core
  PUBLIC glm::glm nlohmann_json::nlohmann_json spdlog::spdlog
  PRIVATE voxscene_warnings ${TORCH_LIBRARIES} OpenVDB::openvdb TBB::tbb embree TinyGLTF::TinyGLTF
          tinyobjloader::tinyobjloader PkgConfig::LIBZIP flann::flann_cpp OpenImageIO::OpenImageIO
          OpenSSL::Crypto)
if(mujoco_FOUND)
  target_link_libraries(voxscene_core PRIVATE mujoco::mujoco)
  set_property(SOURCE src/physics/mujoco_engine.cpp APPEND PROPERTY COMPILE_DEFINITIONS VOXSCENE_HAVE_MUJOCO)
  message(STATUS "voxscene: MuJoCo ${mujoco_VERSION}: simulate is built")
else()
  message(STATUS "voxscene: MuJoCo not found (apt-get install libmujoco-dev): simulate will say so")
endif()

# The binary: thin subcommands over the core.
file(GLOB VOXSCENE_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(voxscene ${VOXSCENE_CLI_SOURCES})
target_include_directories(voxscene PRIVATE src)
target_link_libraries(voxscene PRIVATE voxscene_core CLI11::CLI11 voxscene_warnings)

# `cmake --install build --prefix P`: P/bin/voxscene finds the shipped files in
# P/share/voxscene (util/data_dir.h), with or without the source and build folders.
include(GNUInstallDirs)
install(TARGETS voxscene RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY configs DESTINATION ${CMAKE_INSTALL_DATADIR}/voxscene)
install(DIRECTORY data/models data/examples DESTINATION ${CMAKE_INSTALL_DATADIR}/voxscene/data)
install(DIRECTORY data/web DESTINATION ${CMAKE_INSTALL_DATADIR}/voxscene/data OPTIONAL)  # setup.sh: npm's three
install(FILES docs/formats.md README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/voxscene/docs)

option(VOXSCENE_BUILD_TESTS "Build the Catch2 suite" ON)
if(VOXSCENE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

option(VOXSCENE_BUILD_BENCH "Build the benchmarks" ON)
if(VOXSCENE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
