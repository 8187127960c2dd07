# aam_testsupport: locations of test data and procedural document generators,
# shared by the tests and the benchmarks.
add_library(aam_testsupport STATIC generators.cpp)
target_include_directories(aam_testsupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aam_testsupport PUBLIC aamio PRIVATE aam_warnings)
target_compile_definitions(aam_testsupport PUBLIC
  AAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AAM_BINARY_DIR="${PROJECT_BINARY_DIR}"
  AAM_DEFAULT_SHARED_DIR="${AAM_SHARED_DIR}")

# aam_clitest: running the aamopt binary from tests (with a deadline), temporary
# directories and file helpers; for the CLI suites.
if(TARGET GTest::gtest)
  add_library(aam_clitest STATIC cli_run.cpp)
  target_include_directories(aam_clitest PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(aam_clitest PUBLIC aam_testsupport GTest::gtest PRIVATE aam_warnings)
endif()
