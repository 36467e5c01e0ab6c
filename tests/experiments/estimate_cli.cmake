# hysim experiment / design --json / estimate / sweep end to end, with exact exit codes:
#   - a virtual beam log estimated with gains from `hysim design beam --json` (certificate
#     re-checked on load): exit 0; the same file with one gain entry changed: refused, exit 2;
#   - log defects (NaN, a duplicate time stamp, a missing column): exit 2, the message naming the line;
#   - a tiny sweep on 1 and on 2 threads: byte-identical results files.
# cmake -DHYSIM=... -DWORK_DIR=... -P estimate_cli.cmake
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
function(run expect_code regex)
  execute_process(COMMAND ${HYSIM} ${ARGN} WORKING_DIRECTORY ${WORK_DIR} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc TIMEOUT 120)
  if(NOT "${rc}" STREQUAL "${expect_code}")
    message(FATAL_ERROR "hysim ${ARGN}: exit code ${rc}, expected ${expect_code}\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  if(NOT "${regex}" STREQUAL "" AND NOT "${out}${err}" MATCHES "${regex}")
    message(FATAL_ERROR "hysim ${ARGN}: output does not match '${regex}'\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
endfunction()

run(0 "VIRTUAL beam experiment" experiment beam --out beam.csv --spec-out beam.json --t-end 0.3 --perturb K_r=2 --seed 5)
run(0 "" design beam --json)
set(gains_json "${last_out}")
file(WRITE ${WORK_DIR}/gains.json "${gains_json}")
run(0 "certificate re-checked from the model" estimate beam --data beam.csv --spec beam.json --gains gains.json --out est.csv --compare)
if(NOT EXISTS ${WORK_DIR}/est.csv)
  message(FATAL_ERROR "estimate wrote no est.csv")
endif()
# Tamper: scale the first entry of L1 by 1000 (the certificate no longer holds for it).
string(JSON tampered SET "${gains_json}" gains L1 0 "1e6")
file(WRITE ${WORK_DIR}/tampered.json "${tampered}")
run(2 "certificate FAILS the re-check" estimate beam --data beam.csv --gains tampered.json)
# One policy for --gains across commands: observe refuses the same file with the same message.
run(2 "refusing gains whose certificate is false" observe beam --gains tampered.json --t-end 0.05)
# Gains without a certificate are verified by an LMI solve: the paper's, which fail it, are run and
# reported as not certified by both commands. Gains that make the observer diverge end the run with
# a message saying so.
string(JSON paper_gains GET "${gains_json}" paper_gains)
file(WRITE ${WORK_DIR}/bare.json "{\"gains\": ${paper_gains}}")
run(0 "NOT certified" estimate beam --data beam.csv --spec beam.json --gains bare.json)
string(JSON wild_gains GET "${tampered}" gains)
file(WRITE ${WORK_DIR}/wild.json "{\"gains\": ${wild_gains}}")
run(2 "the estimate diverged" estimate beam --data beam.csv --spec beam.json --gains wild.json)
run(0 "\"gains_certified\": false" observe beam --gains bare.json --t-end 0.05 --json)
run(2 "gains for system .beam., not rotor" estimate rotor --data beam.csv --spec beam.json --gains gains.json)

# Log defects: each exits 2 with the line named.
file(WRITE ${WORK_DIR}/nan.csv "t,u,y1,y2\n0,0,0,0\n0.001,1,NaN,0\n0.002,1,0,0\n")
run(2 "nan.csv: line 3, column 3 .'y1'.: 'NaN' is not a finite number" estimate beam --data nan.csv)
file(WRITE ${WORK_DIR}/dup.csv "t,u,y1,y2\n0,0,0,0\n0.001,1,0,0\n0.001,1,0,0\n")
run(2 "dup.csv: line 4: time 0.001 repeats line 3's" estimate beam --data dup.csv)
file(WRITE ${WORK_DIR}/missing.csv "t,u,Y1,y2\n0,0,0,0\n0.001,1,0,0\n")
run(2 "missing.csv: line 1: the header has no column 'y1'" estimate beam --data missing.csv)
run(2 "" estimate beam --data no-such-file.csv)

# Sweep determinism across thread counts (tiny: two points, short experiments).
set(sweep beam --parameter mu --from 0.002 --to 0.01 --points 2 --t-end 0.1 --rate 2000 --progress none --plot none --seed 11)
run(0 "paper's gains" sweep ${sweep} --threads 1 --out one.csv)
run(0 "" sweep ${sweep} --threads 2 --out two.csv)
file(READ ${WORK_DIR}/one.csv one)
file(READ ${WORK_DIR}/two.csv two)
if(NOT "${one}" STREQUAL "${two}")
  message(FATAL_ERROR "sweep results differ between 1 and 2 threads:\n${one}\n---\n${two}")
endif()
# Resume: the complete file is resumed (nothing recomputed), still the same.
run(0 "" sweep ${sweep} --threads 2 --out two.csv)
file(READ ${WORK_DIR}/two.csv again)
if(NOT "${one}" STREQUAL "${again}")
  message(FATAL_ERROR "resumed sweep file differs")
endif()
# Under MPI (when hysim has hysim::experiments_mpi and mpirun exists): the same file from 2 ranks.
if(MPIRUN)
  execute_process(COMMAND ${MPIRUN} --allow-run-as-root --oversubscribe -np 2 ${HYSIM} sweep ${sweep} --out mpi.csv --mpi
                  WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "mpirun -np 2 hysim sweep ... --mpi: exit ${rc}\n${out}\n${err}")
  endif()
  file(READ ${WORK_DIR}/mpi.csv mpi)
  if(NOT "${one}" STREQUAL "${mpi}")
    message(FATAL_ERROR "the MPI sweep's file differs from the threaded one:\n${one}\n---\n${mpi}")
  endif()
  message(STATUS "MPI sweep (2 ranks) matches the threaded one")
else()
  message(STATUS "MPI part skipped: no mpirun or hysim built without hysim::experiments_mpi")
endif()
