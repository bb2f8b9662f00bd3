# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
# cmake -P script: kerb-replay never loses data through its outputs.
#   -DREPLAY=exe -DCAR=car.ini -DINPUTS=script.csv -DWORK=dir -DCASE=name
# same_outputs      --out X --svg X: refused, X (which exists) unchanged
# same_outputs_path --out X --svg ./X, X not there yet: refused, no X made
# out_is_inputs     --out naming the input script: refused, script unchanged
# svg_is_car        --svg naming the car file: refused, car file unchanged
# out_hard_link     --out a hard link to the script: refused, unchanged
# out_symlink       --out a symbolic link: refused (not written through),
#                   the link and its target unchanged
# out_fifo          --out a FIFO: refused, still a FIFO
# own_partial       the user's own X.partial is neither truncated nor removed
# sigterm, sigint   a run killed while writing leaves no output and no
#                   temporary behind
# Every case: no file is left behind but the outputs of a successful run.
include(${CMAKE_CURRENT_LIST_DIR}/script_common.cmake)
kerb_script_require(io_replay_safety REPLAY CAR INPUTS WORK CASE)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(COPY ${CAR} DESTINATION ${WORK})
file(COPY ${INPUTS} DESTINATION ${WORK})
get_filename_component(car_name ${CAR} NAME)
get_filename_component(inputs_name ${INPUTS} NAME)
set(car ${WORK}/${car_name})
set(inputs ${WORK}/${inputs_name})
file(READ ${car} car_text)
file(READ ${inputs} inputs_text)
set(base --car ${car} --inputs ${inputs} --duration 1)
set(made "") # what a case's successful run writes

# Runs kerb-replay with ARGN in WORK; it must fail and say so on stderr.
function(expect_refused what)
  listing(before)
  set(before ${before} PARENT_SCOPE)
  execute_process(COMMAND ${REPLAY} ${base} ${ARGN} WORKING_DIRECTORY ${WORK}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0 OR err STREQUAL "")
    message(FATAL_ERROR "${what}: kerb-replay ${ARGN} exited ${rc} with stderr '${err}'")
  endif()
  message(STATUS "${what}: refused: ${err}")
endfunction()

function(expect_text file text)
  file(READ ${file} now)
  if(NOT now STREQUAL text)
    message(FATAL_ERROR "${file} was changed")
  endif()
endfunction()

function(listing var)
  file(GLOB names RELATIVE ${WORK} ${WORK}/*)
  set(${var} ${names} PARENT_SCOPE)
endfunction()

if(CASE STREQUAL "same_outputs")
  file(WRITE ${WORK}/X "keep")
  expect_refused(${CASE} --out X --svg X)
  expect_text(${WORK}/X "keep")
elseif(CASE STREQUAL "same_outputs_path")
  expect_refused(${CASE} --out X --svg ./X)
  if(EXISTS ${WORK}/X)
    message(FATAL_ERROR "X was written")
  endif()
elseif(CASE STREQUAL "out_is_inputs")
  expect_refused(${CASE} --out ${inputs})
elseif(CASE STREQUAL "svg_is_car")
  expect_refused(${CASE} --svg ${car_name})
elseif(CASE STREQUAL "out_hard_link")
  file(CREATE_LINK ${inputs} ${WORK}/link.csv)
  expect_refused(${CASE} --out link.csv)
  expect_text(${WORK}/link.csv "${inputs_text}")
elseif(CASE STREQUAL "out_symlink")
  file(WRITE ${WORK}/target.csv "keep")
  file(CREATE_LINK target.csv ${WORK}/link.csv SYMBOLIC)
  expect_refused(${CASE} --out link.csv)
  if(NOT IS_SYMLINK ${WORK}/link.csv)
    message(FATAL_ERROR "link.csv is no longer a symbolic link")
  endif()
  expect_text(${WORK}/target.csv "keep")
elseif(CASE STREQUAL "out_fifo")
  find_program(MKFIFO mkfifo REQUIRED)
  kerb_script_run("mkfifo" out ${MKFIFO} ${WORK}/fifo)
  expect_refused(${CASE} --out fifo)
  execute_process(COMMAND test -p ${WORK}/fifo RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the FIFO was replaced")
  endif()
elseif(CASE STREQUAL "own_partial")
  file(WRITE ${WORK}/X.partial "mine")
  file(WRITE ${WORK}/Y.svg.partial "mine too")
  set(made X Y.svg)
  listing(before)
  execute_process(COMMAND ${REPLAY} ${base} --out X --svg Y.svg WORKING_DIRECTORY ${WORK}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/X OR NOT EXISTS ${WORK}/Y.svg)
    message(FATAL_ERROR "the replay failed (${rc}): ${err}")
  endif()
  expect_text(${WORK}/X.partial "mine")
  expect_text(${WORK}/Y.svg.partial "mine too")
elseif(CASE STREQUAL "sigterm" OR CASE STREQUAL "sigint")
  find_program(TIMEOUT timeout REQUIRED)
  string(TOUPPER ${CASE} sig)
  string(SUBSTRING ${sig} 3 -1 sig)
  # A replay of a day at 100 Hz: still stepping when the signal comes.
  listing(before)
  execute_process(COMMAND ${TIMEOUT} -s ${sig} 1 ${REPLAY} --car ${car} --inputs ${inputs}
                          --duration 86400 --hz 100 --out X.csv --svg X.svg
                  WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 124)
    message(FATAL_ERROR "kerb-replay was not stopped by SIG${sig} (${rc}): ${err}")
  endif()
  if(EXISTS ${WORK}/X.csv OR EXISTS ${WORK}/X.svg)
    message(FATAL_ERROR "an interrupted run left an output")
  endif()
else()
  message(FATAL_ERROR "unknown CASE ${CASE}")
endif()
expect_text(${car} "${car_text}")
expect_text(${inputs} "${inputs_text}")
listing(after)
list(REMOVE_ITEM after ${before} ${made})
if(after)
  message(FATAL_ERROR "files left behind: ${after}")
endif()
