# SPDX-License-Identifier: MIT
# Runs each program of PROGRAMS on the same input script and requires every
# one to print the same final "checksum 0x..." line.
#   cmake "-DPROGRAMS=a;b;c" -DINPUTS=script.csv -P determinism_compare.cmake
include(${CMAKE_CURRENT_LIST_DIR}/script_common.cmake)
kerb_script_require(determinism_compare PROGRAMS INPUTS)
set(reference "")
foreach(program IN LISTS PROGRAMS)
  get_filename_component(name ${program} NAME)
  kerb_script_run("${name}" out ${program} ${INPUTS})
  kerb_script_checksum("${out}" sum) # the last line's: all variants together
  message(STATUS "${name}:\n${out}")
  if(NOT reference)
    set(reference "${sum}")
  elseif(NOT sum STREQUAL reference)
    message(FATAL_ERROR "${name} printed ${sum}, the first program ${reference}")
  endif()
endforeach()
message(STATUS "all builds agree: ${reference}")
