# hysim simulate bouncing-ball --json: one JSON object with events, status and final_state.
execute_process(COMMAND ${HYSIM} simulate bouncing-ball --t-end 2 --rtol 1e-10 --json
                OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hysim simulate exited with ${rc}")
endif()
string(JSON status GET "${out}" status)
string(JSON n_events LENGTH "${out}" events)
string(JSON guard GET "${out}" events 0 guard)
string(JSON t0 GET "${out}" events 0 t)
string(JSON n_state LENGTH "${out}" final_state)
if(NOT status STREQUAL "reached_end_time" OR NOT n_events EQUAL 3 OR NOT guard STREQUAL "impact" OR NOT n_state EQUAL 2)
  message(FATAL_ERROR "unexpected JSON: status=${status} events=${n_events} guard=${guard} state=${n_state}\n${out}")
endif()
# First impact of a drop from 1 m: sqrt(2/9.81) = 0.45152364098573 s.
if(t0 LESS 0.4515236409 OR t0 GREATER 0.4515236411)
  message(FATAL_ERROR "first impact at ${t0}")
endif()
