# SPDX-License-Identifier: MIT
# kerb-race: a race of the three bundled cars on the Kerb Ring, run twice
# and replayed from its recording, and six cars over 3 laps of Kerb Park;
# corrupted recordings refused.
if(TARGET kerb-race)
  set(kerb_race_cars ${PROJECT_SOURCE_DIR}/assets/cars/corvette_c5.ini,${PROJECT_SOURCE_DIR}/assets/cars/golf_gti_mk4.ini,${PROJECT_SOURCE_DIR}/assets/cars/kart_kz2.ini)
  foreach(mode race corrupt)
    add_test(NAME race_ring_${mode}
             COMMAND ${CMAKE_COMMAND} -DRACE=$<TARGET_FILE:kerb-race> -DMODE=${mode}
                     -DTRACK=${PROJECT_SOURCE_DIR}/assets/tracks/kerb_ring.ini -DCARS=${kerb_race_cars} -DLAPS=2
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/race/ring_${mode}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/race_check.cmake)
    set_tests_properties(race_ring_${mode} PROPERTIES LABELS race)
  endforeach()
  # Six cars, two of each, over 3 laps of the larger track.
  add_test(NAME race_park_six_race
           COMMAND ${CMAKE_COMMAND} -DRACE=$<TARGET_FILE:kerb-race> -DMODE=race
                   -DTRACK=${PROJECT_SOURCE_DIR}/assets/tracks/kerb_park.ini
                   -DCARS=${kerb_race_cars},${kerb_race_cars} -DLAPS=3
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/race/park_six_race
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/race_check.cmake)
  set_tests_properties(race_park_six_race PROPERTIES LABELS race TIMEOUT 600)
  # On its racing line the C5 laps Kerb Park faster than on the track's own
  # line (both on Box2D, no wall touched).
  add_test(NAME race_park_racing_line_is_faster
           COMMAND sh -c "a=$(\"$0\" --track \"$1\" --car \"$2\" --laps 1 | awk '$1 == 1 && $7 == \"s\" && $10 == 0 {print $6}'); b=$(\"$0\" --track \"$1\" --car \"$2\" --laps 1 --racing-line | awk '$1 == 1 && $7 == \"s\" && $10 == 0 {print $6}'); echo \"centre line $a s, racing line $b s\"; awk -v a=\"$a\" -v b=\"$b\" 'BEGIN { exit !(a > 0 && b > 0 && b < a) }'"
                   $<TARGET_FILE:kerb-race> ${PROJECT_SOURCE_DIR}/assets/tracks/kerb_park.ini
                   ${PROJECT_SOURCE_DIR}/assets/cars/corvette_c5.ini)
  set_tests_properties(race_park_racing_line_is_faster PROPERTIES LABELS race)
  # The race's page: one file holding every car and the page's script.
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/race/html)
  add_test(NAME race_ring_html
           COMMAND sh -c "\"$0\" --track \"$1\" --car \"$2\" --laps 1 --html \"$3\" >/dev/null && grep -o '\"name\":\"[a-z0-9_.]*\"' \"$3\" | sort -u | tr '\\n' ' ' && grep -c '</html>' \"$3\""
                   $<TARGET_FILE:kerb-race> ${PROJECT_SOURCE_DIR}/assets/tracks/kerb_ring.ini ${kerb_race_cars}
                   ${CMAKE_CURRENT_BINARY_DIR}/race/html/race.html)
  set_tests_properties(race_ring_html PROPERTIES LABELS race
    PASS_REGULAR_EXPRESSION "corvette_c5.*golf_gti_mk4.*kart_kz2.* 1")
endif()
