# aam_measure: surface distances (Hausdorff, mean, RMS) and UV stretch, for
# `aamopt compare`, the tests and the benchmarks. CGAL stays inside
# surface_distance.cpp; the headers are plain C++ over aamio's types.
#
# note: CGAL is found here, in this directory's scope and after every other
# package: its config appends Find modules to CMAKE_MODULE_PATH that break a
# later find_package(OpenMesh); variables set here do not leak to the parent.
find_package(CGAL REQUIRED)

add_library(aam_measure STATIC
  soup.cpp
  surface_distance.cpp
  uv_stretch.cpp
)
target_include_directories(aam_measure PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aam_measure PUBLIC aamio PRIVATE CGAL::CGAL Threads::Threads aam_warnings)
