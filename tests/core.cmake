# SPDX-License-Identifier: MIT
# Packaging: kerb can be installed and found three ways.
foreach(mode find_package pkg-config subdirectory)
  kerb_add_package_test(package_${mode} MODE ${mode})
endforeach()
# The demo programs and the bundled assets, installed.
if(KERB_DEMO_PROGRAMS)
  string(REPLACE ";" "," kerb_programs "${KERB_DEMO_PROGRAMS}")
  kerb_add_package_test(package_programs MODE programs DEFINES "PROGRAMS=${kerb_programs}")
endif()

# The public headers compile as C++ too.
include(CheckLanguage)
check_language(CXX)
if(CMAKE_CXX_COMPILER)
  enable_language(CXX)
  add_executable(test_headers_cxx test_headers_cxx.cpp)
  target_link_libraries(test_headers_cxx PRIVATE kerb::kerb)
  add_test(NAME test_headers_cxx COMMAND test_headers_cxx)
endif()
