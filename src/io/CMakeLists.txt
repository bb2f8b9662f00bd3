# SPDX-License-Identifier: MIT
# kerb_io: car files, input scripts and track files. inih comes from Debian's
# libinih-dev through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)

kerb_library(kerb_io EXPORT_NAME io EXPORT_SET kerbTargets
  HEADERS kerb_io.h
  SOURCES io_common.c car_file.c input_script.c track_file.c)
set_target_properties(kerb_io PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(kerb_io PUBLIC kerb)
# inih stays private. The imported target only exists in this build, so the
# installed kerb_io records the plain library name for static consumers
# (libinih is then found on the default linker path).
target_link_libraries(kerb_io PRIVATE $<BUILD_INTERFACE:PkgConfig::INIH>)
if(NOT BUILD_SHARED_LIBS)
  target_link_libraries(kerb_io INTERFACE $<INSTALL_INTERFACE:inih>)
endif()
kerb_pkg_config(kerb_io STEM kerb-io REQUIRES inih)

