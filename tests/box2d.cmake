# SPDX-License-Identifier: MIT
# Tests of the Box2D adapter (kerb_box2d). Included by tests/CMakeLists.txt.
if(TARGET kerb_box2d)
  enable_language(CXX)

  # The adapter from C: walls, surfaces, contacts, agreement, API.
  kerb_add_test(test_box2d SOURCES test_box2d.c LIBS kerb::box2d m LABELS box2d)

  # The driver on every bundled car and track, on both integrators.
  file(GLOB kerb_driver_cars ${PROJECT_SOURCE_DIR}/assets/cars/*.ini)
  file(GLOB kerb_driver_tracks ${PROJECT_SOURCE_DIR}/assets/tracks/*.ini)
  list(JOIN kerb_driver_cars "|" kerb_driver_cars)
  list(JOIN kerb_driver_tracks "|" kerb_driver_tracks)
  kerb_add_test(test_driver SOURCES test_driver.c LIBS kerb::box2d kerb::io m LABELS box2d)
  target_compile_definitions(test_driver PRIVATE "KERB_DRIVER_CARS=\"${kerb_driver_cars}\""
                             "KERB_DRIVER_TRACKS=\"${kerb_driver_tracks}\"")
  set_tests_properties(test_driver PROPERTIES TIMEOUT 600)

  # The header from C++, with typed access to the Box2D objects.
  find_package(box2d 2.4 CONFIG REQUIRED)
  add_executable(test_box2d_cxx test_box2d_cxx.cpp)
  target_link_libraries(test_box2d_cxx PRIVATE kerb::box2d box2d::box2d kerb_build_flags)
  set_target_properties(test_box2d_cxx PROPERTIES CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON
                        CXX_EXTENSIONS OFF)
  add_test(NAME test_box2d_cxx COMMAND test_box2d_cxx)
  set_tests_properties(test_box2d_cxx PROPERTIES LABELS box2d)

  # A plain C program builds against kerb::box2d from an install prefix.
  if(KERB_INSTALL)
    kerb_add_package_test(box2d_package MODE box2d LABELS box2d)
    # And with `pkg-config kerb-box2d`, no CMake.
    kerb_add_package_test(box2d_package_pkg-config MODE pkg-config-box2d LABELS box2d)
  endif()
endif()
