# An aamopt filter plugin built outside the aamopt tree, against the
# installed aamio package. Copy this directory to start your own:
#
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/aamio/is/installed
#   cmake --build build
#   AAMOPT_PLUGIN_PATH=$PWD/build aamopt filters      # lists "measure"
#   AAMOPT_PLUGIN_PATH=$PWD/build aamopt optimize scene.aam -o out.aam --filter measure:scale=0.01
#
# or `cmake --install build --prefix <aamopt's prefix>` to put it into
# lib/aamopt/, where an installed aamopt looks without AAMOPT_PLUGIN_PATH.
cmake_minimum_required(VERSION 3.20)
project(aamopt_measure_plugin LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(aamio REQUIRED)

# The host loads files named aamopt_filter_<name>.so: a MODULE library (not
# linked by anyone, only dlopen'ed) without the "lib" prefix. Hidden
# visibility leaves AAM_DECLARE_PLUGIN's entry point as the one export.
add_library(aamopt_filter_measure MODULE measure.cpp)
set_target_properties(aamopt_filter_measure PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
target_link_libraries(aamopt_filter_measure PRIVATE aamio::filter)

include(GNUInstallDirs)
install(TARGETS aamopt_filter_measure LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/aamopt)
