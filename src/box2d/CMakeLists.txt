# kerb_box2d: the Box2D 2.4 adapter. One C++ translation unit behind a C99
# header; C programs link it like any C library.
enable_language(CXX)
find_package(box2d 2.4 CONFIG REQUIRED)

add_library(kerb_box2d kerb_box2d.cpp)
add_library(kerb::box2d ALIAS kerb_box2d)
target_include_directories(kerb_box2d PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(kerb_box2d PROPERTIES
  CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
  VERSION ${PROJECT_VERSION} SOVERSION ${KERB_SOVERSION}
  EXPORT_NAME box2d)
target_compile_definitions(kerb_box2d PRIVATE KERB_BUILDING)
if(BUILD_SHARED_LIBS)
  target_compile_definitions(kerb_box2d PUBLIC KERB_SHARED)
endif()
target_link_libraries(kerb_box2d
  PUBLIC kerb::kerb
  PRIVATE box2d::box2d $<BUILD_INTERFACE:kerb_build_flags>)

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
  install(TARGETS kerb_box2d EXPORT kerbBox2dTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT kerbBox2dTargets NAMESPACE kerb::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kerb)
  install(FILES ${PROJECT_SOURCE_DIR}/include/kerb/kerb_box2d.h
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kerb)
endif()
