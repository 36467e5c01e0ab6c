# hysim::runs - runs of the catalogue's models and of the paper's observer experiments as the
# front ends ask for them: arguments as text checked in one place, the run, and its report (text,
# JSON, CSV). The `hysim` command and the Python module are two callers of the same code, so they
# refuse the same input with the same message and print the same numbers. Not installed: a user's
# own program calls the libraries below it.
find_package(nlohmann_json 3 REQUIRED)
add_library(hysim_runs STATIC
  src/strict_numbers.cpp
  src/model_arguments.cpp
  src/run_report.cpp
  src/inclusion_runs.cpp
  src/mechanical_runs.cpp
  src/complementarity_runs.cpp
  src/simulate.cpp
  src/observe_report.cpp
  src/design_report.cpp
  src/catalogue_report.cpp
)
add_library(hysim::runs ALIAS hysim_runs)
target_include_directories(hysim_runs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hysim_runs
  PUBLIC hysim::core hysim::models hysim::event_driven hysim::time_stepping hysim::impact_hybrid hysim::sdp hysim::observers
         hysim::paper_experiments hysim::experiments nlohmann_json::nlohmann_json
  PRIVATE hysim_warnings)
hysim_precompile_headers(hysim_runs <nlohmann/json.hpp>)
