# cmake -DFUZZER=path -DDIRS="dir;dir" -P replay.cmake
#
# Runs the fuzz target on every file of the given directories (libFuzzer runs
# files given as arguments once each and exits; a finding exits non-zero).
# Globbing here, at test time, rather than at configure time, means a seed
# added to the corpus is replayed without reconfiguring. Missing directories
# (the shared real files are optional) are skipped.
set(files "")
foreach(dir IN LISTS DIRS)
  if(IS_DIRECTORY "${dir}")
    file(GLOB found LIST_DIRECTORIES false "${dir}/*")
    list(SORT found)
    list(APPEND files ${found})
  else()
    message(STATUS "replay: ${dir} not found, skipped")
  endif()
endforeach()
list(LENGTH files n)
if(n EQUAL 0)
  message(FATAL_ERROR "replay: no corpus files in ${DIRS}")
endif()
message(STATUS "replay: ${n} files")
execute_process(COMMAND "${FUZZER}" -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10 ${files}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "replay: ${FUZZER} failed (${rc}); the input is named above")
endif()
