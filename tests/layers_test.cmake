# ctest layers: the include rules of docs/architecture.md, checked on every
# source file. The build enforces most of them already (a target has only
# the include directories of the layers below it); this names the rule a
# stray include breaks, including the ones an include directory cannot
# express (libaamio's core and its interop share the aam/ prefix).
#
#   layer              may include (besides the C++ and system headers)
#   libaamio core      its own headers
#   libaamio/interop   libaamio core, OpenMesh; for glTF: Draco,
#                      meshoptimizer, nlohmann-json
#   host               libaamio core
#   filters            libaamio core, the filter contract (aam/filter.h,
#                      aam/filter_binding.h), aam/core_filter_names.h,
#                      meshoptimizer
#                      and, for the baker: raytrace, image, TBB, CGAL
#                      (in bake/chart_param.cpp only)
#   measure            libaamio core, CGAL
#   raytrace           Embree only (nothing of aamopt)
#   image              libaamio core (Status), libpng, stb
#   render             libaamio core, raytrace, image, TBB
#   cli                libaamio (core and interop), host, measure, image,
#                      render, aam/core_filter_names.h; never a filter's
#                      header
#
# A quoted include must name a file of the including layer's own directory
# (cli may also quote measure's headers). Run as:
#   cmake -DSOURCE_DIR=... -P layers_test.cmake
cmake_minimum_required(VERSION 3.20)

set(core_headers aamio.h document.h diagnostics.h queries.h hash.h)
set(interop_headers openmesh.h mesh_formats.h mesh_files.h gltf.h)
set(contract_headers filter.h filter_binding.h)

set(failures "")

# check_layer(NAME DIRS d... ALLOW_AAM h... ALLOW_HOST on|off ALLOW_SUB d... QUOTE_DIRS d...
#             FORBID regex...)
# ALLOW_SUB: the <aam/DIR/...> headers of the utility libraries it may use
# (image, render).
function(check_layer name)
  cmake_parse_arguments(L "" "ALLOW_HOST" "DIRS;ALLOW_AAM;ALLOW_SUB;QUOTE_DIRS;FORBID" ${ARGN})
  set(found "")
  foreach(dir ${L_DIRS})
    file(GLOB_RECURSE sources ${SOURCE_DIR}/${dir}/*.h ${SOURCE_DIR}/${dir}/*.cpp ${SOURCE_DIR}/${dir}/*.def)
    foreach(src ${sources})
      # interop is a layer of its own below libaamio/.
      if(name STREQUAL "libaamio core" AND src MATCHES "/libaamio/interop/")
        continue()
      endif()
      file(STRINGS ${src} lines REGEX "^[ \t]*#[ \t]*include")
      file(RELATIVE_PATH rel ${SOURCE_DIR} ${src})
      get_filename_component(src_dir ${src} DIRECTORY)
      foreach(line ${lines})
        if(line MATCHES "#[ \t]*include[ \t]*<aam/host/([^>]+)>")
          if(NOT L_ALLOW_HOST)
            list(APPEND found "${rel}: ${name} must not include the host (<aam/host/${CMAKE_MATCH_1}>)")
          endif()
        elseif(line MATCHES "#[ \t]*include[ \t]*<aam/([a-z_]+)/[^>]+>")
          set(sub ${CMAKE_MATCH_1})
          if(NOT sub IN_LIST L_ALLOW_SUB)
            list(APPEND found "${rel}: ${name} must not include <aam/${sub}/...>")
          endif()
        elseif(line MATCHES "#[ \t]*include[ \t]*<aam/([^>/]+)>")
          set(h ${CMAKE_MATCH_1})
          if(NOT h IN_LIST L_ALLOW_AAM)
            list(APPEND found "${rel}: ${name} must not include <aam/${h}>")
          endif()
        elseif(line MATCHES "#[ \t]*include[ \t]*\"([^\"]+)\"")
          set(q ${CMAKE_MATCH_1})
          set(ok FALSE)
          foreach(qdir ${src_dir} ${L_QUOTE_DIRS})
            if(EXISTS ${qdir}/${q})
              set(ok TRUE)
            endif()
          endforeach()
          # Files of the layer's own tree, reached from its root (filters:
          # "common/remap.h" from filters/simplify/).
          foreach(dir2 ${L_DIRS})
            if(EXISTS ${SOURCE_DIR}/${dir2}/${q})
              set(ok TRUE)
            endif()
          endforeach()
          if(NOT ok)
            list(APPEND found "${rel}: ${name} includes \"${q}\", which is not one of its own files")
          endif()
        endif()
        foreach(re ${L_FORBID})
          if(line MATCHES "${re}")
            list(APPEND found "${rel}: ${name} must not include what '${re}' matches: ${line}")
          endif()
        endforeach()
      endforeach()
    endforeach()
  endforeach()
  set(failures ${failures} ${found} PARENT_SCOPE)
endfunction()

check_layer("libaamio core" DIRS libaamio ALLOW_AAM ${core_headers} ALLOW_HOST OFF FORBID "OpenMesh/" "CGAL/")
check_layer("interop" DIRS libaamio/interop ALLOW_AAM ${core_headers} ${interop_headers} ALLOW_HOST OFF
  FORBID "CGAL/")
check_layer("host" DIRS host ALLOW_AAM ${core_headers} ${contract_headers} ALLOW_HOST ON
  FORBID "OpenMesh/" "CGAL/")
check_layer("filters" DIRS filters ALLOW_AAM ${core_headers} ${contract_headers} core_filter_names.h raytrace.h
  ALLOW_HOST OFF ALLOW_SUB image FORBID "OpenMesh/")
check_layer("measure" DIRS measure ALLOW_AAM ${core_headers} ALLOW_HOST OFF)
check_layer("raytrace" DIRS raytrace ALLOW_AAM raytrace.h ALLOW_HOST OFF FORBID "OpenMesh/" "CGAL/")
check_layer("image" DIRS image ALLOW_AAM ${core_headers} ALLOW_HOST OFF ALLOW_SUB image FORBID "OpenMesh/" "CGAL/")
check_layer("render" DIRS render ALLOW_AAM ${core_headers} raytrace.h ALLOW_HOST OFF ALLOW_SUB image render
  FORBID "OpenMesh/" "CGAL/")
check_layer("cli" DIRS cli ALLOW_AAM ${core_headers} ${interop_headers} ${contract_headers} core_filter_names.h
  ALLOW_HOST ON ALLOW_SUB image render QUOTE_DIRS ${SOURCE_DIR}/measure FORBID "OpenMesh/" "CGAL/" "raytrace")

# CGAL in the filters layer: only the baker's chart parameterization.
file(GLOB_RECURSE filter_sources ${SOURCE_DIR}/filters/*.h ${SOURCE_DIR}/filters/*.cpp)
foreach(src ${filter_sources})
  if(src MATCHES "/filters/bake/chart_param.cpp$")
    continue()
  endif()
  file(STRINGS ${src} cgal REGEX "^[ \t]*#[ \t]*include[ \t]*<CGAL/")
  if(cgal)
    file(RELATIVE_PATH rel ${SOURCE_DIR} ${src})
    list(APPEND failures "${rel}: only filters/bake/chart_param.cpp includes CGAL in the filters layer")
  endif()
endforeach()

if(failures)
  list(JOIN failures "\n" text)
  message(FATAL_ERROR "layer rules broken (docs/architecture.md):\n${text}")
endif()
message(STATUS "layers: every include follows docs/architecture.md")
