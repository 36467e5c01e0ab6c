# hysim::experiments - the experimental workflow: experiment logs in and out (CSV through libcsv),
# virtual sensors (noise, quantisation, sample-and-hold, differentiation + low-pass), parameter
# perturbation, and sweeps on all cores with resume.
# hysim::experiments_mpi - the same sweep split over MPI ranks (only when MPI is found).
find_package(LibCSV REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
hysim_add_library(experiments
  src/csv_table.cpp
  src/experiment_log.cpp
  src/log_spec.cpp
  src/output_file.cpp
  src/signal.cpp
  src/sensors.cpp
  src/differentiation.cpp
  src/seeding.cpp
  src/parameter_perturbation.cpp
  src/results_file.cpp
  src/progress.cpp
  src/sweep.cpp
  src/observer_on_log.cpp
)
target_link_libraries(hysim_experiments
  PUBLIC hysim::core Threads::Threads
  PRIVATE LibCSV::LibCSV $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

find_package(MPI COMPONENTS CXX QUIET)
# Not under the sanitizers: LeakSanitizer reports OpenMPI's own allocations, so the MPI test is
# skipped there and the library would be built for nothing.
if(MPI_CXX_FOUND AND NOT HYSIM_SANITIZE)
  hysim_add_library(experiments_mpi src/sweep_mpi.cpp)
  target_link_libraries(hysim_experiments_mpi PUBLIC hysim::experiments MPI::MPI_CXX)
  set(HYSIM_HAVE_MPI ON CACHE INTERNAL "hysim::experiments_mpi is built")
else()
  message(STATUS "hysim: MPI not found or a sanitizer build, hysim::experiments_mpi is not built")
  set(HYSIM_HAVE_MPI OFF CACHE INTERNAL "hysim::experiments_mpi is built")
endif()

# The sweep demo: the program the resume and MPI tests run and kill.
add_executable(hysim_sweep_demo examples/sweep_demo.cpp)
target_link_libraries(hysim_sweep_demo PRIVATE hysim::experiments hysim_warnings)
if(TARGET hysim::experiments_mpi)
  target_link_libraries(hysim_sweep_demo PRIVATE hysim::experiments_mpi)
  target_compile_definitions(hysim_sweep_demo PRIVATE HYSIM_WITH_MPI=1)
endif()

# hysim::paper_experiments - virtual experiments on the paper's beam and rotor, the observers run
# over logs, and the paper's experimental comparisons (needs the models, observers and solvers).
if(TARGET hysim::models AND TARGET hysim::observer_experiments)
  find_package(fmt REQUIRED)
  hysim_add_library(paper_experiments src/paper_gains.cpp src/paper_observe.cpp src/paper_experiments.cpp)
  target_link_libraries(hysim_paper_experiments
    PUBLIC hysim::experiments hysim::observers hysim::observer_experiments hysim::models hysim::event_driven
    PRIVATE fmt::fmt $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
endif()
