# SPDX-License-Identifier: MIT
# A game that vendors kerb as a subfolder: add_subdirectory(kerb).
cmake_minimum_required(VERSION 3.25)
project(kerb_subdir_consumer LANGUAGES C)
if(NOT KERB_SOURCE_DIR)
  message(FATAL_ERROR "set KERB_SOURCE_DIR to kerb's source tree")
endif()
# A vendored kerb changes nothing of its parent's: configured without a
# build type, the game keeps none (and its asserts), in the variable and
# in the cache.
set(build_type_before "${CMAKE_BUILD_TYPE}")
get_property(cached_before CACHE CMAKE_BUILD_TYPE PROPERTY VALUE)
add_subdirectory(${KERB_SOURCE_DIR} kerb)
get_property(cached_after CACHE CMAKE_BUILD_TYPE PROPERTY VALUE)
if(NOT "${CMAKE_BUILD_TYPE}" STREQUAL "${build_type_before}" OR NOT "${cached_after}" STREQUAL "${cached_before}")
  message(FATAL_ERROR "add_subdirectory(kerb) changed the parent's CMAKE_BUILD_TYPE from "
                      "'${build_type_before}' (cache '${cached_before}') to '${CMAKE_BUILD_TYPE}' (cache '${cached_after}')")
endif()
if(KERB_BUILD_TESTS OR TARGET test_car)
  message(FATAL_ERROR "kerb's tests must not build when kerb is a subproject")
endif()
add_executable(subdir_consumer ${CMAKE_CURRENT_LIST_DIR}/../core_consumer/main.c)
target_link_libraries(subdir_consumer PRIVATE kerb::kerb)
