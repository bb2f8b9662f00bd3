# SPDX-License-Identifier: MIT
# cmake -P script: runs the example game loop, which records its inputs, then
# kerb-replay on that recording for the same number of steps, and checks
# that both end with the same checksum of the car's state.
#   -DGAME_LOOP=exe -DREPLAY=exe -DCAR=car.ini -DINPUTS=out.csv -DHZ=60
include(${CMAKE_CURRENT_LIST_DIR}/script_common.cmake)
kerb_script_require(loop_replay_check GAME_LOOP REPLAY CAR INPUTS HZ)

kerb_script_run("game loop" loop_out ${GAME_LOOP} ${INPUTS} --hz ${HZ})
if(NOT loop_out MATCHES "steps ([0-9]+) hz ([0-9]+) duration ([^\n]+)")
  message(FATAL_ERROR "no 'steps N hz H duration S' line in:\n${loop_out}")
endif()
set(steps ${CMAKE_MATCH_1})
set(duration ${CMAKE_MATCH_3})
kerb_script_checksum("${loop_out}" loop_sum)

# kerb-replay runs round(duration * hz) steps: exactly `steps` here.
kerb_script_run("kerb-replay" replay_out
  ${REPLAY} --car ${CAR} --inputs ${INPUTS} --hz ${HZ} --duration ${duration})
kerb_script_checksum("${replay_out}" replay_sum)
if(NOT loop_sum STREQUAL replay_sum)
  message(FATAL_ERROR "replay differs after ${steps} steps at ${HZ} Hz: "
                      "game loop ${loop_sum}, kerb-replay ${replay_sum} "
                      "(the game loop uses kerb_corvette_c5_def(); the runs also differ "
                      "if ${CAR} does not hold exactly the same values)\n${replay_out}")
endif()
message(STATUS "${steps} steps at ${HZ} Hz: game loop and kerb-replay agree, ${loop_sum}")
