# SPDX-License-Identifier: MIT
kerb_library(kerb EXPORT_NAME kerb EXPORT_SET kerbTargets
  HEADERS kerb.h kerb_export.h kerb_track.h kerb_report.h kerb_loop.h kerb_driver.h
  SOURCES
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
  car_state.c
  differential.c
  batch.c
  body.c
  track.c
  track_line.c
  racing_line.c
  lap_timer.c
  driver.c
  report.c
  loop.c
)
target_compile_features(kerb PUBLIC c_std_99)
set_target_properties(kerb PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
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
find_library(KERB_LIBM m)
if(KERB_LIBM)
  target_link_libraries(kerb PUBLIC m)
endif()

