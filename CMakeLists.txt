cmake_minimum_required(VERSION 3.20)
project(aamopt VERSION 0.1.0 LANGUAGES CXX)

# Reads, repairs, optimizes and bakes XVR AAM meshes. The layers
# (docs/architecture.md), each using only those before it:
#   libaamio/  document model, text/binary reader and writer, document queries,
#              file I/O; interop/: OpenMesh bridge, OBJ/PLY/OFF/STL
#   host/      the filter contract (aamio::filter), registry, plugins,
#              pipelines, runs, plans (LOD chains), reports
#   filters/   the core filters and the core plugin
#   measure/   surface distances and UV stretch (CGAL), beside the layers
#   cli/       the aamopt command line, a client of the host
#   tests/ bench/ fuzz/   GoogleTest suites, benchmarks, libFuzzer target

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AAM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(AAM_BUILD_BENCH "Build the benchmarks" ON)
option(AAM_FUZZ "Build the libFuzzer target (needs clang)" OFF)
# Filter plugins are shared libraries that share libaamio with aamopt, so
# aamio is shared too (the fuzz build links everything statically).
if(AAM_FUZZ)
  set(BUILD_SHARED_LIBS OFF)
else()
  option(BUILD_SHARED_LIBS "Build libaamio as shared libraries" ON)
endif()
# Installed binaries find libaamio in ../lib; plugins find it beside them
# (build tree) or one level up (lib/aamopt/ when installed).
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../lib;$ORIGIN;$ORIGIN/..")

# Our warnings, applied per target so that third-party headers (included as
# SYSTEM) stay quiet.
add_library(aam_warnings INTERFACE)
target_compile_options(aam_warnings INTERFACE -Wall -Wextra)

# Every binary goes next to aamopt, so the host finds plugins beside itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Dependencies (Debian 12 packages; see README "Dependencies").
# note: OpenMesh must be found before CGAL, whose Find modules break it.
find_package(OpenMesh REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(libaamio)
add_subdirectory(raytrace)
add_subdirectory(image)
add_subdirectory(render)
add_subdirectory(host)
add_subdirectory(filters)
add_subdirectory(cli)
# measure/ finds CGAL, which must come after every other find_package.
add_subdirectory(measure)

# find_package(aamio) after `cmake --install`: aamio::aamio, aamio::interop,
# aamio::filter (what a plugin links).
include(CMakePackageConfigHelpers)
install(EXPORT aamioTargets NAMESPACE aamio:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aamio)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/aamioConfig.cmake.in
  ${PROJECT_BINARY_DIR}/aamioConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aamio)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/aamioConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/aamioConfig.cmake ${PROJECT_BINARY_DIR}/aamioConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aamio)

enable_testing() # also for the fuzz replay test in fuzz/
if(AAM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(AAM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(AAM_FUZZ)
  add_subdirectory(fuzz)
endif()
