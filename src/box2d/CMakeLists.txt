# SPDX-License-Identifier: MIT
# kerb_box2d: the Box2D 2.4 adapter. One C++ translation unit behind a C99
# header; C programs link it like any C library.
enable_language(CXX)
find_package(box2d 2.4 CONFIG REQUIRED)

kerb_library(kerb_box2d EXPORT_NAME box2d EXPORT_SET kerbBox2dTargets
  HEADERS kerb_box2d.h
  SOURCES kerb_box2d.cpp)
set_target_properties(kerb_box2d PROPERTIES CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_link_libraries(kerb_box2d PUBLIC kerb::kerb PRIVATE box2d::box2d)

# A static kerb_box2d carries C++ code into C programs, which CMake links with
# the C driver: name the C++ runtime (what the C++ driver adds over the C one,
# libstdc++ with GCC) in its link interface. A shared library records it itself.
get_target_property(kerb_box2d_type kerb_box2d TYPE)
if(kerb_box2d_type STREQUAL "STATIC_LIBRARY")
  set(kerb_cxx_runtime ${CMAKE_CXX_IMPLICIT_LINK_LIBRARIES})
  if(CMAKE_C_IMPLICIT_LINK_LIBRARIES)
    list(REMOVE_ITEM kerb_cxx_runtime ${CMAKE_C_IMPLICIT_LINK_LIBRARIES})
  endif()
  target_link_libraries(kerb_box2d INTERFACE ${kerb_cxx_runtime})
endif()

if(KERB_INSTALL)
  install(EXPORT kerbBox2dTargets NAMESPACE kerb::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kerb)
endif()

# pkg-config: a C program links a static adapter with the C driver, so it
# names the C++ runtime too.
set(kerb_cxx_runtime_flags "")
foreach(lib ${kerb_cxx_runtime})
  if(lib MATCHES "^-")
    list(APPEND kerb_cxx_runtime_flags ${lib})
  else()
    list(APPEND kerb_cxx_runtime_flags -l${lib})
  endif()
endforeach()
kerb_pkg_config(kerb_box2d STEM kerb-box2d REQUIRES box2d STATIC_LIBS ${kerb_cxx_runtime_flags})
