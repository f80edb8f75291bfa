# SPDX-License-Identifier: MIT
# Turns a text file into a C header holding it as a NUL-terminated char array, so that source
# files such as src/report/webgl_viewer.js stay readable and are still compiled into the library:
#   cmake -DIN=src/report/webgl_viewer.js -DOUT=generated/viewer_js.h -DNAME=viewer_js -P cmake/embed.cmake
file(READ "${IN}" hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," body "${hex}")
# A line break after every 32 bytes keeps the generated header readable in a diff or a debugger.
string(REGEX REPLACE "((0x[0-9a-f][0-9a-f],){32})" "\\1\n" body "${body}")
get_filename_component(name "${IN}" NAME)
file(WRITE "${OUT}.tmp"
  "/* Generated from ${name} by cmake/embed.cmake at build time; do not edit. */\n"
  "static const char ${NAME}[] = {\n${body}0x00};\n")
file(RENAME "${OUT}.tmp" "${OUT}")
