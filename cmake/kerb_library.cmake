# SPDX-License-Identifier: MIT
# kerb_library(TARGET EXPORT_NAME name EXPORT_SET set HEADERS h... SOURCES s...)
#
# What every kerb library shares: the kerb::<name> alias, the public include
# directory, version and SONAME, hidden symbols exported through KERB_API
# (KERB_BUILDING, and KERB_SHARED for users of a shared build), kerb's
# warning and determinism flags, and its install rules (library into
# EXPORT_SET, headers under include/kerb). Language standards and
# dependencies stay with each target.
function(kerb_library target)
  cmake_parse_arguments(L "" "EXPORT_NAME;EXPORT_SET" "HEADERS;SOURCES" ${ARGN})
  add_library(${target} ${L_SOURCES})
  add_library(kerb::${L_EXPORT_NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(${target} PROPERTIES
    VERSION ${PROJECT_VERSION} SOVERSION ${KERB_SOVERSION}
    EXPORT_NAME ${L_EXPORT_NAME})
  target_compile_definitions(${target} PRIVATE KERB_BUILDING)
  if(BUILD_SHARED_LIBS)
    target_compile_definitions(${target} PUBLIC KERB_SHARED)
  endif()
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:kerb_build_flags>)
  if(KERB_INSTALL)
    install(TARGETS ${target} EXPORT ${L_EXPORT_SET}
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
      RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    list(TRANSFORM L_HEADERS PREPEND ${PROJECT_SOURCE_DIR}/include/kerb/)
    install(FILES ${L_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kerb)
  endif()
endfunction()

# kerb_pkg_config(TARGET STEM stem [REQUIRES pkg...] [STATIC_LIBS flag...])
#
# Writes and installs <stem>.pc (from cmake/<stem>.pc.in) for a kerb
# library that needs the pkg-config packages REQUIRES. A static library
# needs them, and STATIC_LIBS (link flags such as the C++ runtime), on
# every link line; a shared one records them itself, so they are private.
function(kerb_pkg_config target)
  cmake_parse_arguments(P "" "STEM" "REQUIRES;STATIC_LIBS" ${ARGN})
  if(NOT KERB_INSTALL)
    return()
  endif()
  string(REPLACE ";" ", " requires "${P_REQUIRES}")
  get_target_property(type ${target} TYPE)
  set(KERB_PC_REQUIRES "")
  set(KERB_PC_REQUIRES_PRIVATE "")
  set(KERB_PC_LIBS "")
  if(type STREQUAL "STATIC_LIBRARY")
    if(requires)
      set(KERB_PC_REQUIRES ", ${requires}")
    endif()
    string(REPLACE ";" " " KERB_PC_LIBS "${P_STATIC_LIBS}")
  else()
    set(KERB_PC_REQUIRES_PRIVATE "${requires}")
  endif()
  # The prefix relative to the .pc file's own directory, so an install
  # moved elsewhere, or made with `cmake --install --prefix`, still points
  # at itself. An absolute libdir names no prefix: use the configured one.
  if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
    set(KERB_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  else()
    file(RELATIVE_PATH up "/root/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/root")
    set(KERB_PC_PREFIX "\${pcfiledir}/${up}")
  endif()
  foreach(dir LIBDIR INCLUDEDIR)
    if(IS_ABSOLUTE "${CMAKE_INSTALL_${dir}}")
      set(KERB_PC_${dir} "${CMAKE_INSTALL_${dir}}")
    else()
      set(KERB_PC_${dir} "\${prefix}/${CMAKE_INSTALL_${dir}}")
    endif()
  endforeach()
  configure_file(${PROJECT_SOURCE_DIR}/cmake/${P_STEM}.pc.in ${PROJECT_BINARY_DIR}/${P_STEM}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/${P_STEM}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endfunction()
