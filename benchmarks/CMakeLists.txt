# Benchmark executables (Google Benchmark). Build Release and run e.g.
#   build/release/benchmarks/event_driven_benchmark --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
find_package(benchmark REQUIRED)
file(GLOB HYSIM_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
# Not a Google Benchmark, and optional (HYSIM_BENCHMARK_SICONOS below).
list(FILTER HYSIM_BENCHMARK_SOURCES EXCLUDE REGEX "/impact_siconos_benchmark\\.cpp$")
set(HYSIM_BENCHMARK_LIBS hysim::core)
foreach(lib models event_driven time_stepping sdp pwl_exact observers experiments)
  if(TARGET hysim::${lib})
    list(APPEND HYSIM_BENCHMARK_LIBS hysim::${lib})
  endif()
endforeach()
foreach(src IN LISTS HYSIM_BENCHMARK_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${HYSIM_BENCHMARK_LIBS} hysim_warnings)
endforeach()
# The raw CVODE twin of the event-driven rotor (the yardstick of the event-driven overhead).
target_link_libraries(cvode_twin_benchmark PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)

# Work-precision diagrams (plain executable, JSON + gnuplot PNGs); scripts/benchmarks.sh runs it.
find_package(nlohmann_json 3 REQUIRED)
add_executable(work_precision work_precision.cpp)
target_link_libraries(work_precision PRIVATE ${HYSIM_BENCHMARK_LIBS} nlohmann_json::nlohmann_json hysim_warnings)
add_executable(impact_work_precision impact_work_precision.cpp)
target_link_libraries(impact_work_precision PRIVATE ${HYSIM_BENCHMARK_LIBS} hysim::impact_hybrid nlohmann_json::nlohmann_json hysim_warnings)
add_executable(chain_scaling chain_scaling.cpp)
target_link_libraries(chain_scaling PRIVATE ${HYSIM_BENCHMARK_LIBS} nlohmann_json::nlohmann_json hysim_warnings)
add_executable(fe_beam_scaling fe_beam_scaling.cpp)
target_link_libraries(fe_beam_scaling PRIVATE ${HYSIM_BENCHMARK_LIBS} nlohmann_json::nlohmann_json hysim_warnings)

# A smoke run of the work-precision executable (about 3 s): it checks that every configuration
# runs and writes its JSON; it asserts no timing (benchmarks are not unit tests).
if(HYSIM_BUILD_TESTS)
  enable_testing()  # the top level enables testing only after this directory
  add_test(NAME benchmarks.work_precision_quick
           COMMAND ${CMAKE_COMMAND} -E env sh -c "mkdir -p '${CMAKE_CURRENT_BINARY_DIR}/quick' && '$<TARGET_FILE:work_precision>' --quick --out '${CMAKE_CURRENT_BINARY_DIR}/quick' && test -s '${CMAKE_CURRENT_BINARY_DIR}/quick/work_precision.json'")
endif()

# The rotor's Moreau run timed as the yardstick outside the project times its own (plain
# executable, one JSON line); scripts/rotor_yardstick.sh runs the two side by side.
add_executable(rotor_yardstick_run rotor_yardstick_run.cpp)
target_link_libraries(rotor_yardstick_run PRIVATE ${HYSIM_BENCHMARK_LIBS} hysim_warnings)

# hysim's Moreau–Jean step against Siconos' MoreauJeanOSI on the same models in the same run
# (plain executable; scripts/impact_siconos.sh builds and runs it). Optional: Siconos comes from
# Debian's libsiconos-kernel-dev and is linked directly, not through Siconos' CMake package (which
# sets C++11). siconos_twin.cpp, the only file that includes Siconos' headers, is compiled as
# C++17: Boost 1.74's uBLAS, under Siconos' matrices, calls std::allocator::construct (gone in C++20).
option(HYSIM_BENCHMARK_SICONOS "Build impact_siconos_benchmark (hysim vs Siconos' MoreauJeanOSI; needs libsiconos-kernel-dev)" OFF)
if(HYSIM_BENCHMARK_SICONOS)
  find_path(SICONOS_KERNEL_INCLUDE_DIR SiconosKernel.hpp PATH_SUFFIXES siconos/kernel)
  find_path(SICONOS_NUMERICS_INCLUDE_DIR NumericsMatrix.h PATH_SUFFIXES siconos/numerics)
  find_path(SICONOS_CONFIG_INCLUDE_DIR SiconosConfig.h PATH_SUFFIXES siconos)
  find_library(SICONOS_KERNEL_LIBRARY siconos_kernel)
  find_library(SICONOS_NUMERICS_LIBRARY siconos_numerics)
  foreach(var SICONOS_KERNEL_INCLUDE_DIR SICONOS_NUMERICS_INCLUDE_DIR SICONOS_CONFIG_INCLUDE_DIR SICONOS_KERNEL_LIBRARY
              SICONOS_NUMERICS_LIBRARY)
    if(NOT ${var})
      message(FATAL_ERROR "HYSIM_BENCHMARK_SICONOS=ON but Siconos was not found (${var}): install it with "
                          "'apt-get install libsiconos-kernel-dev' (Debian 12: Siconos 4.4), or configure with -DHYSIM_BENCHMARK_SICONOS=OFF")
    endif()
  endforeach()
  message(STATUS "Siconos: ${SICONOS_KERNEL_LIBRARY}, headers in ${SICONOS_KERNEL_INCLUDE_DIR}")
  add_library(hysim_siconos_twin STATIC siconos_twin.cpp)
  set_target_properties(hysim_siconos_twin PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF UNITY_BUILD OFF)
  target_include_directories(hysim_siconos_twin SYSTEM PRIVATE ${SICONOS_KERNEL_INCLUDE_DIR} ${SICONOS_NUMERICS_INCLUDE_DIR}
                             ${SICONOS_CONFIG_INCLUDE_DIR})
  target_link_libraries(hysim_siconos_twin PRIVATE Boost::headers ${SICONOS_KERNEL_LIBRARY} ${SICONOS_NUMERICS_LIBRARY} hysim_warnings)
  add_executable(impact_siconos_benchmark impact_siconos_benchmark.cpp)
  target_link_libraries(impact_siconos_benchmark PRIVATE hysim_siconos_twin ${HYSIM_BENCHMARK_LIBS} nlohmann_json::nlohmann_json hysim_warnings)
endif()
add_executable(circle_certificate circle_certificate.cpp)
target_link_libraries(circle_certificate PRIVATE ${HYSIM_BENCHMARK_LIBS} nlohmann_json::nlohmann_json hysim_warnings)
