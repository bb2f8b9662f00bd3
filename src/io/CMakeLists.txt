# kerb_io: car files, input scripts and track files. inih comes from Debian's
# libinih-dev through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)

add_library(kerb_io
  io_common.c
  car_file.c
  input_script.c
  track_file.c
)
add_library(kerb::io ALIAS kerb_io)
target_include_directories(kerb_io PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(kerb_io PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  VERSION ${PROJECT_VERSION} SOVERSION ${KERB_SOVERSION}
  EXPORT_NAME io)
target_compile_definitions(kerb_io PRIVATE KERB_BUILDING)
if(BUILD_SHARED_LIBS)
  target_compile_definitions(kerb_io PUBLIC KERB_SHARED)
endif()
target_link_libraries(kerb_io PUBLIC kerb)
# inih stays private. The imported target only exists in this build, so the
# installed kerb_io records the plain library name for static consumers
# (libinih is then found on the default linker path).
target_link_libraries(kerb_io PRIVATE
  $<BUILD_INTERFACE:PkgConfig::INIH>
  $<BUILD_INTERFACE:kerb_build_flags>)
if(NOT BUILD_SHARED_LIBS)
  target_link_libraries(kerb_io INTERFACE $<INSTALL_INTERFACE:inih>)
endif()

if(KERB_INSTALL)
  install(TARGETS kerb_io EXPORT kerbTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES ${PROJECT_SOURCE_DIR}/include/kerb/kerb_io.h
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kerb)
endif()
