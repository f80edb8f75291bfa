# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
project(glossprint VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GP_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(GP_TSAN "Build with -fsanitize=thread (needs clang and LLVM's OpenMP runtime)" OFF)
option(GP_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(GP_BUILD_TESTS "Build the tests" ON)
set(GP_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "The shared test data (real HDR photographs, damaged files)")

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C)
find_package(OpenEXR 3.1 CONFIG REQUIRED)
pkg_check_modules(TIFF REQUIRED IMPORTED_TARGET libtiff-4)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp libwebpmux libwebpdemux)
pkg_check_modules(JSONC REQUIRED IMPORTED_TARGET json-c)
# Separation: Little CMS 2 for the colour, zlib for the PDF writer, libdeflate for the TIFF's
# strips, ISA-L's igzip (BSD-3-Clause) for the PDF image's pieces (src/press/sep_flate.c).
pkg_check_modules(LCMS2 REQUIRED IMPORTED_TARGET lcms2)
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)
pkg_check_modules(DEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(ISAL REQUIRED IMPORTED_TARGET libisal)
# SHA-256 of the ink map, recorded in its report so that a reader can tell a pair apart.
pkg_check_modules(MD REQUIRED IMPORTED_TARGET libmd)
# The calibration chart's markers: AprilTag 3 (BSD-2-Clause). Its image functions are in
# libapriltag-utils, which apriltag.pc does not name.
pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET apriltag)
find_library(GP_APRILTAG_UTILS NAMES apriltag-utils HINTS ${APRILTAG_LIBRARY_DIRS} REQUIRED)
# The calibration fit's least squares: MINPACK's lmder (cminpack, BSD-style licence), private
# to the library (nothing of it is in our headers).
pkg_check_modules(CMINPACK REQUIRED IMPORTED_TARGET cminpack)

# POSIX functions (mkstemp, fdopen, strcasecmp) under -std=c17.
add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
set(GP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
if(GP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GP_TSAN)
  # ThreadSanitizer sees only what is instrumented. GCC's libgomp is not, so its barriers look
  # like no synchronisation at all and every parallel region after the first reports races that
  # are not there. LLVM's runtime (libomp) with its OMPT tool Archer tells TSan what each
  # barrier, reduction, critical section and task dependence orders; that needs clang.
  if(GP_SANITIZE)
    message(FATAL_ERROR "GP_TSAN and GP_SANITIZE cannot be combined: use two build folders")
  endif()
  if(NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GP_TSAN needs clang with LLVM's OpenMP runtime (libomp-dev): "
                        "configure a fresh build folder with -DCMAKE_C_COMPILER=clang")
  endif()
  if(NOT OpenMP_C_LIB_NAMES MATCHES "omp")
    message(FATAL_ERROR "GP_TSAN: OpenMP resolves to '${OpenMP_C_LIB_NAMES}', not LLVM's libomp "
                        "(apt-get install libomp-dev)")
  endif()
  get_filename_component(GP_OMP_LIBDIR "${OpenMP_omp_LIBRARY}" DIRECTORY)
  find_library(GP_ARCHER NAMES archer HINTS "${GP_OMP_LIBDIR}" NO_DEFAULT_PATH)
  find_library(GP_ARCHER NAMES archer)
  if(NOT GP_ARCHER)
    message(FATAL_ERROR "GP_TSAN: libarcher.so (LLVM's OpenMP tool for TSan) was not found "
                        "beside ${OpenMP_omp_LIBRARY} (apt-get install libomp-dev)")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  # Archer is linked into every program (not only named in OMP_TOOL_LIBRARIES) so that the
  # command that the tests start, and anything run by hand, is checked the same way: libomp
  # finds the tool's ompt_start_tool in the process when it starts.
  add_link_options(-fsanitize=thread LINKER:--no-as-needed ${GP_ARCHER} LINKER:--as-needed)
endif()

# src/ has one folder per stage of the pipeline (docs/design.md); its files include each
# other by their path below src/.
file(GLOB_RECURSE GP_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(gp_objects OBJECT ${GP_LIB_SOURCES})
target_compile_options(gp_objects PRIVATE ${GP_WARNINGS} -fvisibility=hidden)
target_compile_definitions(gp_objects PRIVATE GP_BUILDING_LIBRARY)
# The per-pixel loops (the measures, the SSIM filters, the ink model): without the
# floating-point exceptions' order (nothing reads the flags) a clamp becomes a select and its
# loop vectorizes; the values are the same (src/internal.h, GP__WIDE_VECTORS).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/measure/measure.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/measure/ssim.c ${CMAKE_CURRENT_SOURCE_DIR}/src/optimize/model.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/measure/shown.c
  ${CMAKE_CURRENT_SOURCE_DIR}/src/measure/shown_targets.c
  PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
target_include_directories(gp_objects PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(GP_DEPS OpenEXR::OpenEXRCore OpenEXR::OpenEXR PkgConfig::TIFF PkgConfig::PNG PkgConfig::WEBP PkgConfig::JSONC
    PkgConfig::LCMS2 PkgConfig::ZLIB PkgConfig::DEFLATE PkgConfig::ISAL PkgConfig::MD PkgConfig::APRILTAG
    ${GP_APRILTAG_UTILS} PkgConfig::CMINPACK OpenMP::OpenMP_C m)
target_link_libraries(gp_objects PRIVATE ${GP_DEPS})
# The report's WebGL viewer (src/report/webgl_viewer.js) is compiled into the library as a C
# array.
set(GP_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(OUTPUT ${GP_GEN_DIR}/webgl_viewer_js.h
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/src/report/webgl_viewer.js
          -DOUT=${GP_GEN_DIR}/webgl_viewer_js.h -DNAME=webgl_viewer_js
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/report/webgl_viewer.js
          ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake
  COMMENT "Embedding the report's viewer")
target_sources(gp_objects PRIVATE ${GP_GEN_DIR}/webgl_viewer_js.h)
target_include_directories(gp_objects PRIVATE ${GP_GEN_DIR})

add_library(glossprint_static STATIC $<TARGET_OBJECTS:gp_objects>)
add_library(glossprint_shared SHARED $<TARGET_OBJECTS:gp_objects>)
foreach(t glossprint_static glossprint_shared)
  set_target_properties(${t} PROPERTIES OUTPUT_NAME glossprint)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # The libraries' users need only include/: the dependencies are the library's business (a
  # static library's users still link them, which CMake passes on as link-only).
  target_link_libraries(${t} PRIVATE ${GP_DEPS})
endforeach()
# The ABI's version, apart from the release's (GP_VERSION_*): raise GP_SOVERSION when a change
# breaks a program linked against the previous library (docs/design.md, "The ABI"), and rename
# the version node in src/glossprint.map with it.
set(GP_SOVERSION 1)
set_target_properties(glossprint_shared PROPERTIES VERSION ${GP_SOVERSION}.${PROJECT_VERSION_MINOR}.${PROJECT_VERSION_PATCH}
                      SOVERSION ${GP_SOVERSION})
target_link_options(glossprint_shared PRIVATE
  LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/glossprint.map)
set_property(TARGET glossprint_shared APPEND PROPERTY LINK_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/src/glossprint.map)
add_library(glossprint::glossprint ALIAS glossprint_shared)

file(GLOB GP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.c)
add_executable(glossprint ${GP_CLI_SOURCES})
target_compile_options(glossprint PRIVATE ${GP_WARNINGS})
# The command is a plain user of the library: only include/ (from the library's target) and
# its own folder are on its include path. It links the static library to run without an
# installed one.
target_include_directories(glossprint PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
# It starts its threads with OpenMP itself (cli/threads.c, cmd_gamut.c).
target_link_libraries(glossprint PRIVATE glossprint_static OpenMP::OpenMP_C)

install(TARGETS glossprint RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS glossprint_static glossprint_shared EXPORT glossprintTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES include/glossprint.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/glossprint DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT glossprintTargets NAMESPACE glossprint::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/glossprint)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/glossprintConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/glossprintConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/glossprint)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/glossprintConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/glossprintConfig.cmake
        ${CMAKE_CURRENT_BINARY_DIR}/glossprintConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/glossprint)
file(RELATIVE_PATH GP_PC_TO_PREFIX
     "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
configure_file(cmake/glossprint.pc.in ${CMAKE_CURRENT_BINARY_DIR}/glossprint.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/glossprint.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(FILES docs/glossprint.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 OPTIONAL)

if(GP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)
  add_subdirectory(bench)
endif()
