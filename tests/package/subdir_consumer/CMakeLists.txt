# SPDX-License-Identifier: MIT
# A game that vendors kerb as a subfolder: add_subdirectory(kerb).
cmake_minimum_required(VERSION 3.25)
project(kerb_subdir_consumer LANGUAGES C)
if(NOT KERB_SOURCE_DIR)
  message(FATAL_ERROR "set KERB_SOURCE_DIR to kerb's source tree")
endif()
add_subdirectory(${KERB_SOURCE_DIR} kerb)
if(KERB_BUILD_TESTS OR TARGET test_car)
  message(FATAL_ERROR "kerb's tests must not build when kerb is a subproject")
endif()
add_executable(subdir_consumer ${CMAKE_CURRENT_LIST_DIR}/../core_consumer/main.c)
target_link_libraries(subdir_consumer PRIVATE kerb::kerb)
