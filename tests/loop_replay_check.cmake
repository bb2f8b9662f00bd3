# cmake -P script: runs the example game loop, which records its inputs, then
# kerb-replay on that recording for the same number of steps, and checks
# that both end with the same checksum of the car's state.
#   -DGAME_LOOP=exe -DREPLAY=exe -DCAR=car.ini -DINPUTS=out.csv -DHZ=60
foreach(var GAME_LOOP REPLAY CAR INPUTS HZ)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "loop_replay_check: -D${var}=... is required")
  endif()
endforeach()

execute_process(COMMAND ${GAME_LOOP} ${INPUTS} --hz ${HZ}
                RESULT_VARIABLE loop_rc OUTPUT_VARIABLE loop_out ERROR_VARIABLE loop_err)
if(NOT loop_rc EQUAL 0)
  message(FATAL_ERROR "game loop failed (${loop_rc}):\n${loop_out}${loop_err}")
endif()
if(NOT loop_out MATCHES "steps ([0-9]+) hz ([0-9]+) duration ([^\n]+)")
  message(FATAL_ERROR "no 'steps N hz H duration S' line in:\n${loop_out}")
endif()
set(steps ${CMAKE_MATCH_1})
set(duration ${CMAKE_MATCH_3})
string(REGEX MATCHALL "checksum 0x[0-9a-fA-F]+" loop_sums "${loop_out}")
list(GET loop_sums -1 loop_sum)

# kerb-replay runs round(duration * hz) steps: exactly `steps` here.
execute_process(COMMAND ${REPLAY} --car ${CAR} --inputs ${INPUTS} --hz ${HZ}
                        --duration ${duration}
                RESULT_VARIABLE replay_rc OUTPUT_VARIABLE replay_out ERROR_VARIABLE replay_err)
if(NOT replay_rc EQUAL 0)
  message(FATAL_ERROR "kerb-replay failed (${replay_rc}):\n${replay_out}${replay_err}")
endif()
string(REGEX MATCHALL "checksum 0x[0-9a-fA-F]+" replay_sums "${replay_out}")
if(NOT replay_sums)
  message(FATAL_ERROR "no checksum in kerb-replay's output:\n${replay_out}")
endif()
list(GET replay_sums -1 replay_sum)

string(TOLOWER "${loop_sum}" loop_sum)
string(TOLOWER "${replay_sum}" replay_sum)
if(NOT loop_sum STREQUAL replay_sum)
  message(FATAL_ERROR "replay differs after ${steps} steps at ${HZ} Hz: "
                      "game loop ${loop_sum}, kerb-replay ${replay_sum} "
                      "(the game loop uses kerb_corvette_c5_def(); the runs also differ "
                      "if ${CAR} does not hold exactly the same values)\n${replay_out}")
endif()
message(STATUS "${steps} steps at ${HZ} Hz: game loop and kerb-replay agree, ${loop_sum}")
