# Benchmark executables (Google Benchmark). Build Release and run e.g.
#   build/release/benchmarks/event_driven_benchmark --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
find_package(benchmark REQUIRED)
file(GLOB HYSIM_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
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
