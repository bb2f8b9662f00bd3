# SPDX-License-Identifier: MIT
# cmake -DINPUT=viewer.html -DOUTPUT=viewer_html.c -P embed.cmake: writes the
# page as a C byte array (a string literal that long is beyond C99's limits).
file(READ "${INPUT}" hex HEX)
string(LENGTH "${hex}" digits)
math(EXPR size "${digits} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
string(REGEX REPLACE "(0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,)" "\\1\n" bytes "${bytes}")
file(WRITE "${OUTPUT}.partial"
  "/* SPDX-License-Identifier: MIT */\n/* Generated from viewer.html by embed.cmake. */\n#include <stddef.h>\n"
  "extern const unsigned char replay_viewer_html[];\nextern const size_t replay_viewer_html_size;\n"
  "const unsigned char replay_viewer_html[] = {\n${bytes}0x00};\n"
  "const size_t replay_viewer_html_size = ${size};\n")
file(RENAME "${OUTPUT}.partial" "${OUTPUT}")
