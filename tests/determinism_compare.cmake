# Runs each program of PROGRAMS on the same input script and requires every
# one to print the same final "checksum 0x..." line.
#   cmake "-DPROGRAMS=a;b;c" -DINPUTS=script.csv -P determinism_compare.cmake
set(reference "")
foreach(program IN LISTS PROGRAMS)
  execute_process(COMMAND ${program} ${INPUTS}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  get_filename_component(name ${program} NAME)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name} failed (${rc}):\n${out}${err}")
  endif()
  string(REGEX MATCH "\nchecksum 0x[0-9a-f]+" sum "\n${out}")
  string(STRIP "${sum}" sum)
  if(NOT sum)
    message(FATAL_ERROR "${name}: no checksum in the output:\n${out}")
  endif()
  message(STATUS "${name}:\n${out}")
  if(NOT reference)
    set(reference "${sum}")
  elseif(NOT sum STREQUAL reference)
    message(FATAL_ERROR "${name} printed ${sum}, the first program ${reference}")
  endif()
endforeach()
message(STATUS "all builds agree: ${reference}")
