# SPDX-License-Identifier: MIT
# cmocka from Debian ships no imported target; pkg-config provides one.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# kerb_add_test(NAME source.c [LIBS lib...]): one executable per part, one ctest.
function(kerb_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_SOURCES)
    set(T_SOURCES ${name}.c)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} kerb::kerb PkgConfig::CMOCKA kerb_build_flags)
  set_target_properties(${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout"
                       LABELS "${T_LABELS}")
endfunction()

# kerb_add_package_test(NAME MODE mode [LABELS l...] [DEFINES VAR=value...]):
# package/core_package.cmake in MODE, on an install of this build into a
# scratch prefix (one such test at a time), with this build's compiler and
# flags.
function(kerb_add_package_test name)
  cmake_parse_arguments(P "" "MODE" "LABELS;DEFINES" ${ARGN})
  list(TRANSFORM P_DEFINES PREPEND -D)
  list(APPEND P_LABELS package)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DMODE=${P_MODE} -DKERB_BUILD_DIR=${PROJECT_BINARY_DIR}
            -DKERB_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name}
            -DC_COMPILER=${CMAKE_C_COMPILER}
            "-DC_FLAGS=${CMAKE_C_FLAGS}" "-DLINK_FLAGS=${CMAKE_EXE_LINKER_FLAGS}" ${P_DEFINES}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/package/core_package.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "${P_LABELS}" TIMEOUT 300
                       RESOURCE_LOCK kerb_install)
endfunction()

# Core (one per part of the car).
foreach(part math engine gearbox driveline tyre load resistance steering car validation track report)
  kerb_add_test(test_${part} SOURCES test_${part}.c LIBS m)
endforeach()

# Other areas keep their own lists.
include(${CMAKE_CURRENT_SOURCE_DIR}/core.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/io.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/box2d.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/loop.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/bench.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/calibration.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/viewer.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/readme.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/help.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/race.cmake)

# Races: the track's line and progress along it, lap timing.
kerb_add_test(test_track_line SOURCES test_track_line.c LIBS m)
kerb_add_test(test_lap_timer SOURCES test_lap_timer.c LIBS m)

# The racing line on an analytic circle and on every bundled car and track.
if(TARGET kerb_io)
  file(GLOB kerb_racing_line_cars ${PROJECT_SOURCE_DIR}/assets/cars/*.ini)
  file(GLOB kerb_racing_line_tracks ${PROJECT_SOURCE_DIR}/assets/tracks/*.ini)
  list(JOIN kerb_racing_line_cars "|" kerb_racing_line_cars)
  list(JOIN kerb_racing_line_tracks "|" kerb_racing_line_tracks)
  kerb_add_test(test_racing_line SOURCES test_racing_line.c LIBS kerb::io m)
  target_compile_definitions(test_racing_line PRIVATE "KERB_RACING_LINE_CARS=\"${kerb_racing_line_cars}\""
                             "KERB_RACING_LINE_TRACKS=\"${kerb_racing_line_tracks}\"")
  set_tests_properties(test_racing_line PROPERTIES TIMEOUT 600)
endif()
