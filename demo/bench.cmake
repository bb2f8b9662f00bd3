# SPDX-License-Identifier: MIT
# kerb-bench: the benchmark (standalone integrator, and inside Box2D when the
# adapter is built). Its ctests are in tests/bench.cmake.
add_executable(kerb-bench ${CMAKE_CURRENT_LIST_DIR}/kerb_bench.c ${CMAKE_CURRENT_LIST_DIR}/bench_fleet.c
  ${CMAKE_CURRENT_LIST_DIR}/bench_compare.c)
target_link_libraries(kerb-bench PRIVATE kerb::kerb kerb_demo_assets kerb_build_flags ${CMAKE_DL_LIBS})
if(TARGET kerb_io)
  target_link_libraries(kerb-bench PRIVATE kerb::io)
  target_compile_definitions(kerb-bench PRIVATE KERB_BENCH_HAVE_IO)
  if(TARGET kerb_box2d)
    target_link_libraries(kerb-bench PRIVATE kerb::box2d)
    target_compile_definitions(kerb-bench PRIVATE KERB_BENCH_HAVE_BOX2D)
  endif()
endif()
find_library(KERB_BENCH_LIBM m)
if(KERB_BENCH_LIBM)
  target_link_libraries(kerb-bench PRIVATE ${KERB_BENCH_LIBM})
endif()
set_target_properties(kerb-bench PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
