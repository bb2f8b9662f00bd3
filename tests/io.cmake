# SPDX-License-Identifier: MIT
# kerb_io and kerb-replay. Every test name contains "io".
if(TARGET kerb_io)
  kerb_add_test(test_io SOURCES test_io.c LIBS kerb_io m LABELS io)
  target_compile_definitions(test_io PRIVATE KERB_IO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # The malformed-file corpus: each file states the error it must give.
  add_executable(test_io_corpus test_io_corpus.c)
  target_link_libraries(test_io_corpus PRIVATE kerb_io kerb::kerb PkgConfig::CMOCKA kerb_build_flags m)
  set_target_properties(test_io_corpus PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_include_directories(test_io_corpus PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  file(GLOB kerb_io_corpus ${CMAKE_CURRENT_SOURCE_DIR}/data/io/*)
  foreach(f ${kerb_io_corpus})
    get_filename_component(n ${f} NAME_WE)
    add_test(NAME io_corpus_${n} COMMAND test_io_corpus ${f})
    set_tests_properties(io_corpus_${n} PROPERTIES LABELS io ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
  endforeach()
  # What no corpus file can hold: a directory named as a file, and the
  # size limit (files written at run time).
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/io_corpus_scratch)
  add_test(NAME io_corpus_directory COMMAND test_io_corpus --directory ${CMAKE_CURRENT_BINARY_DIR}/io_corpus_scratch)
  add_test(NAME io_corpus_size_limit COMMAND test_io_corpus --size-limit ${CMAKE_CURRENT_BINARY_DIR}/io_corpus_scratch)
  set_tests_properties(io_corpus_directory io_corpus_size_limit PROPERTIES LABELS io
                       ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")

  # A plain C program builds against the installed kerb_io with
  # `pkg-config kerb-io` and reads a bundled car file.
  if(KERB_INSTALL)
    kerb_add_package_test(io_package_pkg-config MODE pkg-config-io LABELS io
                          DEFINES CAR_FILE=${PROJECT_SOURCE_DIR}/assets/cars/corvette_c5.ini)
  endif()
endif()

if(TARGET kerb-replay)
  set(kerb_io_check ${CMAKE_CURRENT_SOURCE_DIR}/io_replay_check.cmake)
  set(kerb_io_work ${CMAKE_CURRENT_BINARY_DIR}/io_replay)
  set(kerb_io_c5 ${PROJECT_SOURCE_DIR}/assets/cars/corvette_c5.ini)
  set(kerb_io_ring ${PROJECT_SOURCE_DIR}/assets/tracks/kerb_ring.ini)
  file(GLOB kerb_io_cars ${PROJECT_SOURCE_DIR}/assets/cars/*.ini)
  file(GLOB kerb_io_scripts ${PROJECT_SOURCE_DIR}/assets/inputs/*.csv)

  # Every bundled script replays on the C5; every car replays the launch and
  # prints a spec sheet.
  foreach(s ${kerb_io_scripts})
    get_filename_component(n ${s} NAME_WE)
    add_test(NAME io_replay_c5_${n}
             COMMAND ${CMAKE_COMMAND} -DREPLAY=$<TARGET_FILE:kerb-replay> -DMODE=run
                     -DCAR=${kerb_io_c5} -DINPUTS=${s} -DWORK=${kerb_io_work}/c5_${n}
                     -P ${kerb_io_check})
  endforeach()
  foreach(c ${kerb_io_cars})
    get_filename_component(n ${c} NAME_WE)
    add_test(NAME io_replay_${n}_launch
             COMMAND ${CMAKE_COMMAND} -DREPLAY=$<TARGET_FILE:kerb-replay> -DMODE=run
                     -DCAR=${c} -DINPUTS=${PROJECT_SOURCE_DIR}/assets/inputs/launch.csv
                     -DHZ=120 -DDURATION=10 -DWORK=${kerb_io_work}/${n}_launch
                     -P ${kerb_io_check})
    add_test(NAME io_report_${n}
             COMMAND ${CMAKE_COMMAND} -DREPLAY=$<TARGET_FILE:kerb-replay> -DMODE=report
                     -DCAR=${c} -DWORK=${kerb_io_work}/${n}_report -P ${kerb_io_check})
  endforeach()

  # The lap on the track: with the default integrator and with kerb's own.
  add_test(NAME io_replay_lap_track
           COMMAND ${CMAKE_COMMAND} -DREPLAY=$<TARGET_FILE:kerb-replay> -DMODE=run
                   -DCAR=${kerb_io_c5} -DINPUTS=${PROJECT_SOURCE_DIR}/assets/inputs/lap_kerb_ring.csv
                   -DTRACK=${kerb_io_ring} -DWORK=${kerb_io_work}/lap -P ${kerb_io_check})
  # The recorded lap stays on the asphalt and ends past the start line, on
  # the start straight (pole at x = 60 m, the straight along y = 0).
  add_test(NAME io_replay_lap_stays_on_track
           COMMAND kerb-replay --car ${kerb_io_c5}
                   --inputs ${PROJECT_SOURCE_DIR}/assets/inputs/lap_kerb_ring.csv
                   --track ${kerb_io_ring})
  set_tests_properties(io_replay_lap_stays_on_track PROPERTIES
    PASS_REGULAR_EXPRESSION "on asphalt (9[5-9]|100)\\.[0-9] %"
    FAIL_REGULAR_EXPRESSION "wall hits  [1-9]")

  # The spec sheet with a track: the lap-time estimate of its line.
  add_test(NAME io_report_lap_estimate
           COMMAND kerb-replay --report --car ${kerb_io_c5} --track ${kerb_io_ring})
  set_tests_properties(io_report_lap_estimate PROPERTIES LABELS io
    PASS_REGULAR_EXPRESSION "lap time estimate +[1-9][0-9]\\.[0-9][0-9] s \\(Kerb Ring, 1129 m; skill 0: ")

  # The demo driver gets round Kerb Park, and the lap it records replays
  # without a wall hit, on the asphalt.
  if(TARGET kerb-lap-driver)
    file(MAKE_DIRECTORY ${kerb_io_work}/park_lap)
    add_test(NAME io_replay_lap_driver_kerb_park
             COMMAND sh -c "\"$0\" --car \"$2\" --track \"$3\" --out \"$4\" && \"$1\" --car \"$2\" --inputs \"$4\" --track \"$3\""
                     $<TARGET_FILE:kerb-lap-driver> $<TARGET_FILE:kerb-replay> ${kerb_io_c5}
                     ${PROJECT_SOURCE_DIR}/assets/tracks/kerb_park.ini ${kerb_io_work}/park_lap/lap.csv)
    set_tests_properties(io_replay_lap_driver_kerb_park PROPERTIES LABELS io
      PASS_REGULAR_EXPRESSION "on asphalt (9[5-9]|100)\\.[0-9] %"
      FAIL_REGULAR_EXPRESSION "NOT done;wall hits  [1-9]")
  endif()

  add_test(NAME io_replay_same_checksum
           COMMAND ${CMAKE_COMMAND} -DREPLAY=$<TARGET_FILE:kerb-replay> -DMODE=same
                   -DCAR=${kerb_io_c5} -DINPUTS=${PROJECT_SOURCE_DIR}/assets/inputs/slalom.csv
                   -DOTHER_INPUTS=${PROJECT_SOURCE_DIR}/assets/inputs/skidpad.csv
                   -DDURATION=20 -DWORK=${kerb_io_work}/same -P ${kerb_io_check})
  add_test(NAME io_replay_same_checksum_track
           COMMAND ${CMAKE_COMMAND} -DREPLAY=$<TARGET_FILE:kerb-replay> -DMODE=same
                   -DCAR=${kerb_io_c5} -DINPUTS=${PROJECT_SOURCE_DIR}/assets/inputs/lap_kerb_ring.csv
                   -DOTHER_INPUTS=${PROJECT_SOURCE_DIR}/assets/inputs/launch.csv
                   -DTRACK=${kerb_io_ring} -DWORK=${kerb_io_work}/same_track -P ${kerb_io_check})

  # Malformed files make kerb-replay fail and leave nothing behind.
  foreach(f ${kerb_io_corpus})
    get_filename_component(n ${f} NAME_WE)
    set(car ${kerb_io_c5})
    set(inputs ${PROJECT_SOURCE_DIR}/assets/inputs/launch.csv)
    set(track_arg "")
    if(n MATCHES "^car_")
      set(car ${f})
    elseif(n MATCHES "^script_")
      set(inputs ${f})
    else()
      set(track_arg -DTRACK=${f})
    endif()
    add_test(NAME io_replay_rejects_${n}
             COMMAND ${CMAKE_COMMAND} -DREPLAY=$<TARGET_FILE:kerb-replay> -DMODE=fail
                     -DCAR=${car} -DINPUTS=${inputs} ${track_arg}
                     -DWORK=${kerb_io_work}/reject_${n} -P ${kerb_io_check})
  endforeach()

  # The plot's marks, scale and title against the trajectory (sh and awk).
  add_test(NAME io_replay_svg_marks
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/svg_check.sh $<TARGET_FILE:kerb-replay> ${PROJECT_SOURCE_DIR}
                   ${kerb_io_work}/svg_marks)
  set_tests_properties(io_replay_svg_marks PROPERTIES LABELS io)

  # Outputs never overwrite an input, each other, a link or a device, nor
  # a user's own .partial file, and interrupted runs leave nothing behind.
  foreach(case same_outputs same_outputs_path out_is_inputs svg_is_car out_hard_link out_symlink out_fifo
               own_partial sigterm sigint)
    add_test(NAME io_replay_safety_${case}
             COMMAND ${CMAKE_COMMAND} -DREPLAY=$<TARGET_FILE:kerb-replay> -DCASE=${case}
                     -DCAR=${kerb_io_c5} -DINPUTS=${PROJECT_SOURCE_DIR}/assets/inputs/launch.csv
                     -DWORK=${kerb_io_work}/safety_${case} -P ${CMAKE_CURRENT_SOURCE_DIR}/io_replay_safety.cmake)
    set_tests_properties(io_replay_safety_${case} PROPERTIES LABELS io)
  endforeach()

  # Command lines refused when parsed, before any file is read (the car
  # named does not exist): the option and why.
  set(kerb_cli ${CMAKE_CURRENT_SOURCE_DIR}/cli_check.cmake)
  set(kerb_cli_base "--car|no_such_car.ini|--inputs|launch.csv")
  foreach(hz 1 3 0 100001 4x)
    add_test(NAME io_replay_cli_hz_${hz}
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:kerb-replay> "-DARGS=${kerb_cli_base}|--hz|${hz}"
                     -DEXIT=2 "-DSTDERR=--hz ${hz}: expected an integer 4\\.\\.100000 \\(a step lasts at most KERB_MAX_DT = 0\\.25 s\\)"
                     -P ${kerb_cli})
  endforeach()
  foreach(duration 0x10 inf nan 1e1x -1 0)
    add_test(NAME io_replay_cli_duration_${duration}
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:kerb-replay>
                     "-DARGS=${kerb_cli_base}|--duration|${duration}"
                     -DEXIT=2 "-DSTDERR=--duration ${duration}: expected seconds > 0, a plain decimal number"
                     -P ${kerb_cli})
  endforeach()
  # The smallest rate and a decimal with an exponent are accepted.
  add_test(NAME io_replay_cli_hz_4_duration_1e1
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:kerb-replay>
                   "-DARGS=--car|${kerb_io_c5}|--inputs|${PROJECT_SOURCE_DIR}/assets/inputs/launch.csv|--hz|4|--duration|1e1"
                   -DEXIT=0 "-DSTDOUT=4 Hz, 40 steps" -P ${kerb_cli})
  set_tests_properties(io_replay_cli_hz_4_duration_1e1 PROPERTIES LABELS io)

  # Without --svg nothing of the run is kept: 200,000 steps (19 MB of plot
  # samples when they were always kept) run in 16 MB of address space.
  # Sanitizers reserve far more than that, so not in their builds.
  string(FIND "${CMAKE_C_FLAGS}" "-fsanitize" kerb_io_sanitized)
  if(kerb_io_sanitized EQUAL -1 AND UNIX)
    add_test(NAME io_replay_streams_without_svg
             COMMAND sh -c "ulimit -v 16384 && exec \"$0\" --car \"$1\" --inputs \"$2\" --duration 200 --hz 1000"
                     $<TARGET_FILE:kerb-replay> ${kerb_io_c5} ${PROJECT_SOURCE_DIR}/assets/inputs/launch.csv)
    set_tests_properties(io_replay_streams_without_svg PROPERTIES LABELS io PASS_REGULAR_EXPRESSION "200000 steps")
  endif()
  # With --svg, a run longer than the plot keeps (65,536 steps) is thinned
  # and still plotted to its end.
  add_test(NAME io_replay_long_plot
           COMMAND ${CMAKE_COMMAND} -DREPLAY=$<TARGET_FILE:kerb-replay> -DMODE=run
                   -DCAR=${kerb_io_c5} -DINPUTS=${PROJECT_SOURCE_DIR}/assets/inputs/launch.csv
                   -DHZ=1000 -DDURATION=70 -DWORK=${kerb_io_work}/long_plot -P ${kerb_io_check})

  add_test(NAME io_replay_help COMMAND kerb-replay --help)
  set_tests_properties(io_replay_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: kerb-replay")
  add_test(NAME io_replay_bad_option COMMAND kerb-replay --car ${kerb_io_c5} --bogus)
  set_tests_properties(io_replay_bad_option PROPERTIES WILL_FAIL TRUE)
endif()
