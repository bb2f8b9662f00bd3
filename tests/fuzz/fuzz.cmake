# SPDX-License-Identifier: MIT
# Parser fuzzing. Included by tests/bench.cmake.
#
# Always (with kerb_io): fuzz_<parser>_replay runs a fuzz target's checks on
# every saved input in tests/data/fuzz/<parser>/ and on the bundled assets
# (ctest fuzz_regressions_<parser>), with any compiler. With kerb_box2d
# too: the drive target (a car and a track, one second on both
# integrators), fuzz_drive_replay and fuzz_regressions_drive.
#
# With KERB_BUILD_FUZZERS=ON and clang (the `fuzz` preset): libFuzzer
# targets fuzz_car, fuzz_script, fuzz_track and fuzz_drive, seeded at build time from
# assets/, and one ctest each (label fuzz) that runs a bounded session
# (KERB_FUZZ_SECONDS, default 20 s) on a fresh copy of the seeds. The preset
# builds everything with -fsanitize=fuzzer-no-link,address,undefined so that
# kerb_io is coverage-instrumented too. A crash leaves its input in the
# session's directory: copy it into tests/data/fuzz/<parser>/ to keep it as
# a regression test.
option(KERB_BUILD_FUZZERS "Build the libFuzzer parser targets (clang only)" OFF)
set(KERB_FUZZ_SECONDS 20 CACHE STRING "Length of each fuzz ctest session (s)")

if(NOT TARGET kerb_io)
  return()
endif()

set(_fuzz_dir ${CMAKE_CURRENT_LIST_DIR})
set(_fuzz_data ${PROJECT_SOURCE_DIR}/tests/data/fuzz)
set(_fuzz_parsers car script track)
set(_fuzz_seed_glob_car ${PROJECT_SOURCE_DIR}/assets/cars/*.ini)
set(_fuzz_seed_glob_script ${PROJECT_SOURCE_DIR}/assets/inputs/*.csv)
set(_fuzz_seed_glob_track ${PROJECT_SOURCE_DIR}/assets/tracks/*.ini)

foreach(parser IN LISTS _fuzz_parsers)
  file(GLOB _seeds CONFIGURE_DEPENDS ${_fuzz_seed_glob_${parser}})
  file(GLOB _saved CONFIGURE_DEPENDS ${_fuzz_data}/${parser}/*)
  list(FILTER _saved EXCLUDE REGEX "/README[^/]*$")

  # Regression replay: plain program, any compiler.
  add_executable(fuzz_${parser}_replay ${_fuzz_dir}/fuzz_${parser}.c ${_fuzz_dir}/fuzz_replay_main.c)
  target_link_libraries(fuzz_${parser}_replay PRIVATE kerb::io kerb::kerb kerb_build_flags)
  if(KERB_TESTS_LIBM)
    target_link_libraries(fuzz_${parser}_replay PRIVATE ${KERB_TESTS_LIBM})
  endif()
  set_target_properties(fuzz_${parser}_replay PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  add_test(NAME fuzz_regressions_${parser} COMMAND fuzz_${parser}_replay ${_saved} ${_seeds})
  set_tests_properties(fuzz_regressions_${parser} PROPERTIES LABELS "fuzz;regression"
    PASS_REGULAR_EXPRESSION "inputs replayed without a failure")

  set(_fuzz_seeds_${parser} ${_seeds} ${_saved})
endforeach()

# The drive target: a car and a track in one input, driven for one second
# on both integrators (tests/fuzz/fuzz_drive.c). Its seeds are each bundled
# car, alone and followed by "%%track" and each bundled track, written at
# configure time (re-run when an asset changes).
if(TARGET kerb_box2d)
  file(GLOB _drive_cars CONFIGURE_DEPENDS ${_fuzz_seed_glob_car})
  file(GLOB _drive_tracks CONFIGURE_DEPENDS ${_fuzz_seed_glob_track})
  file(GLOB _drive_saved CONFIGURE_DEPENDS ${_fuzz_data}/drive/*)
  list(FILTER _drive_saved EXCLUDE REGEX "/README[^/]*$")
  set(_drive_seed_dir ${CMAKE_CURRENT_BINARY_DIR}/fuzz_drive_seeds)
  file(REMOVE_RECURSE ${_drive_seed_dir})
  set(_drive_seeds)
  foreach(car IN LISTS _drive_cars)
    get_filename_component(_c ${car} NAME_WE)
    file(READ ${car} _car_text)
    file(WRITE ${_drive_seed_dir}/${_c}.ini "${_car_text}")
    list(APPEND _drive_seeds ${_drive_seed_dir}/${_c}.ini)
    foreach(track IN LISTS _drive_tracks)
      get_filename_component(_t ${track} NAME_WE)
      file(READ ${track} _track_text)
      file(WRITE ${_drive_seed_dir}/${_c}_on_${_t}.ini "${_car_text}\n%%track\n${_track_text}")
      list(APPEND _drive_seeds ${_drive_seed_dir}/${_c}_on_${_t}.ini)
    endforeach()
  endforeach()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_drive_cars} ${_drive_tracks})

  add_executable(fuzz_drive_replay ${_fuzz_dir}/fuzz_drive.c ${_fuzz_dir}/fuzz_replay_main.c)
  target_link_libraries(fuzz_drive_replay PRIVATE kerb::box2d kerb::io kerb::kerb kerb_build_flags)
  if(KERB_TESTS_LIBM)
    target_link_libraries(fuzz_drive_replay PRIVATE ${KERB_TESTS_LIBM})
  endif()
  set_target_properties(fuzz_drive_replay PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  add_test(NAME fuzz_regressions_drive COMMAND fuzz_drive_replay ${_drive_saved} ${_drive_seeds})
  set_tests_properties(fuzz_regressions_drive PROPERTIES LABELS "fuzz;regression;box2d"
    PASS_REGULAR_EXPRESSION "inputs replayed without a failure")
  set(_fuzz_seeds_drive ${_drive_seeds} ${_drive_saved})
endif()

if(NOT KERB_BUILD_FUZZERS)
  return()
endif()
if(NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
  message(WARNING "KERB_BUILD_FUZZERS needs clang (libFuzzer); the C compiler is "
                  "${CMAKE_C_COMPILER_ID}. Fuzz targets are not built.")
  return()
endif()

set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
add_custom_target(fuzz_seeds)
set(_fuzz_targets ${_fuzz_parsers})
if(TARGET kerb_box2d)
  list(APPEND _fuzz_targets drive)
endif()
foreach(parser IN LISTS _fuzz_targets)
  add_executable(fuzz_${parser} ${_fuzz_dir}/fuzz_${parser}.c)
  target_link_libraries(fuzz_${parser} PRIVATE kerb::io kerb::kerb kerb_build_flags)
  if(parser STREQUAL "drive")
    target_link_libraries(fuzz_${parser} PRIVATE kerb::box2d)
  endif()
  if(KERB_TESTS_LIBM)
    target_link_libraries(fuzz_${parser} PRIVATE ${KERB_TESTS_LIBM})
  endif()
  target_compile_options(fuzz_${parser} PRIVATE ${_fuzz_flags})
  target_link_options(fuzz_${parser} PRIVATE ${_fuzz_flags})
  set_target_properties(fuzz_${parser} PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)

  # The seed corpus, copied from the assets (and saved inputs) at build time.
  set(_corpus ${CMAKE_CURRENT_BINARY_DIR}/fuzz_seeds/${parser})
  set(_stamp ${CMAKE_CURRENT_BINARY_DIR}/fuzz_seeds/${parser}.stamp)
  add_custom_command(OUTPUT ${_stamp}
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${_corpus}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_corpus}
    COMMAND ${CMAKE_COMMAND} -E copy ${_fuzz_seeds_${parser}} ${_corpus}
    COMMAND ${CMAKE_COMMAND} -E touch ${_stamp}
    DEPENDS ${_fuzz_seeds_${parser}}
    COMMENT "Fuzz seeds for the ${parser} parser")
  add_custom_target(fuzz_seeds_${parser} DEPENDS ${_stamp})
  add_dependencies(fuzz_seeds fuzz_seeds_${parser})
  add_dependencies(fuzz_${parser} fuzz_seeds_${parser})

  add_test(NAME fuzz_${parser}
    COMMAND ${CMAKE_COMMAND}
      -DFUZZER=$<TARGET_FILE:fuzz_${parser}>
      -DSEEDS=${_corpus}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz_session/${parser}
      -DSECONDS=${KERB_FUZZ_SECONDS}
      -P ${_fuzz_dir}/fuzz_session.cmake)
  math(EXPR _timeout "${KERB_FUZZ_SECONDS} * 3 + 60")
  set_tests_properties(fuzz_${parser} PROPERTIES LABELS fuzz TIMEOUT ${_timeout})
endforeach()
