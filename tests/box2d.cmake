# Tests of the Box2D adapter (kerb_box2d). Included by tests/CMakeLists.txt.
if(TARGET kerb_box2d)
  enable_language(CXX)

  # The adapter from C: walls, surfaces, contacts, agreement, API.
  kerb_add_test(test_box2d SOURCES test_box2d.c LIBS kerb::box2d m LABELS box2d)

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
    add_test(NAME box2d_package
      COMMAND ${CMAKE_COMMAND} -DMODE=box2d -DKERB_BUILD_DIR=${PROJECT_BINARY_DIR}
        -DKERB_SOURCE_DIR=${PROJECT_SOURCE_DIR}
        -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/box2d_package
        -DC_COMPILER=${CMAKE_C_COMPILER}
        "-DC_FLAGS=${CMAKE_C_FLAGS}" "-DLINK_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
        -P ${CMAKE_CURRENT_SOURCE_DIR}/package/core_package.cmake)
    set_tests_properties(box2d_package PROPERTIES LABELS "box2d;package" TIMEOUT 300
                         RESOURCE_LOCK kerb_install)
  endif()
endif()
