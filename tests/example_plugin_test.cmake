# ctest example_plugin: what a third party does with examples/plugin.
#   1. install aamio and aamopt from this build into a fresh prefix;
#   2. configure and build examples/plugin against that prefix only
#      (find_package(aamio)), in a fresh directory outside the tree;
#   3. `aamopt filters --json` of the installed aamopt, with
#      AAMOPT_PLUGIN_PATH naming the plugin's build directory, lists
#      `measure` (from the new plugin) and the core filters (found in the
#      installed layout, <prefix>/lib/aamopt) and prints no load warning;
#   4. `aamopt optimize --filter measure:scale=2` on data/spec/boxes.aam
#      reports 24 triangles and an area of 4 * (6 + 52) = 232: the file holds
#      a closed 1 x 1 x 1 box and a closed 5 x 5 x 0.1 box, 12 triangles each,
#      and scale 2 multiplies areas by 4. The output is the input rewritten
#      (measure changes nothing): equal to `aamopt convert` of it.
# Run as: cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DGENERATOR=... -P example_plugin_test.cmake
cmake_minimum_required(VERSION 3.20)

set(work ${BUILD_DIR}/example-plugin-test)
file(REMOVE_RECURSE ${work})
file(MAKE_DIRECTORY ${work})
set(prefix ${work}/prefix)

function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(step_out "${out}" PARENT_SCOPE)
  set(step_err "${err}" PARENT_SCOPE)
endfunction()

run_step("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f include/aam/filter.h include/aam/filter_binding.h include/aam/aamio.h include/aam/document.h bin/aamopt)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "the install has no ${f}")
  endif()
endforeach()

run_step("configure examples/plugin" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/plugin -B ${work}/build
  -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run_step("build examples/plugin" ${CMAKE_COMMAND} --build ${work}/build)
# It was built against the installed headers, not the source tree's.
file(READ ${work}/build/CMakeCache.txt cache)
string(REGEX MATCH "aamio_DIR:PATH=[^\n]*" aamio_dir "${cache}")
if(NOT aamio_dir MATCHES "^aamio_DIR:PATH=${prefix}/")
  message(FATAL_ERROR "examples/plugin found aamio outside the install: ${aamio_dir}")
endif()

set(aamopt ${prefix}/bin/aamopt)
set(env ${CMAKE_COMMAND} -E env AAMOPT_PLUGIN_PATH=${work}/build)

run_step("aamopt filters --json" ${env} ${aamopt} filters --json)
if(NOT step_err STREQUAL "")
  message(FATAL_ERROR "aamopt filters printed load messages:\n${step_err}")
endif()
set(listing "${step_out}")
string(JSON count LENGTH "${listing}" filters)
set(ids "")
set(measure_plugin "")
math(EXPR last "${count} - 1")
foreach(i RANGE ${last})
  string(JSON id GET "${listing}" filters ${i} id)
  list(APPEND ids ${id})
  if(id STREQUAL "measure")
    string(JSON measure_plugin GET "${listing}" filters ${i} plugin)
    string(JSON measure_library GET "${listing}" filters ${i} library)
    string(JSON param GET "${listing}" filters ${i} params 0 name)
  endif()
endforeach()
foreach(want measure cleanup weld compact normals split reorder)
  if(NOT want IN_LIST ids)
    message(FATAL_ERROR "aamopt filters --json does not list ${want}; it lists: ${ids}")
  endif()
endforeach()
if(NOT measure_plugin STREQUAL "measure" OR NOT measure_library STREQUAL "${work}/build/aamopt_filter_measure.so"
   OR NOT param STREQUAL "scale")
  message(FATAL_ERROR "measure: plugin '${measure_plugin}', library '${measure_library}', first parameter '${param}'")
endif()

set(boxes ${SOURCE_DIR}/data/spec/boxes.aam)
run_step("aamopt optimize --filter measure" ${env} ${aamopt} optimize ${boxes} -o ${work}/out.aam
  --filter measure:scale=2 --json ${work}/report.json)
file(READ ${work}/report.json report)
string(JSON steps LENGTH "${report}" steps)
string(JSON filter GET "${report}" steps 0 filter)
string(JSON triangles GET "${report}" steps 0 outputs triangle_count)
string(JSON area GET "${report}" steps 0 outputs surface_area)
if(NOT steps EQUAL 1 OR NOT filter STREQUAL "measure")
  message(FATAL_ERROR "expected one step, measure; the report says:\n${report}")
endif()
if(NOT triangles EQUAL 24)
  message(FATAL_ERROR "measure counted ${triangles} triangles, expected 24")
endif()
# CMake has integer arithmetic only: compare the area in thousandths.
if(NOT area MATCHES "^([0-9]+)(\\.([0-9]*))?$")
  message(FATAL_ERROR "surface_area is not a plain number: ${area}")
endif()
set(whole ${CMAKE_MATCH_1})
string(SUBSTRING "${CMAKE_MATCH_3}000" 0 3 milli)
math(EXPR diff "${whole} * 1000 + ${milli} - 232000")
if(diff GREATER 1 OR diff LESS -1)
  message(FATAL_ERROR "measure reported a surface area of ${area}, expected 232 (4 x (6 + 52))")
endif()

run_step("aamopt convert" ${aamopt} convert ${boxes} ${work}/ref.aam)
file(SHA256 ${work}/out.aam got)
file(SHA256 ${work}/ref.aam want)
if(NOT got STREQUAL want)
  message(FATAL_ERROR "measure changed the document: out.aam differs from a plain rewrite of boxes.aam")
endif()

file(REMOVE_RECURSE ${work})
message(STATUS "example plugin: built against ${prefix}, listed, ran: 24 triangles, area ${area}")
