cmake_minimum_required(VERSION 3.20)
project(aamopt VERSION 0.1.0 LANGUAGES CXX)

# Reads, repairs, optimizes and bakes XVR AAM meshes. Layout:
#   libaamio/  document model, text/binary reader and writer, OpenMesh bridge
#   filters/   filter plugins run by the aamopt host
#   cli/       the aamopt command line (a thin layer over the libraries)
#   measure/   surface distances and UV stretch (CGAL), for compare, tests, benchmarks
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
add_subdirectory(filters)
add_subdirectory(cli)
# measure/ finds CGAL, which must come after every other find_package.
add_subdirectory(measure)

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
