# aamio_interop (aamio::interop): AAM documents <-> other mesh formats.
#   openmesh.h     the OpenMesh bridge (both UV layers, smoothing masks,
#                  groups, Full frames) and an OpenMesh IO module for .aam
#   mesh_formats.h formats by extension or content, and what each keeps
#   mesh_files.h   reading and writing OBJ, PLY, OFF and STL
add_library(aamio_interop
  src/openmesh_bridge.cpp
  src/openmesh_module.cpp
  src/mesh_formats.cpp
  src/format_sniff.cpp
  src/mesh_files.cpp
  src/obj_writer.cpp
  src/ply_reader.cpp
  src/off_reader.cpp
  src/obj_reader.cpp
  src/stl_reader.cpp
  src/polygon.cpp
)
add_library(aamio::interop ALIAS aamio_interop)
target_include_directories(aamio_interop PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(aamio_interop PUBLIC aamio OpenMeshCore PRIVATE fmt::fmt aam_warnings)
set_target_properties(aamio_interop PROPERTIES EXPORT_NAME interop)

install(TARGETS aamio_interop EXPORT aamioTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/aam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
