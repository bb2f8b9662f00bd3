# Installs a kerb build tree into a scratch prefix, then configures, builds
# and runs tests/package/box2d_consumer against it.
#   cmake -DKERB_BUILD_DIR=<build> -DCONSUMER_DIR=<src> -DWORK_DIR=<scratch>
#         [-DGENERATOR=<gen>] [-DC_COMPILER=<cc>] -P box2d_package.cmake
foreach(var KERB_BUILD_DIR CONSUMER_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "${var} is not set")
  endif()
endforeach()

set(prefix ${WORK_DIR}/prefix)
set(build ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run("install" ${CMAKE_COMMAND} --install ${KERB_BUILD_DIR} --prefix ${prefix})

set(configure ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${build} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=Release)
if(DEFINED GENERATOR AND NOT GENERATOR STREQUAL "")
  list(APPEND configure -G ${GENERATOR})
endif()
if(DEFINED C_COMPILER AND NOT C_COMPILER STREQUAL "")
  list(APPEND configure -DCMAKE_C_COMPILER=${C_COMPILER})
endif()
# A sanitizer build's libraries need the same flags in the consumer.
if(DEFINED C_FLAGS)
  list(APPEND configure "-DCMAKE_C_FLAGS=${C_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINK_FLAGS}")
endif()
run("configure consumer" ${configure})
run("build consumer" ${CMAKE_COMMAND} --build ${build})
run("run consumer" ${build}/box2d_consumer)
message(STATUS "${last_output}")
