# SPDX-License-Identifier: MIT
# Each bundled car reproduces the published figures named in its file.
if(TARGET kerb_io)
  add_executable(test_calibration test_calibration.c)
  target_link_libraries(test_calibration PRIVATE kerb_io kerb::kerb PkgConfig::CMOCKA kerb_build_flags m)
  set_target_properties(test_calibration PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_include_directories(test_calibration PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  file(GLOB kerb_calibration_cars ${PROJECT_SOURCE_DIR}/assets/cars/*.ini)
  foreach(car ${kerb_calibration_cars})
    get_filename_component(n ${car} NAME_WE)
    add_test(NAME calibration_${n} COMMAND test_calibration ${car})
    set_tests_properties(calibration_${n} PROPERTIES LABELS calibration
                         ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
  endforeach()
endif()
