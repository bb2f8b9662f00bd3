# SPDX-License-Identifier: MIT
# cmake -P script: PROGRAM --help prints its usage on standard output, nothing
# on standard error, and exits with 0.
#   -DPROGRAM=exe -DNAME=kerb-replay
include(${CMAKE_CURRENT_LIST_DIR}/script_common.cmake)
kerb_script_require(help_check PROGRAM NAME)
execute_process(COMMAND ${PROGRAM} --help RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NAME} --help exited with ${rc}:\n${out}${err}")
endif()
if(NOT out MATCHES "^usage: ${NAME} ")
  message(FATAL_ERROR "${NAME} --help: standard output does not start with 'usage: ${NAME} ':\n${out}")
endif()
if(NOT err STREQUAL "")
  message(FATAL_ERROR "${NAME} --help wrote to standard error:\n${err}")
endif()
message(STATUS "${out}")
