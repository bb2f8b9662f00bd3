# SPDX-License-Identifier: MIT
# Replays the lap twice with kerb-replay and requires the two trajectory CSVs
# (every step of every run) to be identical byte for byte, and the summaries
# to print the same checksum.
#   cmake -DREPLAY=... -DCAR=... -DINPUTS=... -DTRACK=... -DINTEGRATOR=...
#         -DWORK_DIR=... -P determinism_replay.cmake
include(${CMAKE_CURRENT_LIST_DIR}/script_common.cmake)
kerb_script_require(determinism_replay REPLAY CAR INPUTS TRACK INTEGRATOR WORK_DIR)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(checksums "")
foreach(run a b)
  kerb_script_run("kerb-replay run ${run}" out
    ${REPLAY} --car ${CAR} --inputs ${INPUTS} --track ${TRACK}
    --integrator ${INTEGRATOR} --out ${WORK_DIR}/trajectory_${run}.csv)
  kerb_script_checksum("${out}" sum)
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
