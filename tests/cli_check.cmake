# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
# cmake -P script: a program's command line is refused (or accepted) with
# the message it must give.
#   -DPROGRAM=exe -DARGS=a|b|c -DEXIT=n [-DSTDERR=regex] [-DSTDOUT=regex]
# Runs PROGRAM with ARGS ('|' between arguments) and checks its exit status
# and that its standard error (or output) matches the regex.
include(${CMAKE_CURRENT_LIST_DIR}/script_common.cmake)
kerb_script_require(cli_check PROGRAM ARGS EXIT)
string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND ${PROGRAM} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL EXIT)
  message(FATAL_ERROR "${args}: exit ${rc}, expected ${EXIT}:\n${out}${err}")
endif()
if(DEFINED STDERR AND NOT err MATCHES "${STDERR}")
  message(FATAL_ERROR "${args}: stderr does not match '${STDERR}':\n${err}")
endif()
if(DEFINED STDOUT AND NOT out MATCHES "${STDOUT}")
  message(FATAL_ERROR "${args}: stdout does not match '${STDOUT}':\n${out}")
endif()
message(STATUS "${args}: exit ${rc}: ${err}")
