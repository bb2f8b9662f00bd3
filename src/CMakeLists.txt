add_library(kerb
  version.c
  def.c
  presets.c
  engine.c
  gearbox.c
  driveline.c
  tyre.c
  load.c
  resistance.c
  brakes.c
  steering.c
  assists.c
  car.c
  body.c
  track.c
  report.c
  loop.c
)
add_library(kerb::kerb ALIAS kerb)
target_include_directories(kerb PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(kerb PUBLIC c_std_99)
set_target_properties(kerb PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  VERSION ${PROJECT_VERSION} SOVERSION ${KERB_SOVERSION}
  EXPORT_NAME kerb)
target_compile_definitions(kerb PRIVATE KERB_BUILDING)
if(KERB_LTO)
  # The parts are small functions in separate files; inlining across them
  # pays. Results stay bit-identical: no fast-math, no contraction.
  include(CheckIPOSupported)
  check_ipo_supported(RESULT kerb_ipo OUTPUT kerb_ipo_why LANGUAGES C)
  if(kerb_ipo)
    set_property(TARGET kerb PROPERTY INTERPROCEDURAL_OPTIMIZATION TRUE)
  else()
    message(STATUS "kerb: link-time optimisation not available: ${kerb_ipo_why}")
  endif()
endif()
if(BUILD_SHARED_LIBS)
  target_compile_definitions(kerb PUBLIC KERB_SHARED)
endif()
target_link_libraries(kerb PRIVATE $<BUILD_INTERFACE:kerb_build_flags>)
find_library(KERB_LIBM m)
if(KERB_LIBM)
  target_link_libraries(kerb PUBLIC m)
endif()

if(KERB_INSTALL)
  install(TARGETS kerb EXPORT kerbTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES ${PROJECT_SOURCE_DIR}/include/kerb/kerb.h
                ${PROJECT_SOURCE_DIR}/include/kerb/kerb_export.h
                ${PROJECT_SOURCE_DIR}/include/kerb/kerb_track.h
                ${PROJECT_SOURCE_DIR}/include/kerb/kerb_report.h
                ${PROJECT_SOURCE_DIR}/include/kerb/kerb_loop.h
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kerb)
endif()
