# Every tests/<area>/*_test.cpp (and tests/*_test.cpp) becomes one Catch2 executable, linked with
# every hysim library that exists; ctest sees each TEST_CASE separately.
find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(hysim_catch_main OBJECT catch_main.cpp)
target_link_libraries(hysim_catch_main PUBLIC Catch2::Catch2)

set(HYSIM_TEST_LIBS hysim::core)
foreach(lib models event_driven time_stepping sdp pwl_exact observers experiments paper_experiments)
  if(TARGET hysim::${lib})
    list(APPEND HYSIM_TEST_LIBS hysim::${lib})
  endif()
endforeach()

# Instrumented binaries start and run several times slower (the CLI table runs hysim 213 times).
if(HYSIM_SANITIZE)
  set(HYSIM_TEST_TIMEOUT 900)
else()
  set(HYSIM_TEST_TIMEOUT 300)
endif()

file(GLOB_RECURSE HYSIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# Every test executable has the same flags, so they share one precompiled header (Catch2 and the
# common headers), built with the first of them.
set(HYSIM_TEST_PCH_OWNER "")
foreach(src IN LISTS HYSIM_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE hysim_catch_main ${HYSIM_TEST_LIBS} hysim_warnings)
  target_compile_definitions(${name} PRIVATE HYSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             HYSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(HYSIM_PRECOMPILED_HEADERS)
    if(HYSIM_TEST_PCH_OWNER)
      target_precompile_headers(${name} REUSE_FROM ${HYSIM_TEST_PCH_OWNER})
    else()
      hysim_precompile_headers(${name} <catch2/catch.hpp>)
      set(HYSIM_TEST_PCH_OWNER ${name})
    endif()
  endif()
  # A test that cannot run in this build (allocation counting under the sanitizers) prints
  # HYSIM_TEST_SKIPPED (tests/support/allocation_counter.hpp) and ctest reports it as skipped.
  catch_discover_tests(${name} TEST_PREFIX "${name}: "
                       PROPERTIES TIMEOUT ${HYSIM_TEST_TIMEOUT} SKIP_REGULAR_EXPRESSION "HYSIM_TEST_SKIPPED")
endforeach()

# Extra, non-Catch tests (package consumer, CLI) register themselves here.
include(${CMAKE_CURRENT_SOURCE_DIR}/extra_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/experiments/experiments_tests.cmake OPTIONAL)
