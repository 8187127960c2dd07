# aamio: the AAM document, reader and writer. No OpenMesh here, so the core
# builds, tests and fuzzes on its own.
add_library(aamio
  src/document.cpp
  src/diagnostics.cpp
  src/float_text.cpp
  src/format.cpp
  src/cursor.cpp
  src/reader.cpp
  src/writer.cpp
  src/check_document.cpp
  src/file_io.cpp
  src/filter.cpp
)
add_library(aamio::aamio ALIAS aamio)
target_include_directories(aamio PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(aamio PRIVATE aam_warnings)
set_target_properties(aamio PROPERTIES EXPORT_NAME aamio)

# aamio_openmesh: AAM objects <-> OpenMesh triangle meshes, and an OpenMesh IO
# module so OpenMesh::IO::read_mesh/write_mesh understand .aam.
add_library(aamio_openmesh
  src/openmesh_bridge.cpp
  src/openmesh_module.cpp
)
add_library(aamio::openmesh ALIAS aamio_openmesh)
target_link_libraries(aamio_openmesh PUBLIC aamio OpenMeshCore PRIVATE aam_warnings)
set_target_properties(aamio_openmesh PROPERTIES EXPORT_NAME openmesh)

# find_package(aamio) -> aamio::aamio, aamio::openmesh
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS aamio aamio_openmesh aam_warnings EXPORT aamioTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/aam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT aamioTargets NAMESPACE aamio:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aamio)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/aamioConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/aamioConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aamio)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/aamioConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/aamioConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/aamioConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aamio)
