# SPDX-License-Identifier: MIT
# kerb-replay's HTML page in Chromium, headless (tests/viewer_check.sh). The
# test is skipped where Chromium is not installed; CI installs it.
if(TARGET kerb-replay)
  find_program(KERB_CHROMIUM NAMES chromium chromium-browser)
  if(NOT KERB_CHROMIUM)
    set(KERB_CHROMIUM "")
  endif()
  add_test(NAME viewer_browser
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/viewer_check.sh $<TARGET_FILE:kerb-replay> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser "${KERB_CHROMIUM}")
  set_tests_properties(viewer_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 LABELS viewer)
endif()
