# The test suite: one Catch2 executable per folder of tests/ (tests/<folder>/*_test.cpp ->
# <folder>_tests), each linked with every hysim library that exists; ctest sees each TEST_CASE as
# its own entry, named "<folder>/<test case name>".
#
# ctest must never report as passed a test that did not run:
#  - every executable's main (catch_main.cpp) turns on Catch2's NoTests warning, so a filter that
#    matches no test case exits non-zero instead of Catch2's default 0 ("No tests ran"), and its
#    NoAssertions warning, so a test case (or a section) that asserts nothing fails; a case that
#    cannot run in this build says so with the skip marker below, which ctest reports as skipped
#    whatever the exit code;
#  - names that discovery would split or mangle are refused here, at configure time
#    (test_case_names.cmake);
#  - suite_discovery (support/discovery_check.cpp) compares, per executable, the test cases
#    Catch2 lists with the entries ctest runs (every case exactly one entry, every entry one case)
#    and checks that a filter matching nothing fails.
find_package(Catch2 2.13 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(Catch)
include(${CMAKE_CURRENT_SOURCE_DIR}/test_case_names.cmake)

# main() and, outside the sanitizers (which own malloc themselves), the allocation counter's
# interposed allocator: every test executable counts its allocations the same way.
set(_support_sources catch_main.cpp)
if(NOT HYSIM_SANITIZE)
  list(APPEND _support_sources support/allocation_counter.cpp)
endif()
add_library(hysim_test_support OBJECT ${_support_sources})
target_link_libraries(hysim_test_support PUBLIC Catch2::Catch2)
target_include_directories(hysim_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

set(HYSIM_TEST_LIBS hysim::core)
foreach(lib models event_driven time_stepping impact_hybrid sdp pwl_exact observers observer_experiments experiments paper_experiments)
  if(TARGET hysim::${lib})
    list(APPEND HYSIM_TEST_LIBS hysim::${lib})
  endif()
endforeach()

# A hang guard only, never a measure of speed: instrumented binaries start and run several times
# slower.
if(HYSIM_SANITIZE)
  set(HYSIM_TEST_TIMEOUT 900)
else()
  set(HYSIM_TEST_TIMEOUT 300)
endif()

file(GLOB HYSIM_TEST_FOLDERS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
set(HYSIM_TEST_EXECUTABLES "")
set(HYSIM_TEST_PCH_OWNER "")
foreach(folder IN LISTS HYSIM_TEST_FOLDERS)
  if(NOT IS_DIRECTORY ${folder})
    continue()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${folder}/*_test.cpp)
  if(NOT sources)
    continue()
  endif()
  get_filename_component(area ${folder} NAME)
  foreach(src IN LISTS sources)
    hysim_check_test_case_names(${src})
  endforeach()
  set(name ${area}_tests)
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE hysim_test_support ${HYSIM_TEST_LIBS} hysim_warnings)
  target_compile_definitions(${name} PRIVATE HYSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             HYSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(HYSIM_PRECOMPILED_HEADERS)
    # Every test executable has the same flags, so they share one precompiled header.
    if(HYSIM_TEST_PCH_OWNER)
      target_precompile_headers(${name} REUSE_FROM ${HYSIM_TEST_PCH_OWNER})
    else()
      hysim_precompile_headers(${name} <catch2/catch.hpp>)
      set(HYSIM_TEST_PCH_OWNER ${name})
    endif()
  endif()
  # A test that cannot run in this build (allocation counting under the sanitizers) prints
  # HYSIM_TEST_SKIPPED (support/allocation_counter.hpp) and ctest reports it as skipped.
  catch_discover_tests(${name} TEST_PREFIX "${area}/" PROPERTIES TIMEOUT ${HYSIM_TEST_TIMEOUT} SKIP_REGULAR_EXPRESSION "HYSIM_TEST_SKIPPED")
  list(APPEND HYSIM_TEST_EXECUTABLES $<TARGET_FILE:${name}> "${area}/")
endforeach()

add_executable(hysim_discovery_check support/discovery_check.cpp)
target_link_libraries(hysim_discovery_check PRIVATE nlohmann_json::nlohmann_json hysim_warnings)
add_test(NAME suite_discovery
  COMMAND hysim_discovery_check ${CMAKE_CTEST_COMMAND} ${PROJECT_BINARY_DIR} ${HYSIM_TEST_EXECUTABLES})

# Extra, non-Catch tests (package consumer, CLI) register themselves here.
include(${CMAKE_CURRENT_SOURCE_DIR}/extra_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/experiments/experiments_tests.cmake)
