# ctest filters_doc: docs/filters.md equals what `aamopt filters --markdown`
# prints (the core filters only: AAMOPT_PLUGIN_PATH is cleared). When it
# fails, regenerate it: build/aamopt filters --markdown > docs/filters.md
# Run as: cmake -DAAMOPT=... -DDOC=... -P filters_doc_test.cmake
cmake_minimum_required(VERSION 3.20)
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=AAMOPT_PLUGIN_PATH ${AAMOPT} filters --markdown
  RESULT_VARIABLE rc OUTPUT_VARIABLE generated ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err STREQUAL "")
  message(FATAL_ERROR "aamopt filters --markdown failed (${rc}):\n${err}")
endif()
file(READ ${DOC} committed)
if(NOT generated STREQUAL committed)
  message(FATAL_ERROR "${DOC} is out of date: regenerate it with\n  aamopt filters --markdown > docs/filters.md")
endif()
message(STATUS "docs/filters.md matches the filters' binding tables")
