# SPDX-License-Identifier: MIT
# kerb-replay: the headless demo. Needs kerb_io; uses the Box2D adapter for
# walls when it is built.
if(TARGET kerb_io)
  # The viewer page, built into the program as a byte array.
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_html.c
    COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/viewer.html
            -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/viewer_html.c -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer.html ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
    COMMENT "Embedding the replay viewer page")
  add_executable(kerb-replay kerb_replay.c svg.c html.c ${CMAKE_CURRENT_BINARY_DIR}/viewer_html.c)
  target_include_directories(kerb-replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(kerb-replay PRIVATE kerb::io kerb::kerb kerb_build_flags)
  if(TARGET kerb_box2d)
    target_link_libraries(kerb-replay PRIVATE kerb::box2d)
    target_compile_definitions(kerb-replay PRIVATE KERB_REPLAY_HAVE_BOX2D)
  endif()
  find_library(KERB_REPLAY_LIBM m)
  if(KERB_REPLAY_LIBM)
    target_link_libraries(kerb-replay PRIVATE m)
  endif()
  set_target_properties(kerb-replay PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  # The recorder that made assets/inputs/lap_kerb_ring.csv (not installed).
  add_executable(kerb-lap-driver kerb_lap_driver.c)
  target_link_libraries(kerb-lap-driver PRIVATE kerb::io kerb::kerb kerb_build_flags)
  if(TARGET kerb_box2d)
    target_link_libraries(kerb-lap-driver PRIVATE kerb::box2d)
    target_compile_definitions(kerb-lap-driver PRIVATE KERB_REPLAY_HAVE_BOX2D)
  endif()
  if(KERB_REPLAY_LIBM)
    target_link_libraries(kerb-lap-driver PRIVATE m)
  endif()
  set_target_properties(kerb-lap-driver PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)

  if(KERB_INSTALL)
    install(TARGETS kerb-replay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/loop.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/bench.cmake)
