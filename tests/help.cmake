# SPDX-License-Identifier: MIT
# Every demo program's --help: usage on stdout, exit 0 (demo/CMakeLists.txt
# lists the programs).
foreach(program IN LISTS KERB_DEMO_PROGRAMS)
  add_test(NAME help_${program}
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${program}> -DNAME=${program}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/help_check.cmake)
  set_tests_properties(help_${program} PROPERTIES LABELS help)
endforeach()
