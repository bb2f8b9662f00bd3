# SPDX-License-Identifier: MIT
# What the cmake -P test scripts share; they include() it.

# kerb_script_require(SCRIPT VAR...): stops unless each -DVAR=... is given.
function(kerb_script_require script)
  foreach(var ${ARGN})
    if(NOT DEFINED ${var})
      message(FATAL_ERROR "${script}: -D${var}=... is required")
    endif()
  endforeach()
endfunction()

# kerb_script_run(WHAT OUT_VAR COMMAND...): runs the command and stops, with
# its output, unless it exits with 0; its standard output goes to OUT_VAR.
function(kerb_script_run what out_var)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}${err}")
  endif()
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

# kerb_script_checksum(TEXT VAR): the last "checksum 0x..." in TEXT, in lower
# case, into VAR; stops if there is none.
function(kerb_script_checksum text var)
  string(REGEX MATCHALL "checksum 0x[0-9a-fA-F]+" sums "${text}")
  if(NOT sums)
    message(FATAL_ERROR "no checksum in:\n${text}")
  endif()
  list(GET sums -1 sum)
  string(TOLOWER "${sum}" sum)
  set(${var} "${sum}" PARENT_SCOPE)
endfunction()
