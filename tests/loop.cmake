# SPDX-License-Identifier: MIT
# Game-loop integration: stepper, interpolation, input recording.
kerb_add_test(test_loop SOURCES test_loop.c LIBS m)

# With kerb_io, the recorded script is also read back by kerb_io's reader.
if(TARGET kerb_io)
  kerb_add_test(test_loop_io SOURCES test_loop.c LIBS kerb_io m)
  target_compile_definitions(test_loop_io PRIVATE KERB_LOOP_TEST_WITH_IO)
endif()

# The example game loop (demo/loop.cmake) runs as a test; with kerb-replay,
# its recording is replayed and both must print the same checksum.
if(TARGET kerb-game-loop)
  add_test(NAME loop_game_loop_run
           COMMAND kerb-game-loop ${CMAKE_CURRENT_BINARY_DIR}/loop_game_loop_run.csv)
  set_tests_properties(loop_game_loop_run PROPERTIES
                       PASS_REGULAR_EXPRESSION "checksum 0x[0-9a-f]+")
  if(TARGET kerb-replay)
    foreach(hz 60 120)
      add_test(NAME loop_game_loop_replay_${hz}
               COMMAND ${CMAKE_COMMAND}
                 -DGAME_LOOP=$<TARGET_FILE:kerb-game-loop>
                 -DREPLAY=$<TARGET_FILE:kerb-replay>
                 -DCAR=${PROJECT_SOURCE_DIR}/assets/cars/corvette_c5.ini
                 -DINPUTS=${CMAKE_CURRENT_BINARY_DIR}/loop_game_loop_${hz}.csv
                 -DHZ=${hz}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/loop_replay_check.cmake)
    endforeach()
  endif()
endif()
