# aamio: the AAM document, reader and writer, document queries and file I/O.
# No OpenMesh here, so the core builds, tests and fuzzes on its own; the
# other mesh formats and the OpenMesh bridge are in interop/ (aamio::interop).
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
  src/queries.cpp
  src/texture_files.cpp
)
add_library(aamio::aamio ALIAS aamio)
target_include_directories(aamio PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(aamio PRIVATE aam_warnings)
set_target_properties(aamio PROPERTIES EXPORT_NAME aamio)

# find_package(aamio) gives aamio::aamio, aamio::interop and aamio::filter
# (host/); the package files are written by the top-level CMakeLists.txt.
include(GNUInstallDirs)
install(TARGETS aamio aam_warnings EXPORT aamioTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/aam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

add_subdirectory(interop)
