# SPDX-License-Identifier: MIT
# kerb-game-loop: a complete fixed-step game loop with interpolated drawing
# and input recording. Needs only the core library. Its ctests (the run, and
# the comparison with kerb-replay) are in tests/loop.cmake.
add_executable(kerb-game-loop ${CMAKE_CURRENT_LIST_DIR}/kerb_game_loop.c)
target_link_libraries(kerb-game-loop PRIVATE kerb::kerb kerb_demo_assets kerb_build_flags)
set_target_properties(kerb-game-loop PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
