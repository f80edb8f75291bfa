# SPDX-License-Identifier: MIT
# One fuzz target per parser: fuzz/fuzz_<parser>.c defines LLVMFuzzerTestOneInput. With
# GP_FUZZ=ON (clang) each links libFuzzer; otherwise each links standalone_main.c, which
# replays fuzz/corpus/<parser>/ under ctest (gp.fuzz.<parser>).
if(GP_FUZZ)
  # The parsers live in the library: without coverage instrumentation there libFuzzer is blind.
  target_compile_options(gp_objects PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
endif()
file(GLOB GP_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.c)
foreach(src ${GP_FUZZ_SOURCES})
  get_filename_component(exe ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" parser ${exe})
  if(GP_FUZZ)
    add_executable(${exe} ${src})
    target_compile_options(${exe} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer,address,undefined)
  else()
    add_executable(${exe} ${src} standalone_main.c)
    add_test(NAME gp.fuzz.${parser}
             COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${parser})
  endif()
  target_include_directories(${exe} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  # src/ headers name the dependencies' own (openexr.h, tiffio.h).
  target_link_libraries(${exe} PRIVATE glossprint_static ${GP_DEPS})
endforeach()
