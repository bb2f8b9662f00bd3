# Replays the lap twice with kerb-replay and requires the two trajectory CSVs
# (every step of every run) to be identical byte for byte, and the summaries
# to print the same checksum.
#   cmake -DREPLAY=... -DCAR=... -DINPUTS=... -DTRACK=... -DINTEGRATOR=...
#         -DWORK_DIR=... -P determinism_replay.cmake
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(checksums "")
foreach(run a b)
  execute_process(
    COMMAND ${REPLAY} --car ${CAR} --inputs ${INPUTS} --track ${TRACK}
            --integrator ${INTEGRATOR} --out ${WORK_DIR}/trajectory_${run}.csv
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "kerb-replay run ${run} failed (${rc}):\n${out}${err}")
  endif()
  string(REGEX MATCH "checksum 0x[0-9a-f]+" sum "${out}")
  if(NOT sum)
    message(FATAL_ERROR "run ${run}: no checksum in the output:\n${out}")
  endif()
  list(APPEND checksums "${sum}")
  file(SIZE ${WORK_DIR}/trajectory_${run}.csv size)
  message(STATUS "run ${run}: ${sum}, trajectory ${size} bytes")
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files
                ${WORK_DIR}/trajectory_a.csv ${WORK_DIR}/trajectory_b.csv RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "the two trajectories differ (${INTEGRATOR})")
endif()
list(GET checksums 0 first)
list(GET checksums 1 second)
if(NOT first STREQUAL second)
  message(FATAL_ERROR "checksums differ: ${first} vs ${second}")
endif()
message(STATUS "${INTEGRATOR}: trajectories identical, ${first}")
