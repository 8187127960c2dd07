# aamio_interop (aamio::interop): AAM documents <-> other mesh formats.
#   openmesh.h     the OpenMesh bridge (both UV layers, smoothing masks,
#                  groups, Full frames) and an OpenMesh IO module for .aam
#   mesh_formats.h formats by extension or content, and what each keeps
#   mesh_files.h   reading and writing OBJ, PLY, OFF and STL
#   gltf.h         glTF 2.0 out and in (plain, quantized, Draco, meshopt)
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
  src/gltf_writer.cpp
  src/gltf_write_geometry.cpp
  src/gltf_write_buffers.cpp
  src/gltf_write_materials.cpp
  src/gltf_write_draco.cpp
  src/gltf_reader.cpp
  src/gltf_read_json.cpp
  src/gltf_read_container.cpp
  src/gltf_read_accessors.cpp
  src/gltf_read_meshopt.cpp
  src/gltf_read_draco.cpp
  src/gltf_read_primitive.cpp
  src/gltf_read_materials.cpp
  src/gltf_read_smoothing.cpp
)
add_library(aamio::interop ALIAS aamio_interop)
target_include_directories(aamio_interop PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# glTF: nlohmann-json for the JSON, Draco (1.5.5: encoder and decoder) and
# meshoptimizer (0.18: the vertex/index codecs of EXT_meshopt_compression).
find_package(nlohmann_json REQUIRED)
find_package(draco REQUIRED GLOBAL) # GLOBAL: tests decode with it too
find_package(meshoptimizer REQUIRED GLOBAL)
target_link_libraries(aamio_interop PUBLIC aamio OpenMeshCore
  PRIVATE fmt::fmt aam_warnings nlohmann_json::nlohmann_json draco::draco meshoptimizer::meshoptimizer)
set_target_properties(aamio_interop PROPERTIES EXPORT_NAME interop)

install(TARGETS aamio_interop EXPORT aamioTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/aam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
