# The MPI sweep against the threaded one: `mpirun -np 2` must write the same file, and resume a
# cut-short file into it. Skipped, visibly, without mpirun or without hysim::experiments_mpi.
find_program(HYSIM_MPIRUN NAMES mpirun mpiexec)
if(TARGET hysim_sweep_demo)
  set(_mpi_available OFF)
  set(_skip_reason "mpirun or hysim::experiments_mpi not available")
  if(TARGET hysim::experiments_mpi AND HYSIM_MPIRUN)
    set(_mpi_available ON)
  endif()
  if(HYSIM_SANITIZE)  # LeakSanitizer reports OpenMPI's own allocations at exit
    set(_mpi_available OFF)
    set(_skip_reason "MPI is not run under the sanitizers (OpenMPI's own leaks)")
  endif()
  add_test(NAME experiments_sweep_mpi_matches_threads
    COMMAND ${CMAKE_COMMAND} -DDEMO=$<TARGET_FILE:hysim_sweep_demo> -DMPIRUN=${HYSIM_MPIRUN}
            -DMPI_AVAILABLE=${_mpi_available} "-DSKIP_REASON=${_skip_reason}" -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/experiments_mpi
            -P ${CMAKE_CURRENT_LIST_DIR}/mpi_sweep.cmake)
  set_tests_properties(experiments_sweep_mpi_matches_threads PROPERTIES
    SKIP_REGULAR_EXPRESSION "SKIPPED:" TIMEOUT 300 PROCESSORS 2)
endif()
