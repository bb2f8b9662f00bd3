# SPDX-License-Identifier: MIT
# One bounded libFuzzer session on a fresh copy of the seed corpus.
#   cmake -DFUZZER=... -DSEEDS=dir -DWORK_DIR=dir -DSECONDS=20 -P fuzz_session.cmake
# Fails if the fuzzer reports a crash, leak, timeout or failed check; the
# input that caused it is left in WORK_DIR (crash-*, leak-*, timeout-*).
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/corpus)
file(GLOB seeds ${SEEDS}/*)
if(NOT seeds)
  message(FATAL_ERROR "no seeds in ${SEEDS}")
endif()
file(COPY ${seeds} DESTINATION ${WORK_DIR}/corpus)
list(LENGTH seeds seed_count)
execute_process(
  COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=10 -rss_limit_mb=2048
          -max_len=65536 -print_final_stats=1 -artifact_prefix=${WORK_DIR}/
          ${WORK_DIR}/corpus
  WORKING_DIRECTORY ${WORK_DIR}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(WRITE ${WORK_DIR}/fuzz.log "${out}${err}")
string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" runs "${err}")
string(REGEX MATCH "#[0-9]+[^\n]*DONE[^\n]*" done "${err}")
file(GLOB artifacts ${WORK_DIR}/crash-* ${WORK_DIR}/leak-* ${WORK_DIR}/timeout-* ${WORK_DIR}/oom-*)
if(NOT rc EQUAL 0 OR artifacts)
  string(LENGTH "${err}" len)
  if(len GREATER 6000)
    math(EXPR start "${len} - 6000")
    string(SUBSTRING "${err}" ${start} 6000 err)
  endif()
  message(FATAL_ERROR "fuzzer failed (exit ${rc}); inputs: ${artifacts}\n${err}")
endif()
message(STATUS "${seed_count} seeds, ${SECONDS} s: ${runs}; ${done}")
