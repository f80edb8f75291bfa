# SPDX-License-Identifier: MIT
# Benchmarks: bench/bench_<name>.c, built but never run by ctest (see bench/RESULTS.md).
file(GLOB GP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${GP_BENCH_SOURCES})
  get_filename_component(exe ${src} NAME_WE)
  add_executable(${exe} ${src})
  target_include_directories(${exe} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  # src/ headers name the dependencies' own (openexr.h, tiffio.h).
  target_link_libraries(${exe} PRIVATE glossprint_static ${GP_DEPS})
  target_compile_definitions(${exe} PRIVATE GP_DATA_DIR="${GP_DATA_DIR}"
                             GP_CLI_PATH="$<TARGET_FILE:glossprint>")
  add_dependencies(${exe} glossprint)
endforeach()
