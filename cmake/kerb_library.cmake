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
