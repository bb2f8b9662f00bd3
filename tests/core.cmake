# Packaging: kerb can be installed and found three ways.
foreach(mode find_package pkg-config subdirectory)
  add_test(NAME package_${mode}
    COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DKERB_BUILD_DIR=${PROJECT_BINARY_DIR}
            -DKERB_SOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_${mode}
            -DC_COMPILER=${CMAKE_C_COMPILER}
            "-DC_FLAGS=${CMAKE_C_FLAGS}" "-DLINK_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/package/core_package.cmake)
  set_tests_properties(package_${mode} PROPERTIES LABELS package)
endforeach()
# The installing tests share one install tree step at a time.
set_tests_properties(package_find_package package_pkg-config PROPERTIES RESOURCE_LOCK kerb_install)

# The public headers compile as C++ too.
include(CheckLanguage)
check_language(CXX)
if(CMAKE_CXX_COMPILER)
  enable_language(CXX)
  add_executable(test_headers_cxx test_headers_cxx.cpp)
  target_link_libraries(test_headers_cxx PRIVATE kerb::kerb)
  add_test(NAME test_headers_cxx COMMAND test_headers_cxx)
endif()
