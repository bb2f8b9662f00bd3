# SPDX-License-Identifier: MIT
# The demo programs: kerb-replay (the headless demo; needs kerb_io, uses the
# Box2D adapter for walls when it is built), kerb-lap-driver (the recorder
# of the bundled lap), kerb-race (needs kerb_io and Box2D), kerb-game-loop (loop.cmake) and kerb-bench
# (bench.cmake). All are installed to bin/, the bundled assets to
# share/kerb/, where the programs look for the files they are given by name
# (assets.c).

# From bin/ to the data directory, as installed; the build tree keeps a copy
# of the assets at the same place beside the programs.
file(RELATIVE_PATH KERB_DEMO_DATA_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/kerb)
add_custom_target(kerb_demo_build_assets ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/assets
          ${CMAKE_CURRENT_BINARY_DIR}/${KERB_DEMO_DATA_FROM_BIN}
  COMMENT "Copying the bundled assets beside the demo programs" VERBATIM)
# What the programs share: finding assets, writing outputs safely.
add_library(kerb_demo_assets STATIC ${CMAKE_CURRENT_LIST_DIR}/assets.c ${CMAKE_CURRENT_LIST_DIR}/output.c)
target_compile_definitions(kerb_demo_assets PRIVATE KERB_DEMO_DATA_FROM_BIN="${KERB_DEMO_DATA_FROM_BIN}")
target_include_directories(kerb_demo_assets PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(kerb_demo_assets PRIVATE kerb_build_flags)
set_target_properties(kerb_demo_assets PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_dependencies(kerb_demo_assets kerb_demo_build_assets)
set(KERB_DEMO_PROGRAMS "")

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
  target_link_libraries(kerb-replay PRIVATE kerb::io kerb::kerb kerb_demo_assets kerb_build_flags)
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
  # The recorder that made assets/inputs/lap_kerb_ring.csv.
  add_executable(kerb-lap-driver kerb_lap_driver.c)
  target_link_libraries(kerb-lap-driver PRIVATE kerb::io kerb::kerb kerb_demo_assets kerb_build_flags)
  if(TARGET kerb_box2d)
    target_link_libraries(kerb-lap-driver PRIVATE kerb::box2d)
    target_compile_definitions(kerb-lap-driver PRIVATE KERB_REPLAY_HAVE_BOX2D)
  endif()
  if(KERB_REPLAY_LIBM)
    target_link_libraries(kerb-lap-driver PRIVATE m)
  endif()
  set_target_properties(kerb-lap-driver PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  list(APPEND KERB_DEMO_PROGRAMS kerb-replay kerb-lap-driver)
  # The headless race: computer drivers on Box2D, recorded and replayed.
  if(TARGET kerb_box2d)
    add_executable(kerb-race kerb_race.c html.c ${CMAKE_CURRENT_BINARY_DIR}/viewer_html.c)
    target_include_directories(kerb-race PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(kerb-race PRIVATE kerb::io kerb::kerb kerb::box2d kerb_demo_assets kerb_build_flags)
    if(KERB_REPLAY_LIBM)
      target_link_libraries(kerb-race PRIVATE m)
    endif()
    set_target_properties(kerb-race PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
    list(APPEND KERB_DEMO_PROGRAMS kerb-race)
  endif()
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/loop.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/bench.cmake)
list(APPEND KERB_DEMO_PROGRAMS kerb-game-loop kerb-bench)
# Every program's --help is tested (tests/help.cmake) with this list.
set(KERB_DEMO_PROGRAMS ${KERB_DEMO_PROGRAMS} PARENT_SCOPE)
if(KERB_INSTALL)
  install(TARGETS ${KERB_DEMO_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
