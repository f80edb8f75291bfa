# SPDX-License-Identifier: MIT
# Every tests/test_<module>.c is one executable; every GP_TEST(case) in it is one ctest,
# named gp.<module>.<case>, so `ctest -R gamut` runs one module.
add_library(gp_testlib STATIC gptest.c)
target_include_directories(gp_testlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_SOURCE_DIR}/src)
# The tests reach into src/, whose headers name the dependencies' own (openexr.h, tiffio.h).
target_link_libraries(gp_testlib PUBLIC glossprint_static ${GP_DEPS})
target_compile_options(gp_testlib PRIVATE ${GP_WARNINGS})
target_compile_definitions(gp_testlib PUBLIC
  GP_DATA_DIR="${GP_DATA_DIR}"
  GP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  GP_CLI_PATH="$<TARGET_FILE:glossprint>")

file(GLOB GP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${GP_TEST_SOURCES})
  get_filename_component(exe ${src} NAME_WE)
  string(REGEX REPLACE "^test_" "" module ${exe})
  add_executable(${exe} ${src})
  target_link_libraries(${exe} PRIVATE gp_testlib)
  target_compile_options(${exe} PRIVATE ${GP_WARNINGS})
  add_dependencies(${exe} glossprint)
  # A new case in the file must re-run CMake to be registered.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src})
  file(STRINGS ${src} case_lines REGEX "^GP_TEST\\([a-z0-9_]+\\)")
  foreach(line ${case_lines})
    string(REGEX REPLACE "^GP_TEST\\(([a-z0-9_]+)\\).*" "\\1" case ${line})
    add_test(NAME gp.${module}.${case} COMMAND ${exe} ${case}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(gp.${module}.${case} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1500)
  endforeach()
endforeach()

# test_cli_separate_strips drives the command's own functions (cli_separate_begin/rows/end,
# which print --separate calls per strip), so it is built with the command's sources but main.
set(GP_CLI_PART_SOURCES ${GP_CLI_SOURCES})
list(FILTER GP_CLI_PART_SOURCES EXCLUDE REGEX "/cli/main\\.c$")
target_sources(test_cli_separate_strips PRIVATE ${GP_CLI_PART_SOURCES})
target_include_directories(test_cli_separate_strips PRIVATE ${CMAKE_SOURCE_DIR}/cli)

# The installed library, used through pkg-config and through find_package(glossprint).
if(GP_SANITIZE)
  set(GP_CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME gp.install.consumers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${CMAKE_BINARY_DIR}
                 "${GP_CONSUMER_FLAGS}")

# No call cycle between the library's files, nor between the command's: the file-level graph
# is read from the objects' defined and undefined symbols (nm). The check must also fail on two
# objects that call each other, or a pass would prove nothing.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(GP_CYCLE_CHECK ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_call_cycles.py
    --nm ${CMAKE_NM})
# The library's folders are layers too (docs/design.md, "The pipeline"): none calls a later one.
add_test(NAME gp.core.no_call_cycles
         COMMAND ${GP_CYCLE_CHECK}
                 --layers core,image,formats,appearance,measure,passes,optimize,render,report,press,calibration
                 $<TARGET_OBJECTS:gp_objects>
         COMMAND_EXPAND_LISTS)
add_test(NAME gp.cli.no_call_cycles COMMAND ${GP_CYCLE_CHECK} $<TARGET_OBJECTS:glossprint>
         COMMAND_EXPAND_LISTS)
add_library(gp_cycle_sample OBJECT call_cycles/ping.c call_cycles/pong.c)
target_compile_options(gp_cycle_sample PRIVATE ${GP_WARNINGS})
add_test(NAME gp.core.call_cycle_detected
         COMMAND ${GP_CYCLE_CHECK} $<TARGET_OBJECTS:gp_cycle_sample> COMMAND_EXPAND_LISTS)
set_tests_properties(gp.core.call_cycle_detected PROPERTIES
  PASS_REGULAR_EXPRESSION "call cycle among: .*ping\\.c, .*pong\\.c")

# The shared library exports the public gp_* functions and nothing else, under its soname.
add_test(NAME gp.core.exports_only_api
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh $<TARGET_FILE:glossprint_shared>
                 $<TARGET_SONAME_FILE_NAME:glossprint_shared>)
# ... and the check fails on a library that exports other names.
add_library(gp_export_sample SHARED call_cycles/ping.c call_cycles/pong.c)
add_test(NAME gp.core.exports_check_detects
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh
                 $<TARGET_FILE:gp_export_sample> none)
set_tests_properties(gp.core.exports_check_detects PROPERTIES
  PASS_REGULAR_EXPRESSION "exports what is not API:.*cycle_sample_ping")

# No global mutable state in the library.
add_test(NAME gp.core.no_global_state
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_no_globals.sh
                 $<TARGET_FILE:glossprint_static>)

# The report's WebGL viewer in a real browser: headless Chromium (Debian's chromium) driven by
# playwright-core (npm ci in tests/browser). Skipped when either is missing, failed under CI=true.
find_program(GP_NODE node)
if(GP_NODE)
  add_test(NAME gp.browser.viewer
           COMMAND ${GP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/viewer.test.mjs
                   $<TARGET_FILE:glossprint>)
else()
  add_test(NAME gp.browser.viewer
           COMMAND sh -c "echo 'node is missing (apt-get install nodejs npm)'; [ \"$CI\" = true ] && exit 1; exit 77")
endif()
set_tests_properties(gp.browser.viewer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)

# Formatting by the repository's .clang-format.
find_program(GP_CLANG_FORMAT clang-format)
if(GP_CLANG_FORMAT)
  add_test(NAME gp.style.clang_format
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${CMAKE_SOURCE_DIR})
endif()

# The hostile-case harness: hundreds of bad options, damaged files, devices, full
# disks, signals, concurrent runs and memory limits, each ending as its class must.
if(GP_SANITIZE)
  set(GP_HOSTILE_FLAGS --sanitized)
endif()
add_test(NAME gp.hostile.cases
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile/run.sh $<TARGET_FILE:glossprint>
                 ${GP_DATA_DIR} ${GP_HOSTILE_FLAGS})
set_tests_properties(gp.hostile.cases PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1500)

# The ThreadSanitizer build (GP_TSAN) checks itself: a deliberate race must be reported, and a
# race-free program whose threads are ordered only by OpenMP barriers must not be.
if(GP_TSAN)
  foreach(exe racy_loop ordered_loops)
    add_executable(tsan_${exe} ${CMAKE_CURRENT_SOURCE_DIR}/tsan/${exe}.c)
    target_link_libraries(tsan_${exe} PRIVATE OpenMP::OpenMP_C)
    target_compile_options(tsan_${exe} PRIVATE ${GP_WARNINGS} -g)
  endforeach()
  add_test(NAME gp.tsan.race_reported COMMAND tsan_racy_loop)
  set_tests_properties(gp.tsan.race_reported PROPERTIES
    PASS_REGULAR_EXPRESSION "WARNING: ThreadSanitizer: data race.*racy_loop\\.c:[0-9]+")
  # Archer says when it is active; without it, whether TSan notices the barriers depends on
  # whether the threads happened to sleep in them (so a clean run alone would prove little).
  add_test(NAME gp.tsan.barriers_understood COMMAND tsan_ordered_loops)
  set_tests_properties(gp.tsan.barriers_understood PROPERTIES
    ENVIRONMENT "ARCHER_OPTIONS=verbose=1"
    PASS_REGULAR_EXPRESSION "Archer detected OpenMP application with TSan.*ordered_loops: [0-9]+ threads"
    FAIL_REGULAR_EXPRESSION "ThreadSanitizer|expected")
endif()
